#pragma once
// THE message catalogue: every CAN frame that crosses between the TCU and the rest of the
// vehicle (in SIL: the plant process, which plays ECM, ESP and DCT_IO). Firmware and host code
// both read it; the DBC file docs/dct.dbc is generated from it (dct-dbc) and a test keeps the
// two equal. The SIL bench's own frames are in dct/can/bench_messages.hpp, not here.
//
// Bus: CAN FD, 11-bit identifiers, nominal 1 Mbit/s, data phase 2 Mbit/s. The four
// vehicle-network messages (ENGINE_STATUS, VEHICLE_STATUS, TCU_ENGINE_REQUEST, TCU_STATUS) are
// secured (MessageSpec::secured: 12-byte CAN FD frames with a SecOC authenticator); the three
// wiring stand-ins (PT_CLUTCH_FAST, PT_CLUTCH_THERMAL, TCU_SOLENOID_CMD: wires on a board) are
// secured the same way, by the SIL's boundary, not the firmware (MessageSpec::wiring_stand_in,
// docs/can-bus.md, docs/secoc.md). Worst-case load is
// computed in docs/can-bus.md (and checked by a test) from the cycles and lengths below.
//
// Encodings shared by several signals (all little-endian):
//   shaft speed   14 bit, 0.05 rad/s, offset -100 rad/s  -> -100 .. 719.15 rad/s
//   pressure      12 bit, 1 kPa                          ->    0 .. 4.095 MPa
//   current       16 bit, 50 uA                          ->    0 .. 3.27675 A
//   temperature   12 bit, 0.1 C, offset -40 C            ->  -40 .. 369.5 C

#include <cstddef>

#include "dct/can/spec.hpp"
#include "dct/can/values.hpp"

