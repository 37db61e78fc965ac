#pragma once
// The TCU process's loops, independent of which firmware build runs: a TcuStepper is the
// firmware on its SIL board, stepped one tick at a time (tcu/ implements it for the float and
// the fixed-point builds).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dct/hal/can_frame.hpp"
#include "dct/hal_host/transport.hpp"
#include "dct/sil/lockstep.hpp"

namespace dct::sil {

// The firmware's own view after a step (not on the bus; the closed-loop launch tests bound
// it): phase, fault, the effective throttle command, the clutch torque and pressure targets.
struct TcuProbe {
  int phase = 0;  // can::LaunchPhase
  bool fault_latched = false;
  std::uint8_t diagnostic = 0;
  std::uint32_t overruns = 0;
  bool throttle_request_active = false;
  double throttle_request = 0.0;                   // 0..1
  double clutch_torque_target_Nm[2] = {0.0, 0.0};  // clutch 1, clutch 2
  double pressure_target_Pa[2] = {0.0, 0.0};       // what the actuation aims at (0: exhaust)
};

class TcuStepper {
 public:
  virtual ~TcuStepper() = default;
  // Puts `rx` in the board's receive queue, sets the board tick to now_us, calls Poll() once
  // and returns everything the firmware sent (its own frames, then TCU_SOLENOID_CMD).
  virtual void Step(std::uint64_t now_us, std::span<const hal::CanFrame> rx,
                    std::vector<hal::CanFrame>& tx) = 0;
  // Board counters for metrics (watchdog kicks, queue overflows, last phase, ...).
  [[nodiscard]] virtual nlohmann::json Stats() const = 0;
  // The firmware's own view after the last step (a test double may leave it empty).
  [[nodiscard]] virtual TcuProbe Probe() const { return {}; }
  // End of the run: writes what the stepper records, if anything. False + error on failure.
  virtual bool Finish(std::string& error) {
    (void)error;
    return true;
  }
};

// The TCU's lockstep figures (mode, link counters, board counters): the same for a TCU
// process and an in-process TCU.
[[nodiscard]] nlohmann::json LockstepTcuMetrics(const LockstepTcuLink& link, const TcuStepper& tcu);

// metrics "lockstep.intrusions": {"total", "first": [DescribeIntrusion, ...]}.
[[nodiscard]] nlohmann::json IntrusionsJson(const IntrusionLog& log);

// One line for stderr from a metrics "run" or "tcu" block: how many frames were not `peer`
// ("the TCU's"), by kind, and the first; empty when there were none.
[[nodiscard]] std::string DescribeIntrusions(const nlohmann::json& run, const char* peer);

// One in-process service round: steps a tick if a complete one has arrived (no waiting).
// Returns false on a transport error (link.error() says why).
bool ServiceTcuOnce(LockstepTcuLink& link, TcuStepper& tcu);

// The TCU's block in metrics.json, the same for a dct-tcu process, dct-sil --inproc and the
// bench: the runner's figures (mode, lockstep counters or pacing, board counters) plus these.
// strategy: StrategyName() of the calibration the TCU was given.
[[nodiscard]] nlohmann::json TcuMetrics(nlohmann::json runner, const std::string& transport,
                                        bool calibration_ok, const std::string& strategy, bool ok,
                                        const std::string& error);

struct TcuRunResult {
  bool ok = true;
  std::string error;
  nlohmann::json metrics;  // lockstep counters or real-time pacing figures
};

// After the plant went silent in lockstep: the firmware runs on alone (no input, its clock
// going on from last_tick) as a TCU whose bus went quiet, until it has latched its fault and
// commands zero currents (at most 100 ms). Returns what it commanded (metrics "peer_lost").
[[nodiscard]] nlohmann::json CommandSafeStateAlone(hal_host::CanTransport& bus, TcuStepper& tcu,
                                                   std::uint64_t last_tick);

// --fault kill:dct-tcu@T / stop:dct-tcu@T (docs/sil.md): the signal the TCU process sends
// itself, once, at the start of tick T (lockstep: the plant's tick; real time: the firmware's
// period), before the firmware steps it; signal 0: none.
struct TcuSelfFault {
  std::uint64_t tick = 0;
  int signal = 0;
};

// Lockstep: steps once per complete tick until `stop` is set (polled every 50 ms), or
// until `idle_exit` passes without a tick after the first (0 = never): then the plant is
// lost, and the safe state the firmware commands alone is recorded (metrics "peer_lost").
TcuRunResult RunTcuLockstep(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit,
                            TcuSelfFault self_fault = {});

// Real time: waits for the plant's first frame, then runs Poll() every 1 ms on
// CLOCK_MONOTONIC with whatever frames arrived (latest data), until `stop`.
TcuRunResult RunTcuRealtime(hal_host::CanTransport& bus, TcuStepper& tcu,
                            const std::atomic<bool>& stop, std::chrono::milliseconds idle_exit,
                            TcuSelfFault self_fault = {});

}  // namespace dct::sil
