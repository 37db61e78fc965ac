#pragma once
// What the TCU does about each diagnostic (docs/controller.md, "Faults and reactions" has the
// table and the argument for each row):
//   kSafeRamp       safe state; clutches that carry torque are opened along the calibrated
//                   current ramp (safe_ramp.hpp), throttle to idle at once
//   kSafeImmediate  safe state; both currents 0 at once (the ramp would be unsafe or has
//                   nothing to ramp)
//   kDegraded       no safe state: the function that used the signal stops using it and the
//                   launch goes on (the DTC is stored)

#include <cstdint>

#include "dct/tcu/diagnostic.hpp"

namespace dct::tcu {

enum class FaultReaction : std::uint8_t { kSafeRamp, kSafeImmediate, kDegraded };

[[nodiscard]] constexpr FaultReaction ReactionOf(std::uint8_t code) {
  switch (static_cast<Diagnostic>(code)) {
    // Torque against the brake: every further millisecond of clutch torque works against the
    // driver's brake, and the ramp's gain (comfort) is not worth it.
    case Diagnostic::kBrakeAndPedal:
    // More pressure than the current commanded can give: the valve may be stuck open or the
    // sensor reads high. Either way the clutch may carry more torque than the TCU asked for;
    // the ramp, which lowers the current, would leave that torque for its whole length.
    case Diagnostic::kClutch1PressureHigh:
    case Diagnostic::kClutch2PressureHigh:
      return FaultReaction::kSafeImmediate;
    // A sensor reading low against the model: the pressure loop would wind the current up to
    // follow it. Its clutch goes to open loop (the VFS table), the launch goes on.
    case Diagnostic::kClutch1PressureLow:
    case Diagnostic::kClutch2PressureLow:
      return FaultReaction::kDegraded;
    default:
      break;
  }
  // Calibration and start-up (0x0_): nothing is engaged yet and the tables are not trusted.
  // Internal, watchdog reset, task supervision (0x4_): the software's own state is not
  // trusted, not even the ramp's.
  if ((code & 0xF0U) == 0U || (code & 0xF0U) == 0x40U) return FaultReaction::kSafeImmediate;
  // Frame faults (0x1_ .. 0x3_), speed plausibility and frozen signals: the ramp is open loop
  // on the command already sent, needs no received signal, so it is as safe as the cut and
  // bounds the jerk.
  return FaultReaction::kSafeRamp;
}

}  // namespace dct::tcu
