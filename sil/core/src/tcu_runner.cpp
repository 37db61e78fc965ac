#include "dct/sil/tcu_runner.hpp"

#include <algorithm>
#include <csignal>

#include "dct/can/bench_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/can/values.hpp"
#include "dct/sil/pacer.hpp"
#include "dct/sil/realtime_scheduling.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::microseconds kStopPoll{50'000};
constexpr std::size_t kMaxFramesPerPeriod = 64;  // bounded drain per real-time period

nlohmann::json CountersJson(const LockstepCounters& c) {
  return {{"ticks", c.ticks},
          {"count_mismatches", c.count_mismatches},
          {"duplicate_ticks", c.duplicate_ticks},
          {"out_of_sequence", c.out_of_sequence},
          {"foreign_frames", c.foreign_frames},
          {"second_senders", c.second_senders},
          {"diagnostic_frames", c.diagnostic_frames}};
}

// Real time: the firmware's clock runs at most this many 1 ms ticks past the plant's last
// SIL_SYNC (normally a sync arrives every tick), and waits for a late plant at most this long
// (a stalled host; longer, the plant is lost, and the firmware's own timeouts take over).
constexpr std::uint64_t kMaxTicksPastPlantSync = 3;
constexpr std::uint64_t kMaxPlantHold_ns = 50'000'000;

// Removes the plant's SIL_SYNC frames from a period's frames (bench frames are not the
// firmware's) and returns how many there were.
std::size_t TakeSyncs(std::vector<hal::CanFrame>& frames) {
  std::size_t kept = 0;
  for (const hal::CanFrame& f : frames) {
    if (f.id != can::bench::kSilSync.id) frames[kept++] = f;
  }
  const std::size_t syncs = frames.size() - kept;
  frames.resize(kept);
  return syncs;
}

// The firmware's own timeouts declare a lost PT_CLUTCH_FAST within 10 ms; 100 ms is ample.
constexpr std::uint64_t kSafeStateSteps_ms = 100;

// The solenoid currents of a TCU_SOLENOID_CMD frame, if `f` is one.
bool ReadCurrents(const hal::CanFrame& f, double (&currents_A)[2]) {
  if (f.id != can::kTcuSolenoidCmd.id || f.dlc < can::kTcuSolenoidCmd.dlc) return false;
  currents_A[0] = can::DecodePhysical<double>(f.data, can::tcu_solenoid_cmd::kSolenoid1Current);
  currents_A[1] = can::DecodePhysical<double>(f.data, can::tcu_solenoid_cmd::kSolenoid2Current);
  return true;
}

nlohmann::json SafeStateJson(const TcuProbe& p, const double (&currents_A)[2], bool commanded) {
  return {{"phase", p.phase},
          {"fault_latched", p.fault_latched},
          {"diagnostic", p.diagnostic},
          {"safe", p.fault_latched && p.phase == static_cast<int>(can::LaunchPhase::kSafe)},
          {"solenoid1_current_A", commanded ? nlohmann::json(currents_A[0]) : nullptr},
          {"solenoid2_current_A", commanded ? nlohmann::json(currents_A[1]) : nullptr}};
}

}  // namespace

nlohmann::json CommandSafeStateAlone(hal_host::CanTransport& bus, TcuStepper& tcu,
                                     std::uint64_t last_tick) {
  std::vector<hal::CanFrame> tx;
  double currents_A[2] = {0.0, 0.0};
  bool commanded = false;
  std::uint64_t steps = 0;
  while (steps < kSafeStateSteps_ms) {
    ++steps;
    tx.clear();
    tcu.Step((last_tick + steps) * kTickPeriod_us, {}, tx);
    for (const hal::CanFrame& f : tx) {
      (void)bus.Send(f);  // as the firmware would; nobody may be listening
      commanded = ReadCurrents(f, currents_A) || commanded;
    }
    const TcuProbe p = tcu.Probe();
    if (p.fault_latched && p.phase == static_cast<int>(can::LaunchPhase::kSafe) && commanded &&
        currents_A[0] == 0.0 && currents_A[1] == 0.0) {
      break;
    }
  }
  nlohmann::json j = SafeStateJson(tcu.Probe(), currents_A, commanded);
  j["last_tick"] = last_tick;
  j["ran_on_ms"] = steps;
  return j;
}

nlohmann::json IntrusionsJson(const IntrusionLog& log) {
  nlohmann::json first = nlohmann::json::array();
  for (const Intrusion& i : log.first()) first.push_back(DescribeIntrusion(i));
  return {{"total", log.total()}, {"first", first}};
}

