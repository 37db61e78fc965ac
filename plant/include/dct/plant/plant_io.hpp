#pragma once
// What the plant takes in and gives out each 1 ms exchange period. This is the contract
// between plant/ and whoever drives it (dct-plant-sim, the SIL plant process, tests).
// SI units throughout. Field names are stable; add fields, do not rename them.

#include <cstdint>

namespace dct::plant {

// The TCU's engine torque intervention as the engine ECU receives it (docs/plant-model.md
// section 4): none = the ECU ignores engine_torque_request_Nm (the behaviour before the
// intervention existed, bit for bit); limit = it delivers at most that net torque; set = it
// delivers that net torque (air path up and down, spark path down only). Values as the catalogue's
// TCU_ENGINE_REQUEST.TorqueRequestType (0, 1, 2).
enum class EngineTorqueRequestType : std::uint8_t { kNone = 0, kLimit = 1, kSet = 2 };

// Actuator commands and driver/environment inputs, held constant over one exchange period.
struct PlantInputs {
  double solenoid1_current_A = 0.0;      // commanded VFS current, clutch 1
  double solenoid2_current_A = 0.0;      // commanded VFS current, clutch 2
  double throttle_request = 0.0;         // TCU throttle request, 0..1
  bool throttle_request_active = false;  // false: the ECU follows the pedal
  double pedal_position = 0.0;           // driver's accelerator pedal, 0..1
  double brake_torque_Nm = 0.0;          // total service-brake torque at the wheels, >= 0
  double road_grade = 0.0;               // rise over run (0.10 = 10 % uphill)
  // TCU engine torque intervention (TCU_ENGINE_REQUEST); the request is net crank torque, the
  // same quantity as engine_torque_estimate_Nm. Clamped to -500..1500 Nm; an unknown type is
  // treated as none and flagged in input_clamped.
  EngineTorqueRequestType engine_torque_request_type = EngineTorqueRequestType::kNone;
  double engine_torque_request_Nm = 0.0;
  // The clutch torques the TCU reports on the vehicle CAN (TCU_STATUS Clutch1/2TorqueTarget),
  // read only by the ESP's hill-hold (docs/plant-model.md section 17), as a real ESP reads the
  // powertrain's torque. valid: received and not timed out. Clamped to 0..1100 Nm.
  bool reported_clutch_torque_valid = false;
  double reported_clutch1_torque_Nm = 0.0;
  double reported_clutch2_torque_Nm = 0.0;
};

enum class ClutchState : std::uint8_t { kOpen, kSlipping, kLocked };

// What sensors and the engine ECU report, plus the model's truth for traces and tests.
struct PlantOutputs {
  double time_s = 0.0;
  // Sensors (what goes on the bus)
  double engine_speed_rad_s = 0.0;
  double engine_torque_estimate_Nm = 0.0;  // the ECU's net torque estimate
  double throttle_position = 0.0;          // actual throttle, 0..1
  bool idle_governor_active = false;
  double drum_speed_rad_s = 0.0;
  double input_shaft1_speed_rad_s = 0.0;  // clutch hub 1 / gear 1 side
  double input_shaft2_speed_rad_s = 0.0;
  double output_shaft_speed_rad_s = 0.0;
  double wheel_speed_rad_s = 0.0;           // mean of the two driven wheels
  double clutch1_pressure_sensor_Pa = 0.0;  // with sensor resolution and noise
  double clutch2_pressure_sensor_Pa = 0.0;
  // Truth
  double vehicle_speed_m_s = 0.0;
  double vehicle_accel_m_s2 = 0.0;
  double jerk_m_s3 = 0.0;
  double clutch1_pressure_Pa = 0.0;
  double clutch2_pressure_Pa = 0.0;
  double clutch1_torque_Nm = 0.0;  // torque transmitted drum -> hub, positive forward
  double clutch2_torque_Nm = 0.0;
  double clutch1_slip_rad_s = 0.0;  // drum speed - hub speed
  double clutch2_slip_rad_s = 0.0;
  ClutchState clutch1_state = ClutchState::kOpen;
  ClutchState clutch2_state = ClutchState::kOpen;
  double engine_torque_Nm = 0.0;  // true net engine torque (with pulsation)
  double solenoid1_coil_current_A = 0.0;
  double solenoid2_coil_current_A = 0.0;
  // Added by the plant owner (additive only):
  double line_pressure_Pa = 0.0;  // supply pressure incl. pump ripple
  double brake_torque_Nm = 0.0;   // actual total brake torque at the wheels
  // The ESP's hill-hold: the brake torque it holds beyond the driver's (0: not holding). The
  // brake's capacity is max(driver's brake, this).
  double hill_hold_torque_Nm = 0.0;
  std::uint32_t clutch1_lock_events = 0;  // slipping -> locked transitions since Reset
  std::uint32_t clutch2_lock_events = 0;
  std::uint32_t clutch1_breakaway_events = 0;  // locked -> slipping transitions since Reset
  std::uint32_t clutch2_breakaway_events = 0;
  bool input_clamped = false;  // an input was non-finite or out of range this period
  // Power flow through the two gear paths (tie-up / circulating power shows here):
  double input_shaft1_torque_Nm = 0.0;  // torque in shaft Kc1, hub 1 -> gear 1, positive forward
  double input_shaft2_torque_Nm = 0.0;
  double gear1_path_power_W = 0.0;  // power delivered by gear 1 into the output shaft
  double gear2_path_power_W = 0.0;  // negative: the path carries power backwards
  // Engine ECU torque intervention:
  double spark_torque_reduction_Nm = 0.0;  // torque removed by spark retard now (>= 0)
  double engine_torque_target_Nm = 0.0;    // the ECU's net torque target (request in force)
  // Lumped clutch temperatures (plates + oil in the pack) and the sump oil temperature the
  // cooling oil comes from; the sensors of PT_CLUTCH_THERMAL (no sensor noise modelled).
  double clutch1_temperature_C = 0.0;
  double clutch2_temperature_C = 0.0;
  double oil_temperature_C = 0.0;
};

}  // namespace dct::plant
