#include "dct/sil/tcu_runner.hpp"

#include "dct/sil/pacer.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::microseconds kStopPoll{50'000};
constexpr std::uint64_t kNsPerUs = 1000;
constexpr std::size_t kMaxFramesPerPeriod = 64;  // bounded drain per real-time period

nlohmann::json CountersJson(const LockstepCounters& c) {
  return {{"ticks", c.ticks},
          {"count_mismatches", c.count_mismatches},
          {"duplicate_ticks", c.duplicate_ticks},
          {"out_of_sequence", c.out_of_sequence},
          {"foreign_frames", c.foreign_frames},
          {"diagnostic_frames", c.diagnostic_frames}};
}

}  // namespace

nlohmann::json LockstepTcuMetrics(const LockstepCounters& counters, const TcuStepper& tcu) {
  return {{"mode", "lockstep"}, {"lockstep", CountersJson(counters)}, {"board", tcu.Stats()}};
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

TcuRunResult RunTcuLockstep(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit) {
  LockstepTcuLink link(bus);
  TcuRunResult result;
  std::vector<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  auto last_tick = Clock::now();
  while (!stop.load()) {
    const LinkResult r = link.WaitTick(rx, kStopPoll);
    if (r == LinkResult::kTimeout) {
      if (idle_exit.count() > 0 && link.counters().ticks > 0 &&
          Clock::now() - last_tick > idle_exit) {
        break;
      }
      continue;
    }
    if (r != LinkResult::kOk) {
      result.ok = false;
      result.error = link.error();
      break;
    }
    tx.clear();
    tcu.Step(link.tick() * kTickPeriod_us, rx, tx);
    if (link.CompleteTick(tx) != LinkResult::kOk) {
      result.ok = false;
      result.error = link.error();
      break;
    }
    last_tick = Clock::now();
  }
  result.metrics = LockstepTcuMetrics(link.counters(), tcu);
  return result;
}

TcuRunResult RunTcuRealtime(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit) {
  TcuRunResult result;
  std::vector<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  // The plant is the time master: start the firmware's clock at its first frame.
  hal::CanFrame f;
  bool started = false;
  while (!stop.load() && !started) {
    const hal_host::Status st = bus.Receive(f, kStopPoll);
    if (st == hal_host::Status::kOk) {
      rx.push_back(f);
      started = true;
    } else if (st != hal_host::Status::kTimeout) {
      return {false, "realtime: receive failed: " + bus.last_error(), {}};
    }
  }
  Pacer pacer(kTickPeriod_ns);
  pacer.Start();
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t last_frame_ns = 0;
  while (!stop.load()) {
    for (std::size_t n = 0; n < kMaxFramesPerPeriod; ++n) {
      const hal_host::Status st = bus.TryReceive(f);
      if (st != hal_host::Status::kOk) break;
      rx.push_back(f);
    }
    const std::uint64_t now_ns = pacer.ElapsedNs();
    if (!rx.empty()) last_frame_ns = now_ns;
    frames_in += rx.size();
    tx.clear();
    tcu.Step(now_ns / kNsPerUs, rx, tx);
    rx.clear();
    for (const hal::CanFrame& out : tx) {
      if (bus.Send(out) != hal_host::Status::kOk) ++send_errors;
    }
    frames_out += tx.size();
    if (idle_exit.count() > 0 &&
        now_ns - last_frame_ns > static_cast<std::uint64_t>(idle_exit.count()) * kTickPeriod_ns) {
      break;
    }
    pacer.WaitNext();
  }
  result.metrics = {{"mode", "realtime"},           {"pacing", pacer.Report()},
                    {"frames_received", frames_in}, {"frames_sent", frames_out},
                    {"send_errors", send_errors},   {"board", tcu.Stats()}};
  return result;
}

}  // namespace dct::sil