std::string DescribeIntrusions(const nlohmann::json& run, const char* peer) {
  const auto lockstep = run.find("lockstep");
  if (lockstep == run.end() || !lockstep->contains("intrusions")) return {};
  const nlohmann::json& c = *lockstep;
  const std::uint64_t total = c["intrusions"].value("total", std::uint64_t{0});
  if (total == 0) return {};
  std::string s = std::to_string(total) + " frames on the bus were not " + peer + " (" +
                  std::to_string(c.value("second_senders", 0)) + " from a second sender, " +
                  std::to_string(c.value("foreign_frames", 0)) + " of unknown ids";
  if (c.contains("out_of_sequence_acks")) {
    s += ", " + std::to_string(c.value("out_of_sequence_acks", 0)) + " SIL_ACKs of unsent ticks";
  }
  if (c.contains("out_of_sequence")) {
    s += ", " + std::to_string(c.value("out_of_sequence", 0)) + " SIL_SYNCs out of sequence";
  }
  s += "); first: " + c["intrusions"]["first"].front().get<std::string>();
  return s;
}

nlohmann::json LockstepTcuMetrics(const LockstepTcuLink& link, const TcuStepper& tcu) {
  nlohmann::json lockstep = CountersJson(link.counters());
  lockstep["intrusions"] = IntrusionsJson(link.intrusions());
  return {{"mode", "lockstep"}, {"lockstep", lockstep}, {"board", tcu.Stats()}};
}

nlohmann::json TcuMetrics(nlohmann::json runner, const std::string& transport, bool calibration_ok,
                          const std::string& strategy, bool ok, const std::string& error) {
  runner["transport"] = transport;
  runner["calibration_ok"] = calibration_ok;
  runner["strategy"] = strategy;
  runner["ok"] = ok;
  if (!ok) runner["error"] = error;
  return runner;
}

bool ServiceTcuOnce(LockstepTcuLink& link, TcuStepper& tcu) {
  std::vector<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  for (;;) {
    const LinkResult r = link.WaitTick(rx, std::chrono::microseconds{0});
    if (r == LinkResult::kTimeout) return true;
    if (r != LinkResult::kOk) return false;
    tx.clear();
    tcu.Step(link.tick() * kTickPeriod_us, rx, tx);
    if (link.CompleteTick(tx) != LinkResult::kOk) return false;
  }
}

namespace {
// Raises the self fault's signal once its tick has come (kill: the process ends here).
void RaiseSelfFault(TcuSelfFault& f, std::uint64_t tick) {
  if (f.signal == 0 || tick < f.tick) return;
  const int sig = f.signal;
  f.signal = 0;
  (void)std::raise(sig);
}
}  // namespace

TcuRunResult RunTcuLockstep(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit,
                            TcuSelfFault self_fault) {
  LockstepTcuLink link(bus);
  TcuRunResult result;
  std::vector<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  auto last_tick = Clock::now();
  nlohmann::json peer_lost;
  while (!stop.load()) {
    const LinkResult r = link.WaitTick(rx, kStopPoll);
    if (r == LinkResult::kTimeout) {
      if (idle_exit.count() > 0 && link.counters().ticks > 0 &&
          Clock::now() - last_tick > idle_exit) {
        peer_lost = CommandSafeStateAlone(bus, tcu, link.tick());
        break;
      }
      continue;
    }
    if (r != LinkResult::kOk) {
      result.ok = false;
      result.error = link.error();
      break;
    }
    RaiseSelfFault(self_fault, link.tick());
    tx.clear();
    tcu.Step(link.tick() * kTickPeriod_us, rx, tx);
    if (link.CompleteTick(tx) != LinkResult::kOk) {
      result.ok = false;
      result.error = link.error();
      break;
    }
    last_tick = Clock::now();
  }
  result.metrics = LockstepTcuMetrics(link, tcu);
  if (!peer_lost.is_null()) {
    peer_lost["silent_s"] = std::chrono::duration<double>(idle_exit).count();
    result.metrics["peer_lost"] = peer_lost;
  }
  return result;
}

