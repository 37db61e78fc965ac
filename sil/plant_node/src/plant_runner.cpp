#include "dct/sil/plant_node/plant_runner.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <ctime>

#include "dct/sil/bus_log.hpp"
#include "dct/sil/pacer.hpp"
#include "dct/sil/realtime_scheduling.hpp"

namespace dct::sil {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kProgressEveryTicks = 100;
constexpr std::size_t kMaxFramesPerPeriod = 64;
// After the TCU went silent: long enough for the valve drive's timeout (TCU_SOLENOID_CMD,
// 10 ms), the exhaust (up to 43 ms from lock-up) and several periods of the driveline's
// ~8.7 Hz ringing (115 ms) to show in trace.csv.
constexpr std::uint64_t kRunOnAloneTicks = 500;

void SleepUntilNs(std::uint64_t monotonic_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(monotonic_ns / 1'000'000'000U);
  ts.tv_nsec = static_cast<long>(monotonic_ns % 1'000'000'000U);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

std::uint64_t WallClockUs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000U +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

nlohmann::json CountersJson(const LockstepCounters& c) {
  return {{"ticks", c.ticks},
          {"resends", c.resends},
          {"ack_timeouts", c.ack_timeouts},
          {"count_mismatches", c.count_mismatches},
          {"stale_acks", c.stale_acks},
          {"foreign_frames", c.foreign_frames},
          {"second_senders", c.second_senders},
          {"out_of_sequence_acks", c.out_of_sequence_acks},
          {"diagnostic_frames", c.diagnostic_frames},
          {"injected_losses", c.injected_losses}};
}

// Hands frames and rows to every observer, and counts the frames.
class Fanout {
 public:
  explicit Fanout(const Observers& observers) : observers_(observers) {}
  void Frame(const hal::CanFrame& f, std::uint64_t stamp_us) {
    ++frames_;
    for (RunObserver* o : observers_) o->OnFrame(f, stamp_us);
  }
  void Row(const TraceRow& row) {
    for (RunObserver* o : observers_) o->OnRow(row);
  }
  void Progress(std::uint64_t tick, std::uint64_t ticks) {
    if (tick % kProgressEveryTicks != 0 && tick != ticks) return;
    const double t = static_cast<double>(tick) * kTickPeriod_s;
    const double total = static_cast<double>(ticks) * kTickPeriod_s;
    for (RunObserver* o : observers_) o->OnProgress(t, total);
  }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  const Observers& observers_;
  std::uint64_t frames_ = 0;
};

bool Stopped(const std::atomic<bool>* stop, std::uint64_t tick, PlantRunResult& result) {
  if (stop == nullptr || !stop->load()) return false;
  result.ok = false;
  result.stopped = true;
  result.error = "stopped at " + std::to_string(tick) + " ms simulated";
  return true;
}

// --fault kill:dct-plant@T / stop:dct-plant@T: this process ends or stops itself at the start
// of tick T, before it sends the tick's frames (in-process runs refuse these faults).
void RaiseProcessFault(PlantCore& core, std::uint64_t tick) {
  if (const int sig = core.ProcessSignalDue(tick); sig != 0) (void)std::raise(sig);
}

// The TCU did not answer `tick` (its BeginTick done): the plant runs on alone, as the car does
// when its TCU dies, to the scenario's end or kRunOnAloneTicks. No command arrives, so the
// bridge's TCU_SOLENOID_CMD timeout takes both valve currents to 0 (a dead TCU's drivers are
// off; the valves are normally low) and the engine request lapses. Rows go on in trace.csv;
// nothing is sent or logged (no TCU is there to take a SIL_SYNC).
nlohmann::json RunOnAlone(PlantCore& core, Fanout& fan, std::uint64_t tick, std::uint64_t ticks) {
  std::vector<hal::CanFrame> out;
  std::vector<std::uint32_t> lose;
  const std::uint64_t end = std::min(ticks, tick + kRunOnAloneTicks);
  fan.Row(core.EndTick(tick));
  for (std::uint64_t k = tick + 1; k < end; ++k) {
    core.BeginTick(k, out, lose);
    fan.Row(core.EndTick(k));
  }
  return {{"silent_at_tick", tick}, {"ran_on_alone_ms", end - tick}};
}

void Finalise(PlantRunResult& result) {
  if (!result.ok) result.run["error"] = result.error;
  if (result.stopped) result.run["stopped"] = true;
  result.run["outcome"] = result.stopped     ? kOutcomeInterrupted
                          : result.ok        ? kOutcomeCompleted
                          : result.peer_lost ? kOutcomePeerLost
                                             : kOutcomeFault;
}

// One loop for lockstep and direct: exchange(tick, out, in) moves the tick's frames to the
// TCU and its answer back; the tick is logged as it goes over the bus (once, no resends):
// plant frames, SIL_SYNC, TCU frames, SIL_ACK.
// strays (lockstep over a bus): frames that were not the TCU's, logged after the tick's ACK.
template <class Exchange>
PlantRunResult RunTicks(PlantCore& core, double max_speed, const Observers& observers,
                        const std::atomic<bool>* stop, IntrusionLog* strays, Exchange&& exchange) {
  Fanout fan(observers);
  PlantRunResult result;
  std::vector<hal::CanFrame> out;
  std::vector<hal::CanFrame> in;
  std::vector<std::uint32_t> lose;
  const std::uint64_t ticks = core.duration_ticks();
  const std::uint64_t paced_tick_ns =
      max_speed > 0.0 ? static_cast<std::uint64_t>(static_cast<double>(kTickPeriod_ns) / max_speed)
                      : 0;
  const std::uint64_t start_ns = Pacer::MonotonicNs();
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    if (Stopped(stop, tick, result)) break;
    fan.Progress(tick, ticks);
    if (paced_tick_ns > 0) SleepUntilNs(start_ns + tick * paced_tick_ns);
    const std::uint64_t stamp_us = kLockstepLogEpoch_us + tick * kTickPeriod_us;  // bus.log
    RaiseProcessFault(core, tick);
    core.BeginTick(tick, out, lose);
    in.clear();
    const LinkResult link = exchange(tick, out, lose, in, result.error);
    if (link != LinkResult::kOk) {
      if (strays != nullptr) {
        for (const hal::CanFrame& f : strays->TakeTickFrames()) fan.Frame(f, stamp_us);
      }
      result.ok = false;
      result.peer_lost = link == LinkResult::kTimeout;  // the TCU stopped answering
      if (result.peer_lost) result.tcu_lost = RunOnAlone(core, fan, tick, ticks);
      break;
    }
    for (const hal::CanFrame& f : out) fan.Frame(f, stamp_us);
    fan.Frame(MakeSync(tick, out.size()), stamp_us);
    for (const hal::CanFrame& f : in) {
      fan.Frame(f, stamp_us);
      core.OnTcuFrame(f, tick);
    }
    fan.Frame(MakeAck(tick, in.size()), stamp_us);
    if (strays != nullptr) {
      for (const hal::CanFrame& f : strays->TakeTickFrames()) fan.Frame(f, stamp_us);
    }
    fan.Row(core.EndTick(tick));
  }
  if (result.ok) fan.Progress(ticks, ticks);
  result.frames_logged = fan.frames();
  return result;
}

void AddTiming(nlohmann::json& run, double wall_s, std::uint64_t ticks) {
  const double sim_s = static_cast<double>(ticks) * kTickPeriod_s;
  run["wall_time_s"] = wall_s;
  run["simulated_s"] = sim_s;
  run["realtime_factor"] = wall_s > 0 ? sim_s / wall_s : 0.0;
}

}  // namespace

PlantRunResult RunPlantLockstep(PlantCore& core, hal_host::CanTransport& bus,
                                const LockstepOptions& options, const LockstepPlantLink::Pump& pump,
                                const Observers& observers, const std::atomic<bool>* stop) {
  LockstepPlantLink link(bus, options);
  const auto started = Clock::now();
  PlantRunResult result = RunTicks(core, options.max_speed, observers, stop, &link.intrusions(),
                                   [&](std::uint64_t tick, const std::vector<hal::CanFrame>& out,
                                       const std::vector<std::uint32_t>& lose,
                                       std::vector<hal::CanFrame>& in, std::string& error) {
                                     for (std::uint32_t id : lose) link.LoseOnce(id, tick);
                                     const LinkResult r = link.ExchangeTick(tick, out, in, pump);
                                     if (r != LinkResult::kOk) error = link.error();
                                     return r;
                                   });
  result.run = {
      {"mode", "lockstep"}, {"transport", bus.name()}, {"lockstep", CountersJson(link.counters())}};
  result.run["lockstep"]["intrusions"] = IntrusionsJson(link.intrusions());
  if (!result.tcu_lost.is_null()) result.run["tcu_lost"] = result.tcu_lost;
  AddTiming(result.run, Seconds(Clock::now() - started), link.counters().ticks);
  Finalise(result);
  return result;
}

PlantRunResult RunPlantDirect(PlantCore& core, TcuStepper& tcu, const Observers& observers,
                              const std::atomic<bool>* stop) {
  std::uint64_t ticks = 0;
  const auto started = Clock::now();
  PlantRunResult result = RunTicks(core, 0.0, observers, stop, nullptr,
                                   [&](std::uint64_t tick, const std::vector<hal::CanFrame>& out,
                                       const std::vector<std::uint32_t>& lose,
                                       std::vector<hal::CanFrame>& in, std::string& error) {
                                     (void)lose;
                                     (void)error;
                                     tcu.Step(tick * kTickPeriod_us, out, in);
                                     ++ticks;
                                     return LinkResult::kOk;
                                   });
  result.run = {{"mode", "lockstep"}, {"transport", "direct"}, {"lockstep", {{"ticks", ticks}}}};
  AddTiming(result.run, Seconds(Clock::now() - started), ticks);
  Finalise(result);
  return result;
}

PlantRunResult RunPlantRealtime(PlantCore& core, hal_host::CanTransport& bus,
                                const Observers& observers, const std::atomic<bool>* stop) {
  Fanout fan(observers);
  PlantRunResult result;
  std::vector<hal::CanFrame> out;
  std::vector<std::uint32_t> lose;
  std::uint64_t send_errors = 0;
  std::uint64_t received = 0;
  const std::uint64_t ticks = core.duration_ticks();
  const nlohmann::json scheduling = EnterRealtimeScheduling("dct-plant");
  Pacer pacer(kTickPeriod_ns);
  pacer.Start();
  const auto started = Clock::now();
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    if (Stopped(stop, tick, result)) break;
    fan.Progress(tick, ticks);
    // Latest commands first: everything the TCU sent since the last period.
    hal::CanFrame f;
    for (std::size_t n = 0; n < kMaxFramesPerPeriod; ++n) {
      const hal::Status st = bus.TryReceive(f);
      if (st != hal::Status::kOk) break;
      ++received;
      fan.Frame(f, WallClockUs());  // one clock for both directions
      core.OnTcuFrame(f, tick);
    }
    RaiseProcessFault(core, tick);
    core.BeginTick(tick, out, lose);  // lose-once is a lockstep fault only
    for (const hal::CanFrame& frame : out) {
      if (bus.Send(frame) != hal::Status::kOk) ++send_errors;
      fan.Frame(frame, WallClockUs());
    }
    // The plant's clock for the TCU's bench, which keeps the firmware's clock from running
    // ahead of a plant the host did not run (docs/sil.md, real-time mode). Not a handshake:
    // nothing waits for it.
    const hal::CanFrame sync = MakeSync(tick, out.size());
    if (bus.Send(sync) != hal::Status::kOk) ++send_errors;
    fan.Frame(sync, WallClockUs());
    fan.Row(core.EndTick(tick));
    pacer.WaitNext();
  }
  if (result.ok) fan.Progress(ticks, ticks);
  result.run = {{"mode", "realtime"},          {"transport", bus.name()},
                {"scheduling", scheduling},    {"pacing", pacer.Report()},
                {"frames_received", received}, {"send_errors", send_errors}};
  AddTiming(result.run, Seconds(Clock::now() - started), ticks);
  Finalise(result);
  result.frames_logged = fan.frames();
  return result;
}

RunOutcome RunPlantProcess(const PlantProcessConfig& config, hal_host::CanTransport& bus) {
  std::string error;
  auto core = PlantCore::Create(config.scenario, config.params, config.faults, config.keys, error);
  if (!core) return {2, error, ""};
  ResultFiles files;
  if (!files.Open(config.out_dir, config.bus_log_channel, error)) return {3, error, ""};
  RowCollector rows;
  ProgressBar bar(config.scenario.name, config.progress);
  Observers observers = files.observers();
  observers.push_back(&rows);
  observers.push_back(&bar);
  const PlantRunResult r =
      config.realtime ? RunPlantRealtime(*core, bus, observers, config.stop)
                      : RunPlantLockstep(*core, bus, config.lockstep, {}, observers, config.stop);
  const nlohmann::json metrics = RunMetricsJson(*core, rows.rows(), r.frames_logged, r.run);
  const std::string notice = DescribeIntrusions(r.run, "the TCU's");
  if (!FinishObservers(observers, metrics, error)) return {4, error, notice};
  if (!r.ok) return {r.stopped ? 5 : 1, r.error, notice};
  return {0, "", notice};
}

}  // namespace dct::sil