namespace dct::can {

// The catalogue is laid out by hand as a table (a signal or a message per row, in DBC order):
// clang-format would put every positional field of a MessageSpec on a line of its own.
// clang-format off

namespace detail {
inline constexpr double kSpeedScale_rad_s = 0.05;
inline constexpr double kSpeedOffset_rad_s = -100.0;
inline constexpr double kSpeedMax_rad_s = 719.15;
inline constexpr double kPressureScale_Pa = 1000.0;
inline constexpr double kPressureMax_Pa = 4.095e6;
inline constexpr double kCurrentScale_A = 50e-6;
inline constexpr double kCurrentMax_A = 3.27675;
inline constexpr double kTemperatureScale_C = 0.1;
inline constexpr double kTemperatureOffset_C = -40.0;
inline constexpr double kTemperatureMax_C = 369.5;

constexpr SignalSpec Crc() { return {"CRC", kE2eCrcStartBit, 8, false, 1, 0, 0, 255, ""}; }
constexpr SignalSpec Counter() {
  return {"Counter", kE2eCounterStartBit, 4, false, 1, 0, 0, 14, ""};
}
constexpr SignalSpec ShaftSpeed(const char* name, std::uint8_t start_bit) {
  return {name, start_bit, 14, false, kSpeedScale_rad_s, kSpeedOffset_rad_s,
          kSpeedOffset_rad_s, kSpeedMax_rad_s, "rad/s"};
}
constexpr SignalSpec Pressure(const char* name, std::uint8_t start_bit) {
  return {name, start_bit, 12, false, kPressureScale_Pa, 0, 0, kPressureMax_Pa, "Pa"};
}
constexpr SignalSpec Current(const char* name, std::uint8_t start_bit) {
  return {name, start_bit, 16, false, kCurrentScale_A, 0, 0, kCurrentMax_A, "A"};
}
constexpr SignalSpec Temperature(const char* name, std::uint8_t start_bit) {
  return {name, start_bit, 12, false, kTemperatureScale_C, kTemperatureOffset_C,
          kTemperatureOffset_C, kTemperatureMax_C, "degC"};
}
}  // namespace detail

// ---------------------------------------------------------------------------------------
// ECM, ESP, DCT_IO -> TCU (in SIL: dct-plant -> dct-tcu)
// ---------------------------------------------------------------------------------------

// 0x100 PT_CLUTCH_FAST, 1 ms: what the 1 ms clutch task closes its loops on.
namespace pt_clutch_fast {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kClutch1Pressure = detail::Pressure("Clutch1Pressure", 12);
inline constexpr SignalSpec kClutch2Pressure = detail::Pressure("Clutch2Pressure", 24);
inline constexpr SignalSpec kDrumSpeed = detail::ShaftSpeed("DrumSpeed", 36);
inline constexpr SignalSpec kInputShaft1Speed = detail::ShaftSpeed("InputShaft1Speed", 50);
inline constexpr const SignalSpec* kSignals[] = {&kCrc, &kCounter, &kClutch1Pressure,
                                                 &kClutch2Pressure, &kDrumSpeed,
                                                 &kInputShaft1Speed};
}  // namespace pt_clutch_fast
inline constexpr MessageSpec kPtClutchFast{
    "PT_CLUTCH_FAST", 0x100, 8, 1, 10, Node::kDctIo, Node::kTcu, true, 0x0100,
    pt_clutch_fast::kSignals, sizeof(pt_clutch_fast::kSignals) / sizeof(void*),
    "Clutch pressures (sensors) and clutch drum / input shaft 1 speeds", true, true};

// 0x110 ENGINE_STATUS, 10 ms: the engine ECU's view of the engine.
namespace engine_status {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kEngineSpeed{"EngineSpeed", 12, 16, false, 0.02, 0, 0, 1310.7,
                                         "rad/s"};
inline constexpr SignalSpec kEngineTorque{"EngineTorque", 28, 13, false, 0.25, -500, -500,
                                          1547.75, "Nm"};
inline constexpr SignalSpec kThrottlePosition{"ThrottlePosition", 41, 10, false, 0.001, 0, 0,
                                              1.0, ""};
inline constexpr SignalSpec kIdleGovernorActive =
    Enumerated({"IdleGovernorActive", 51, 1, false, 1, 0, 0, 1, ""}, kActiveValues);
inline constexpr const SignalSpec* kSignals[] = {&kCrc,          &kCounter,
                                                 &kEngineSpeed,  &kEngineTorque,
                                                 &kThrottlePosition, &kIdleGovernorActive};
}  // namespace engine_status
inline constexpr MessageSpec kEngineStatus{
    "ENGINE_STATUS", 0x110, 8, 10, 50, Node::kEcm, Node::kTcu, true, 0x0110,
    engine_status::kSignals, sizeof(engine_status::kSignals) / sizeof(void*),
    "Engine speed, the ECU's net torque estimate and the actual throttle position (0..1)", true};

// 0x120 VEHICLE_STATUS, 10 ms: slow transmission speeds and the driver's inputs. Sent as the
// ESP's frame (wheel speed, brake switch); it also carries what a vehicle would wire to the
// TCU or send from the ECM (input shaft 2 and output shaft speeds, pedal, launch-mode switch),
// kept in one frame as the bench has always sent it.
namespace vehicle_status {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kInputShaft2Speed = detail::ShaftSpeed("InputShaft2Speed", 12);
inline constexpr SignalSpec kOutputShaftSpeed = detail::ShaftSpeed("OutputShaftSpeed", 26);
inline constexpr SignalSpec kWheelSpeed{"WheelSpeed", 40, 12, false, 0.05, -20, -20, 184.75,
                                        "rad/s"};
inline constexpr SignalSpec kPedalPosition{"PedalPosition", 52, 8, false, 0.004, 0, 0, 1.0,
                                           ""};
inline constexpr SignalSpec kBrakePressed =
    Enumerated({"BrakePressed", 60, 1, false, 1, 0, 0, 1, ""}, kBrakeValues);
// Driver's launch-mode switch (LaunchMode; 0 = the calibration's default).
inline constexpr SignalSpec kLaunchModeRequest =
    Enumerated({"LaunchModeRequest", 61, 2, false, 1, 0, 0, 2, ""}, kLaunchModeValues);
inline constexpr const SignalSpec* kSignals[] = {&kCrc,           &kCounter,
                                                 &kInputShaft2Speed, &kOutputShaftSpeed,
                                                 &kWheelSpeed,    &kPedalPosition,
                                                 &kBrakePressed,  &kLaunchModeRequest};
}  // namespace vehicle_status
inline constexpr MessageSpec kVehicleStatus{
    "VEHICLE_STATUS", 0x120, 8, 10, 50, Node::kEsp, Node::kTcu, true, 0x0120,
    vehicle_status::kSignals, sizeof(vehicle_status::kSignals) / sizeof(void*),
    "Input shaft 2, output shaft and mean driven-wheel speeds; pedal (0..1), brake switch, launch-mode switch", true};

// 0x130 PT_CLUTCH_THERMAL, 100 ms: the transmission's temperature sensing (in SIL: the
// plant's lumped clutch temperatures and its sump oil temperature, docs/plant-model.md
// section 16). Wiring stand-in like PT_CLUTCH_FAST: secured by the SIL's boundary only. A slow
// frame: a pack's temperature moves with a 7 s time constant.
namespace pt_clutch_thermal {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kClutch1Temperature = detail::Temperature("Clutch1Temperature", 12);
inline constexpr SignalSpec kClutch2Temperature = detail::Temperature("Clutch2Temperature", 24);
inline constexpr SignalSpec kOilTemperature = detail::Temperature("OilTemperature", 36);
inline constexpr const SignalSpec* kSignals[] = {&kCrc, &kCounter, &kClutch1Temperature,
                                                 &kClutch2Temperature, &kOilTemperature};
}  // namespace pt_clutch_thermal
inline constexpr MessageSpec kPtClutchThermal{
    "PT_CLUTCH_THERMAL", 0x130, 6, 100, 500, Node::kDctIo, Node::kTcu, true, 0x0130,
    pt_clutch_thermal::kSignals, sizeof(pt_clutch_thermal::kSignals) / sizeof(void*),
    "Clutch 1 and clutch 2 pack temperatures and the sump oil temperature (sensors)", true, true};

// ---------------------------------------------------------------------------------------
// TCU -> DCT_IO, ECM (in SIL: dct-tcu -> dct-plant)
// ---------------------------------------------------------------------------------------

// 0x0A0 TCU_SOLENOID_CMD, 1 ms: commanded VFS currents (the smart solenoid driver's input).
namespace tcu_solenoid_cmd {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kSolenoid1Current = detail::Current("Solenoid1Current", 16);
inline constexpr SignalSpec kSolenoid2Current = detail::Current("Solenoid2Current", 32);
inline constexpr const SignalSpec* kSignals[] = {&kCrc, &kCounter, &kSolenoid1Current,
                                                 &kSolenoid2Current};
}  // namespace tcu_solenoid_cmd
inline constexpr MessageSpec kTcuSolenoidCmd{
    "TCU_SOLENOID_CMD", 0x0A0, 6, 1, 10, Node::kTcu, Node::kDctIo, true, 0x00A0,
    tcu_solenoid_cmd::kSignals, sizeof(tcu_solenoid_cmd::kSignals) / sizeof(void*),
    "Clutch 1 and clutch 2 VFS current commands", true, true};

// 0x0B0 TCU_ENGINE_REQUEST, 10 ms: throttle and engine torque intervention requests to the
// engine ECU. TorqueRequestType: 0 none, 1 limit (the ECU delivers at most TorqueRequest),
// 2 set (the ECU delivers TorqueRequest); TorqueRequest is net engine torque, same encoding
// as ENGINE_STATUS.EngineTorque.
namespace tcu_engine_request {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kThrottleRequest{"ThrottleRequest", 12, 10, false, 0.001, 0, 0,
                                             1.0, ""};
inline constexpr SignalSpec kRequestActive =
    Enumerated({"RequestActive", 22, 1, false, 1, 0, 0, 1, ""}, kActiveValues);
inline constexpr SignalSpec kTorqueRequestType =
    Enumerated({"TorqueRequestType", 23, 2, false, 1, 0, 0, 2, ""}, kTorqueRequestTypeValues);
inline constexpr SignalSpec kTorqueRequest{"TorqueRequest", 25, 13, false, 0.25, -500, -500,
                                           1547.75, "Nm"};
inline constexpr std::uint32_t kTorqueRequestNone = Raw(TorqueRequestType::kNone);
inline constexpr std::uint32_t kTorqueRequestLimit = Raw(TorqueRequestType::kLimit);
inline constexpr std::uint32_t kTorqueRequestSet = Raw(TorqueRequestType::kSet);
inline constexpr const SignalSpec* kSignals[] = {&kCrc,           &kCounter,
                                                 &kThrottleRequest, &kRequestActive,
                                                 &kTorqueRequestType, &kTorqueRequest};
}  // namespace tcu_engine_request
inline constexpr MessageSpec kTcuEngineRequest{
    "TCU_ENGINE_REQUEST", 0x0B0, 5, 10, 50, Node::kTcu, Node::kEcm, true, 0x00B0,
    tcu_engine_request::kSignals, sizeof(tcu_engine_request::kSignals) / sizeof(void*),
    "Throttle position request (0..1; inactive: the ECU follows the pedal) and engine torque "
    "intervention (TorqueRequestType none, limit or set; net torque in Nm)", true};

// 0x3A0 TCU_STATUS, 10 ms: phase, mode, diagnostics and the torque targets, for the bench.
namespace tcu_status {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kPhase =
    Enumerated({"Phase", 12, 4, false, 1, 0, 0, 15, ""}, kLaunchPhaseValues);
inline constexpr SignalSpec kLaunchMode =
    Enumerated({"LaunchMode", 16, 2, false, 1, 0, 0, 3, ""}, kLaunchModeValues);
inline constexpr SignalSpec kFaultLatched =
    Enumerated({"FaultLatched", 18, 1, false, 1, 0, 0, 1, ""}, kFaultLatchedValues);
inline constexpr SignalSpec kDiagnosticCode =
    Enumerated({"DiagnosticCode", 19, 8, false, 1, 0, 0, 255, ""}, kDiagnosticValues);
inline constexpr SignalSpec kOverrunCount{"OverrunCount", 27, 8, false, 1, 0, 0, 255, ""};
inline constexpr SignalSpec kClutch1TorqueTarget{"Clutch1TorqueTarget", 35, 11, false, 0.5, 0,
                                                 0, 1023.5, "Nm"};
inline constexpr SignalSpec kClutch2TorqueTarget{"Clutch2TorqueTarget", 46, 11, false, 0.5, 0,
                                                 0, 1023.5, "Nm"};
inline constexpr const SignalSpec* kSignals[] = {
    &kCrc,           &kCounter,      &kPhase,
    &kLaunchMode,    &kFaultLatched, &kDiagnosticCode,
    &kOverrunCount,  &kClutch1TorqueTarget, &kClutch2TorqueTarget};
}  // namespace tcu_status
inline constexpr MessageSpec kTcuStatus{
    "TCU_STATUS", 0x3A0, 8, 10, 50, Node::kTcu, Node::kEcm, true, 0x03A0,
    tcu_status::kSignals, sizeof(tcu_status::kSignals) / sizeof(void*),
    "Launch phase, launch mode, latched diagnostic, task overruns, clutch torque targets", true};

// 0x3B0 TCU_ADAPTATION, 100 ms: the adaptation's estimates per clutch (docs/controller.md,
// "Adaptation"): kiss point, friction factor (true / model torque per pressure; the
// torque-to-pressure slope in force is the calibration's over it) and the launches adapted
// (its confidence; saturating at 7 on the bus, the update gain is settled after 4). For the
// bench and service tools: no ECU acts on it, so it is classic and E2E-protected but not
// SecOC-secured (a MAC costs the firmware about 700 instructions, docs/porting.md).
namespace tcu_adaptation {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kClutch1KissPressure = detail::Pressure("Clutch1KissPressure", 12);
inline constexpr SignalSpec kClutch1FrictionFactor{"Clutch1FrictionFactor", 24, 11, false, 0.001,
                                                   0, 0, 2.047, ""};
inline constexpr SignalSpec kClutch1AdaptedLaunches{"Clutch1AdaptedLaunches", 35, 3, false, 1, 0,
                                                    0, 7, ""};
inline constexpr SignalSpec kClutch2KissPressure = detail::Pressure("Clutch2KissPressure", 38);
inline constexpr SignalSpec kClutch2FrictionFactor{"Clutch2FrictionFactor", 50, 11, false, 0.001,
                                                   0, 0, 2.047, ""};
inline constexpr SignalSpec kClutch2AdaptedLaunches{"Clutch2AdaptedLaunches", 61, 3, false, 1, 0,
                                                    0, 7, ""};
inline constexpr const SignalSpec* kSignals[] = {
    &kCrc,           &kCounter,
    &kClutch1KissPressure, &kClutch1FrictionFactor, &kClutch1AdaptedLaunches,
    &kClutch2KissPressure, &kClutch2FrictionFactor, &kClutch2AdaptedLaunches};
}  // namespace tcu_adaptation
inline constexpr MessageSpec kTcuAdaptation{
    "TCU_ADAPTATION", 0x3B0, 8, 100, 500, Node::kTcu, Node::kTester, true, 0x03B0,
    tcu_adaptation::kSignals, sizeof(tcu_adaptation::kSignals) / sizeof(void*),
    "Adapted kiss point, friction factor and launches adapted (confidence) per clutch"};

// 0x3B8 TCU_CLUTCH_THERMAL, 100 ms: the TCU's thermal view (docs/controller.md, "Thermal
// derating"): the pack temperatures it last received, which clutches it derates, the launch's
// derating factor in force (1 = none) and whether the temperatures are current (a good
// PT_CLUTCH_THERMAL within its timeout). For the bench and service tools, as TCU_ADAPTATION:
// classic and E2E-protected, not SecOC-secured.
namespace tcu_clutch_thermal {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kClutch1Temperature = detail::Temperature("Clutch1Temperature", 12);
inline constexpr SignalSpec kClutch2Temperature = detail::Temperature("Clutch2Temperature", 24);
inline constexpr SignalSpec kClutch1Derated =
    Enumerated({"Clutch1Derated", 36, 1, false, 1, 0, 0, 1, ""}, kDeratedValues);
inline constexpr SignalSpec kClutch2Derated =
    Enumerated({"Clutch2Derated", 37, 1, false, 1, 0, 0, 1, ""}, kDeratedValues);
inline constexpr SignalSpec kLaunchDerating{"LaunchDerating", 38, 10, false, 0.001, 0, 0, 1.023,
                                            ""};
inline constexpr SignalSpec kTemperatureValid =
    Enumerated({"TemperatureValid", 48, 1, false, 1, 0, 0, 1, ""}, kValidValues);
inline constexpr const SignalSpec* kSignals[] = {
    &kCrc,           &kCounter,          &kClutch1Temperature, &kClutch2Temperature,
    &kClutch1Derated, &kClutch2Derated, &kLaunchDerating,     &kTemperatureValid};
}  // namespace tcu_clutch_thermal
inline constexpr MessageSpec kTcuClutchThermal{
    "TCU_CLUTCH_THERMAL", 0x3B8, 7, 100, 500, Node::kTcu, Node::kTester, true, 0x03B8,
    tcu_clutch_thermal::kSignals, sizeof(tcu_clutch_thermal::kSignals) / sizeof(void*),
    "Clutch temperatures as the TCU sees them, derated clutches, launch derating factor"};

// 0x3B4 TCU_MU_SLOPE, 100 ms: the mu-v slope monitor (docs/controller.md, "Mu-v slope
// monitor"): per clutch the estimated relative slope of the friction against slip speed
// (1e-5 /(rad/s), offset -0.01024; negative: the friction falls with slip), whether the TCU
// treats the clutch as judder-prone, and the launches whose slope was fitted (its confidence,
// saturating at 7). For the bench and service tools, as TCU_ADAPTATION: classic and
// E2E-protected, not SecOC-secured.
namespace tcu_mu_slope {
inline constexpr SignalSpec kCrc = detail::Crc();
inline constexpr SignalSpec kCounter = detail::Counter();
inline constexpr SignalSpec kClutch1MuSlope{"Clutch1MuSlope", 12, 11, false, 1e-5, -0.01024,
                                            -0.01024, 0.01023, "s/rad"};
inline constexpr SignalSpec kClutch1JudderProne =
    Enumerated({"Clutch1JudderProne", 23, 1, false, 1, 0, 0, 1, ""}, kJudderProneValues);
inline constexpr SignalSpec kClutch1SlopeLaunches{"Clutch1SlopeLaunches", 24, 3, false, 1, 0, 0,
                                                  7, ""};
inline constexpr SignalSpec kClutch2MuSlope{"Clutch2MuSlope", 27, 11, false, 1e-5, -0.01024,
                                            -0.01024, 0.01023, "s/rad"};
inline constexpr SignalSpec kClutch2JudderProne =
    Enumerated({"Clutch2JudderProne", 38, 1, false, 1, 0, 0, 1, ""}, kJudderProneValues);
inline constexpr SignalSpec kClutch2SlopeLaunches{"Clutch2SlopeLaunches", 39, 3, false, 1, 0, 0,
                                                  7, ""};
inline constexpr const SignalSpec* kSignals[] = {
    &kCrc,           &kCounter,
    &kClutch1MuSlope, &kClutch1JudderProne, &kClutch1SlopeLaunches,
    &kClutch2MuSlope, &kClutch2JudderProne, &kClutch2SlopeLaunches};
}  // namespace tcu_mu_slope
inline constexpr MessageSpec kTcuMuSlope{
    "TCU_MU_SLOPE", 0x3B4, 6, 100, 500, Node::kTcu, Node::kTester, true, 0x03B4,
    tcu_mu_slope::kSignals, sizeof(tcu_mu_slope::kSignals) / sizeof(void*),
    "Mu-v slope estimate, judder-prone flag and launches fitted (confidence) per clutch"};

// Every message, for iteration (DBC generation, bus-load computation, id lookup).
inline constexpr const MessageSpec* kAllMessages[] = {
    &kPtClutchFast,   &kEngineStatus,     &kVehicleStatus,   &kPtClutchThermal,
    &kTcuSolenoidCmd, &kTcuEngineRequest, &kTcuStatus,     &kTcuAdaptation, &kTcuMuSlope,
    &kTcuClutchThermal};
inline constexpr std::size_t kMessageCount = sizeof(kAllMessages) / sizeof(kAllMessages[0]);

// Null when the id is not in the catalogue.
constexpr const MessageSpec* FindMessage(std::uint32_t id) {
  for (const MessageSpec* m : kAllMessages) {
    if (m->id == id) return m;
  }
  return nullptr;
}

// clang-format on

}  // namespace dct::can