TcuRunResult RunTcuRealtime(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit,
                            TcuSelfFault self_fault) {
  TcuRunResult result;
  std::vector<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  // The plant is the time master: start the firmware's clock at its first frame.
  hal::CanFrame f;
  bool started = false;
  while (!stop.load() && !started) {
    const hal::Status st = bus.Receive(f, kStopPoll);
    if (st == hal::Status::kOk) {
      rx.push_back(f);
      started = true;
    } else if (st != hal::Status::kNotFound) {
      return {false, "realtime: receive failed: " + bus.last_error(), {}};
    }
  }
  const nlohmann::json scheduling = EnterRealtimeScheduling("dct-tcu");
  Pacer pacer(kTickPeriod_ns);
  pacer.Start();
  // The firmware's clock is the bench's period count, as a 1 ms timer interrupt would drive it
  // on a target: 1 ms per Poll whenever the host runs the loop. A host that did not run this
  // loop (late wake-ups, a stall of several ms) stops the firmware's clock as a debugger halts
  // a core; a host that did not run the plant holds it when it is kMaxTicksPastPlantSync
  // ticks past the plant's last SIL_SYNC, for at most kMaxPlantHold_ns (beyond, the plant is
  // lost, not late, and the firmware's own timeouts take over). So the host's
  // scheduling never becomes a receive timeout, a task overrun or a safe state of the
  // firmware: it is the bench's (pacing stalls, firmware_clock holds). The frames still
  // arrive as the plant sent them: which period sees which frame is real time's.
  std::uint64_t firmware_ticks = 0;
  std::uint64_t last_now_ns = 0;
  std::uint64_t tcu_stalls = 0;
  std::uint64_t longest_tcu_stall_ns = 0;
  std::uint64_t plant_hold_ticks = 0;
  std::uint64_t plant_holds = 0;
  std::uint64_t ticks_since_sync = 0;
  std::uint64_t last_sync_ns = 0;
  bool plant_synced = TakeSyncs(rx) > 0;
  bool holding = false;
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t last_frame_ns = 0;
  double currents_A[2] = {0.0, 0.0};
  bool commanded = false;
  bool went_silent = false;
  while (!stop.load()) {
    for (std::size_t n = 0; n < kMaxFramesPerPeriod; ++n) {
      const hal::Status st = bus.TryReceive(f);
      if (st != hal::Status::kOk) break;
      rx.push_back(f);
    }
    const std::uint64_t now_ns = pacer.ElapsedNs();
    const std::uint64_t gap_ns = now_ns - last_now_ns;
    last_now_ns = now_ns;
    if (gap_ns >= 2 * kTickPeriod_ns) {  // the host did not run this loop for a whole period
      longest_tcu_stall_ns = std::max(longest_tcu_stall_ns, gap_ns - kTickPeriod_ns);
      ++tcu_stalls;
    }
    if (TakeSyncs(rx) > 0) {
      plant_synced = true;
      last_sync_ns = now_ns;
      ticks_since_sync = 0;
    }
    const bool plant_late = plant_synced && ticks_since_sync >= kMaxTicksPastPlantSync &&
                            now_ns - last_sync_ns < kMaxPlantHold_ns;
    if (plant_late) {
      plant_holds += holding ? 0 : 1;
      ++plant_hold_ticks;
    } else {
      ++firmware_ticks;
      ++ticks_since_sync;
    }
    holding = plant_late;
    if (!rx.empty()) last_frame_ns = now_ns;
    frames_in += rx.size();
    RaiseSelfFault(self_fault, firmware_ticks);
    tx.clear();
    tcu.Step(firmware_ticks * kTickPeriod_us, rx, tx);
    rx.clear();
    for (const hal::CanFrame& out : tx) {
      if (bus.Send(out) != hal::Status::kOk) ++send_errors;
      commanded = ReadCurrents(out, currents_A) || commanded;
    }
    frames_out += tx.size();
    if (idle_exit.count() > 0 &&
        now_ns - last_frame_ns > static_cast<std::uint64_t>(idle_exit.count()) * kTickPeriod_ns) {
      went_silent = true;  // the firmware ran on alone meanwhile, on its own timeouts
      break;
    }
    pacer.WaitNext();
  }
  constexpr double kNsPerMs = 1e6;
  result.metrics = {
      {"mode", "realtime"},
      {"scheduling", scheduling},
      {"pacing", pacer.Report()},
      {"firmware_clock",
       {{"behind_wall_ms", static_cast<double>(last_now_ns) / kNsPerMs -
                               static_cast<double>(firmware_ticks * kTickPeriod_us) / 1e3},
        {"tcu_stalls", tcu_stalls},
        {"longest_tcu_stall_ms", static_cast<double>(longest_tcu_stall_ns) / kNsPerMs},
        {"plant_synced", plant_synced},
        {"plant_holds", plant_holds},
        {"plant_hold_ms", static_cast<double>(plant_hold_ticks)}}},
      {"frames_received", frames_in},
      {"frames_sent", frames_out},
      {"send_errors", send_errors},
      {"board", tcu.Stats()}};
  if (went_silent) {
    nlohmann::json lost = SafeStateJson(tcu.Probe(), currents_A, commanded);
    lost["silent_s"] = std::chrono::duration<double>(idle_exit).count();
    result.metrics["peer_lost"] = lost;
  }
  return result;
}

}  // namespace dct::sil
