#pragma once
// What the UDS server reads from the firmware, already scaled to the integers the DIDs carry
// (docs/diagnostics.md, "Data identifiers"). The application fills it once per request it
// serves (nothing is computed while no request is pending). Freestanding C++17.

#include <cstdint>

namespace dct::uds {

struct LiveData {
  // Conditions for services that would disturb a launch (0x22 conditionsNotCorrect otherwise).
  bool vehicle_moving = false;  // wheel or output shaft turning
  bool launch_active = false;   // launch phase FILL, SLIP, SYNC, LOCKED or ABORT
  // 0x0100 launch state
  std::uint8_t phase = 0;  // can::LaunchPhase
  std::uint8_t mode = 0;   // can::LaunchMode
  bool fault_latched = false;
  std::uint8_t diagnostic = 0;  // can::Diagnostic latched
  // 0x0101, 0x0102 clutch pressures, measured and target, 1 kPa
  std::uint16_t clutch_pressure_kPa[2] = {0, 0};
  std::uint16_t pressure_target_kPa[2] = {0, 0};
  // 0x0103 solenoid current commands, 0.1 mA
  std::uint16_t solenoid_current_100uA[2] = {0, 0};
  // 0x0104 clutch slip (drum - hub k), 0.01 rad/s, signed
  std::int16_t slip_speed_10mrad_s[2] = {0, 0};
  // 0x0105 engine speed 0.1 rad/s; output shaft and wheel speed 0.01 rad/s, signed
  std::uint16_t engine_speed_100mrad_s = 0;
  std::int16_t output_speed_10mrad_s = 0;
  std::int16_t wheel_speed_10mrad_s = 0;
  // 0x0106 clutch torque targets, 0.1 Nm
  std::uint16_t torque_target_100mNm[2] = {0, 0};
  // 0x0107 driver: pedal 0.5 %, brake switch
  std::uint8_t pedal_half_percent = 0;
  bool brake_pressed = false;
  // 0x0110 counters
  std::uint32_t clutch_task_runs = 0;
  std::uint32_t overruns = 0;
  std::uint32_t send_failures = 0;
  std::uint16_t launches = 0;  // READY -> FILL transitions since reset
  // 0xF1A0 / 0xF1A1 build and calibration
  std::uint8_t arithmetic = 0;  // 0 float, 1 fixed point
  std::uint16_t calibration_version = 0;
  std::uint32_t calibration_crc = 0;  // CRC-32 stored with the block in NV
  std::uint8_t strategy = 0;          // LaunchStrategy
  bool calibration_ok = false;
};

}  // namespace dct::uds
