#pragma once
// A test-local open-loop launch on clutch 1 (no firmware): brake released at 0.2 s, pedal to
// 30 %, fast fill, kiss-point hold, pressure ramp through the slip phase, full pressure after
// lock-up. Same shape as sil/scenarios/open_loop/open_loop_30_flat_one.toml.
#include <algorithm>
#include <array>

#include "dct/plant/plant.hpp"

namespace dct::plant::test {

inline double Ramp(double t, double t0, double t1, double v0, double v1) {
  if (t <= t0) return v0;
  if (t >= t1) return v1;
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

inline constexpr double kLaunchDuration_s = 6.0;

// two_clutch: clutch 2 carries a share of the slip phase (the paper's two-clutch launch).
inline PlantInputs LaunchInputs(double t, bool two_clutch = false, double pedal = 0.3) {
  PlantInputs in;
  in.pedal_position = Ramp(t, 0.3, 0.6, 0.0, pedal);
  in.brake_torque_Nm = t < 0.2 ? 1500.0 : Ramp(t, 0.2, 0.25, 1500.0, 0.0);
  double i1 = 0.0;
  if (t >= 0.25 && t < 0.28) {
    i1 = 0.9;  // fast fill
  } else if (t >= 0.28 && t < 0.5) {
    i1 = 0.24;  // near the kiss point
  } else if (t >= 0.5) {
    i1 = t < 2.0 ? Ramp(t, 0.5, 2.0, 0.26, 0.42) : Ramp(t, 2.5, 3.0, 0.42, 1.0);
  }
  in.solenoid1_current_A = i1;
  if (two_clutch && t >= 0.25 && t < 2.2) {
    in.solenoid2_current_A = t < 0.28 ? 0.9 : Ramp(t, 0.5, 1.2, 0.24, 0.30);
  }
  return in;
}

}  // namespace dct::plant::test
