// The ESP's hill-hold (hill-start assist), the brake system's part of a start on a grade
// (docs/plant-model.md section 17).
#include <algorithm>
#include <cmath>

#include "dct/plant/plant.hpp"

namespace dct::plant {

// Once per exchange period, with the state at its start. Armed while the driver's brake holds
// the car at rest on a grade of at least min_grade; once the driver's brake falls below the
// held torque T_h = m g r (sin(alpha) + margin), the ESP keeps up to L = min(T_h, the driver's
// torque of the period before) and lets it fall with the powertrain's reported wheel torque,
// T_esp = min(L, max(0, T_h - T_w)) (a dip of T_w raises it again up to L: no roll-back on a
// transient); after max_hold_time_s the limit L ramps out at release_rate_Nm_s. Once T_esp
// reaches 0 it is released until the next stop on a grade. Returns T_esp (0: not holding).
double Plant::HillHold(const PlantInputs& in) {
  const HillHoldParams& h = p_.hill_hold;
  HillHoldState& s = s_.hill_hold;
  const double driver_Nm = in.brake_torque_Nm;
  const double previous_driver_Nm = s.driver_Nm;
  s.driver_Nm = driver_Nm;
  if (!h.enabled || in.road_grade < h.min_grade) {
    s.mode = HillHoldMode::kOff;
    s.torque_Nm = s.limit_Nm = s.hold_time_s = 0.0;
    return 0.0;
  }
  const VehicleParams& v = p_.vehicle;
  const double r = v.tyre_radius_m;
  // The ESP's grade: its longitudinal accelerometer at rest reads g sin(alpha).
  const double grade_sin = in.road_grade / std::sqrt(1.0 + in.road_grade * in.road_grade);
  const double weight_Nm = v.mass_kg * v.gravity_m_s2 * r;
  const double grade_Nm = weight_Nm * grade_sin;  // the brake torque that just holds the car
  const double held_Nm = weight_Nm * (grade_sin + h.grade_margin);
  const auto& w = s_.speed_rad_s;
  const double speed_m_s = std::max(
      {std::abs(VehicleSpeed()), std::abs(r * w[kWheelHubLeft]), std::abs(r * w[kWheelHubRight])});
  const bool at_rest = speed_m_s < h.standstill_speed_m_s;
  switch (s.mode) {
    case HillHoldMode::kOff:
      if (at_rest && driver_Nm >= grade_Nm) s.mode = HillHoldMode::kArmed;
      break;
    case HillHoldMode::kArmed:
      if (!at_rest) {
        s.mode = HillHoldMode::kOff;  // moving under the driver's brake: no hill start
      } else if (driver_Nm < held_Nm) {
        s.mode = HillHoldMode::kHolding;  // the driver lifts off: the ESP keeps the pressure
        s.limit_Nm = std::min(held_Nm, previous_driver_Nm);
        s.hold_time_s = 0.0;
      }
      break;
    case HillHoldMode::kHolding:
      if (at_rest && driver_Nm >= held_Nm) {  // braking again: the driver's brake holds
        s.mode = HillHoldMode::kArmed;
        s.torque_Nm = s.limit_Nm = s.hold_time_s = 0.0;
      }
      break;
  }
  if (s.mode != HillHoldMode::kHolding) return 0.0;
  // The powertrain's wheel torque from the TCU's reported clutch torques and the ratios the
  // ESP is coded with: T_w = i_fd (i1 T_c1 + i2 T_c2).
  const DrivelineParams& d = p_.driveline;
  const double wheel_Nm =
      in.reported_clutch_torque_valid
          ? d.final_drive_ratio * (d.gear1_ratio * in.reported_clutch1_torque_Nm +
                                   d.gear2_ratio * in.reported_clutch2_torque_Nm)
          : 0.0;
  s.hold_time_s += kExchangePeriod_s;
  if (s.hold_time_s > h.max_hold_time_s) {
    s.limit_Nm = std::max(0.0, s.limit_Nm - h.release_rate_Nm_s * kExchangePeriod_s);
  }
  s.torque_Nm = std::min(s.limit_Nm, std::max(0.0, held_Nm - wheel_Nm));
  if (s.torque_Nm <= 0.0) {
    s.mode = HillHoldMode::kOff;  // released: nothing more until the next stop on a grade
    s.torque_Nm = s.limit_Nm = 0.0;
  }
  return s.torque_Nm;
}

}  // namespace dct::plant
