#pragma once
// Task check-in for the watchdog: the 1 ms run kicks only when every task has reported alive
// within its allowance (hal/watchdog.hpp). A loop that stops is caught by the watchdog's own
// timeout; this catches a task that stops running while the loop goes on (a due flag that
// never comes true, an early return on an error path).
//
// Allowances count 1 ms runs, not microseconds, so a late host (the SIL on a loaded PC, whose
// wake-ups can be 10 ms late) is never mistaken for a stuck task: lateness is the overrun
// counter's business. The clutch task must check in on every run; the strategy task once per
// strategy window (kStrategyDivider runs when no period was missed, fewer after overruns).

#include <cstdint>

namespace dct::tcu {

enum class SupervisedTask : std::uint8_t { kClutch = 0, kStrategy = 1 };
inline constexpr std::uint8_t kSupervisedTaskCount = 2;

class TaskSupervisor {
 public:
  // allowance_runs[t]: how many consecutive runs task t may miss its check-in before it is
  // stuck (1: it must check in on every run).
  explicit constexpr TaskSupervisor(const std::uint32_t (&allowance_runs)[kSupervisedTaskCount])
      : allowance_{allowance_runs[0], allowance_runs[1]} {}

  // Start of a 1 ms run: every task is one run further from its last check-in.
  void BeginRun() {
    for (std::uint32_t& s : since_) {
      if (s < kSaturated) ++s;
    }
  }
  void CheckIn(SupervisedTask task) { since_[static_cast<std::uint8_t>(task)] = 0; }

  // End of a run: true when every task checked in within its allowance (the kick may go out).
  [[nodiscard]] bool AllAlive() const {
    for (std::uint8_t t = 0; t < kSupervisedTaskCount; ++t) {
      if (since_[t] >= allowance_[t]) return false;
    }
    return true;
  }
  [[nodiscard]] std::uint32_t runs_since_check_in(SupervisedTask task) const {
    return since_[static_cast<std::uint8_t>(task)];
  }
  // A new start (power-on, ECUReset): every task counts as just checked in.
  void Reset() {
    for (std::uint32_t& s : since_) s = 0;
  }

 private:
  static constexpr std::uint32_t kSaturated = 0xFFFFFFFFU;
  std::uint32_t allowance_[kSupervisedTaskCount];
  std::uint32_t since_[kSupervisedTaskCount] = {0, 0};
};

}  // namespace dct::tcu
