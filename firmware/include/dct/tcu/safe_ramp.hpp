#pragma once
// The graceful safe state: how a clutch that carries torque is opened after a fault whose
// reaction is the ramp (fault_reaction.hpp). Not a straight ramp: the driveline answers a
// torque removal with its ~8.7 Hz mode (the half-shafts and tyres wound up by the launch
// torque spring back; period T_m ~ 115 ms), and a straight ramp of tau removes only
// 1 - sin(w tau / 2) / (w tau / 2) of that ringing (19 % at 40 ms). Two half steps tau apart
// leave |cos(w tau / 2)| of it (46 % at 40 ms) and each excites only half of it, so:
//   run 1 .. N:  the current giving the pressure that carries half the clutch's torque
//                (half_uA, computed by the caller from the torque and the VFS table);
//   run N + 1 on: 0 (exhaust),
// with N = SafeRampTime_s (34 ms: the exhaust from the half level takes 7..15 ms more, so the
// torque is gone within 50 ms). Zero vibration would need tau = T_m / 2 (57 ms), over the
// 50 ms. A locked clutch gains nothing: its hold margin takes the exhaust ~25 ms to use up
// (flow-limited, whatever the current), so its torque falls once, late. docs/controller.md,
// "Faults and reactions", has the measured figures.
// Open loop in time: it needs no received signal, so it also serves faults that took the
// sensors away. Integer microamps: the same currents in both arithmetics.
//
// A clutch that carries no torque (open, filling, at the kiss point) and every fault whose
// reaction is kSafeImmediate go to 0 at once, as the safe state always did.

#include <cstdint>

namespace dct::tcu {

class SafeRamp {
 public:
  // half_uA: the current that carries half the torque (never above what was last sent);
  // carrying: the clutch carried torque; ticks: N in 1 ms runs (0: no ramp).
  void Start(const std::uint32_t (&half_uA)[2], const bool (&carrying)[2], std::uint32_t ticks) {
    ticks_ = ticks;
    elapsed_ = 0;
    for (int k = 0; k < 2; ++k) half_uA_[k] = carrying[k] && ticks > 0 ? half_uA[k] : 0U;
  }
  // Both currents 0 from the next run on.
  void Cut() {
    ticks_ = elapsed_ = 0;
    half_uA_[0] = half_uA_[1] = 0;
  }

  // The currents of this 1 ms run.
  void Step(std::uint32_t (&out_uA)[2]) {
    const bool holding = elapsed_ < ticks_;
    if (holding) ++elapsed_;
    for (int k = 0; k < 2; ++k) out_uA[k] = holding ? half_uA_[k] : 0U;
  }

  [[nodiscard]] bool ramping() const {
    return elapsed_ < ticks_ && (half_uA_[0] != 0U || half_uA_[1] != 0U);
  }

 private:
  std::uint32_t ticks_ = 0;
  std::uint32_t elapsed_ = 0;
  std::uint32_t half_uA_[2] = {0, 0};
};

}  // namespace dct::tcu
