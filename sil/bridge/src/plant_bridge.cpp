#include "dct/sil/bridge/plant_bridge.hpp"

#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/secoc/secured_frame.hpp"

namespace dct::sil {
namespace {

// ENGINE_STATUS on ticks with tick % 10 == 8 and VEHICLE_STATUS with tick % 10 == 4: the
// firmware checks their MACs in runs of their own, never in its 10 ms strategy run (tick % 10
// == 0), nor with its fault-memory record (5) or the 40 ms ring update (39 of 40); the strategy
// uses ENGINE_STATUS 2 ms old (docs/secoc.md, "The firmware's receive and send path").
constexpr std::uint64_t kStatusTickPhase = 8;
constexpr std::uint64_t kVehicleTickPhase = 4;
// PT_CLUTCH_THERMAL on ticks with tick % 100 == 7: never with the two secured frames, and
// the firmware's 10 ms window on run 7, which has no MAC, strategy or fault-memory work.
constexpr std::uint64_t kThermalTickPhase = 7;
constexpr double kBrakePressedThreshold_Nm = 1.0;  // assumed: brake switch closes above 1 Nm

hal::CanFrame EmptyFrame(const can::MessageSpec& spec, std::uint64_t time_us) {
  hal::CanFrame f{};
  f.id = spec.id;
  f.dlc = spec.dlc;
  f.timestamp_us = time_us;
  return f;
}

bool IsDue(std::uint64_t tick, const can::MessageSpec& spec, std::uint64_t phase) {
  return tick % spec.cycle_ms == phase;
}

static_assert(static_cast<std::uint32_t>(plant::EngineTorqueRequestType::kLimit) ==
                      can::tcu_engine_request::kTorqueRequestLimit &&
                  static_cast<std::uint32_t>(plant::EngineTorqueRequestType::kSet) ==
                      can::tcu_engine_request::kTorqueRequestSet,
              "the plant's request types are the catalogue's values");

bool TimedOut(std::uint64_t now_us, std::uint64_t last_us, const can::MessageSpec& spec) {
  return now_us - last_us > static_cast<std::uint64_t>(spec.timeout_ms) * kTickPeriod_us;
}

}  // namespace

PlantBridge::PlantBridge(const secoc::KeyFile& keys) {
  // A missing key leaves the Cmac unset (all-zero round keys): no frame of that node verifies.
  if (const crypto::Aes128Key* k = keys.Find(can::Node::kTcu)) tcu_key_.SetKey(*k);
  if (const crypto::Aes128Key* k = keys.Find(can::Node::kEcm)) ecm_key_.SetKey(*k);
  if (const crypto::Aes128Key* k = keys.Find(can::Node::kEsp)) esp_key_.SetKey(*k);
  if (const crypto::Aes128Key* k = keys.Find(can::Node::kDctIo)) io_key_.SetKey(*k);
}

bool PlantBridge::HasKeys(const secoc::KeyFile& keys) {
  return keys.Find(can::Node::kTcu) != nullptr && keys.Find(can::Node::kEcm) != nullptr &&
         keys.Find(can::Node::kEsp) != nullptr && keys.Find(can::Node::kDctIo) != nullptr;
}

bool PlantBridge::Secure(hal::CanFrame& frame) {
  if (frame.id == can::kEngineStatus.id) {
    if (!hal::IsOk(secoc::SecureFrame(engine_auth_, can::kEngineStatus, frame))) return false;
    ++counters_.engine_status_sent;
  } else if (frame.id == can::kVehicleStatus.id) {
    if (!hal::IsOk(secoc::SecureFrame(vehicle_auth_, can::kVehicleStatus, frame))) return false;
    ++counters_.vehicle_status_sent;
  } else if (frame.id == can::kPtClutchFast.id) {
    if (!hal::IsOk(secoc::SecureFrame(fast_auth_, can::kPtClutchFast, frame))) return false;
    ++counters_.pt_clutch_fast_sent;
  } else if (frame.id == can::kPtClutchThermal.id) {
    if (!hal::IsOk(secoc::SecureFrame(thermal_auth_, can::kPtClutchThermal, frame))) return false;
    ++counters_.pt_clutch_thermal_sent;
  }
  return true;
}

std::size_t PlantBridge::PackSensorFrames(std::uint64_t tick, const plant::PlantOutputs& out,
                                          const plant::PlantInputs& driver,
                                          const DriverSwitches& switches,
                                          hal::CanFrame (&frames)[kMaxSensorFramesPerTick]) {
  const std::uint64_t time_us = tick * kTickPeriod_us;
  std::size_t n = 0;
  {
    namespace m = can::pt_clutch_fast;
    hal::CanFrame f = EmptyFrame(can::kPtClutchFast, time_us);
    can::EncodeInto(f.data, m::kClutch1Pressure, out.clutch1_pressure_sensor_Pa);
    can::EncodeInto(f.data, m::kClutch2Pressure, out.clutch2_pressure_sensor_Pa);
    can::EncodeInto(f.data, m::kDrumSpeed, out.drum_speed_rad_s);
    can::EncodeInto(f.data, m::kInputShaft1Speed, out.input_shaft1_speed_rad_s);
    fast_sender_.Protect(can::kPtClutchFast, f);
    frames[n++] = f;
  }
  if (IsDue(tick, can::kEngineStatus, kStatusTickPhase)) {
    namespace m = can::engine_status;
    hal::CanFrame f = EmptyFrame(can::kEngineStatus, time_us);
    can::EncodeInto(f.data, m::kEngineSpeed, out.engine_speed_rad_s);
    can::EncodeInto(f.data, m::kEngineTorque, out.engine_torque_estimate_Nm);
    can::EncodeInto(f.data, m::kThrottlePosition, out.throttle_position);
    can::InsertRaw(f.data, m::kIdleGovernorActive, out.idle_governor_active ? 1U : 0U);
    engine_sender_.Protect(can::kEngineStatus, f);
    frames[n++] = f;
  }
  if (IsDue(tick, can::kVehicleStatus, kVehicleTickPhase)) {
    namespace m = can::vehicle_status;
    hal::CanFrame f = EmptyFrame(can::kVehicleStatus, time_us);
    can::EncodeInto(f.data, m::kInputShaft2Speed, out.input_shaft2_speed_rad_s);
    can::EncodeInto(f.data, m::kOutputShaftSpeed, out.output_shaft_speed_rad_s);
    can::EncodeInto(f.data, m::kWheelSpeed, out.wheel_speed_rad_s);
    can::EncodeInto(f.data, m::kPedalPosition, driver.pedal_position);
    can::InsertRaw(f.data, m::kBrakePressed,
                   driver.brake_torque_Nm > kBrakePressedThreshold_Nm ? 1U : 0U);
    can::InsertRaw(f.data, m::kLaunchModeRequest, switches.launch_mode_request);
    vehicle_sender_.Protect(can::kVehicleStatus, f);
    frames[n++] = f;
  }
  if (IsDue(tick, can::kPtClutchThermal, kThermalTickPhase)) {
    namespace m = can::pt_clutch_thermal;
    hal::CanFrame f = EmptyFrame(can::kPtClutchThermal, time_us);
    can::EncodeInto(f.data, m::kClutch1Temperature, out.clutch1_temperature_C);
    can::EncodeInto(f.data, m::kClutch2Temperature, out.clutch2_temperature_C);
    can::EncodeInto(f.data, m::kOilTemperature, out.oil_temperature_C);
    thermal_sender_.Protect(can::kPtClutchThermal, f);
    frames[n++] = f;
  }
  return n;
}

TcuFrameResult PlantBridge::Count(TcuFrameResult r) {
  switch (r) {
    case TcuFrameResult::kApplied:
      ++counters_.applied;
      break;
    case TcuFrameResult::kUnknownId:
      ++counters_.unknown_id;
      break;
    case TcuFrameResult::kWrongLength:
      ++counters_.wrong_length;
      break;
    case TcuFrameResult::kE2eRejected:
      ++counters_.e2e_rejected;
      break;
    case TcuFrameResult::kOutOfRange:
      ++counters_.out_of_range;
      break;
    case TcuFrameResult::kNotAuthentic:
      ++counters_.not_authentic;
      break;
    case TcuFrameResult::kReplayed:
      ++counters_.replayed;
      break;
  }
  return r;
}

namespace {
// The SecOC check of a secured TCU frame; on success `frame` is the classic frame it carries.
TcuFrameResult Authenticate(secoc::Receiver& rx, const can::MessageSpec& spec,
                            hal::CanFrame& frame) {
  switch (secoc::OpenFrame(rx, spec, frame)) {
    case secoc::Verification::kOk:
      return TcuFrameResult::kApplied;
    case secoc::Verification::kStaleFreshness:
      return TcuFrameResult::kReplayed;
    case secoc::Verification::kWrongLength:
    case secoc::Verification::kWrongMac:
      break;
  }
  return TcuFrameResult::kNotAuthentic;
}
}  // namespace

TcuFrameResult PlantBridge::ApplyTcuFrame(const hal::CanFrame& frame, std::uint64_t now_us) {
  hal::CanFrame opened = frame;
  if (frame.id == can::kTcuSolenoidCmd.id) {
    const TcuFrameResult a = Authenticate(solenoid_auth_, can::kTcuSolenoidCmd, opened);
    counters_.solenoid_accepted += a == TcuFrameResult::kApplied ? 1U : 0U;
    counters_.solenoid_not_authentic += a == TcuFrameResult::kNotAuthentic ? 1U : 0U;
    counters_.solenoid_replayed += a == TcuFrameResult::kReplayed ? 1U : 0U;
    return Count(a == TcuFrameResult::kApplied ? ApplySolenoidCmd(opened, now_us) : a);
  }
  if (frame.id == can::kTcuEngineRequest.id) {
    const TcuFrameResult a = Authenticate(request_auth_, can::kTcuEngineRequest, opened);
    return Count(a == TcuFrameResult::kApplied ? ApplyEngineRequest(opened, now_us) : a);
  }
  if (frame.id == can::kTcuStatus.id) {
    const TcuFrameResult a = Authenticate(status_auth_, can::kTcuStatus, opened);
    return Count(a == TcuFrameResult::kApplied ? ApplyStatus(opened, now_us) : a);
  }
  if (frame.id == can::kTcuAdaptation.id) return Count(ApplyAdaptation(frame));
  if (frame.id == can::kTcuClutchThermal.id) return Count(ApplyThermal(frame));
  if (frame.id == can::kTcuMuSlope.id) return Count(ApplyMuSlope(frame));
  return Count(TcuFrameResult::kUnknownId);
}

namespace {
// Length, E2E and range checks shared by every protected TCU frame.
TcuFrameResult CheckFrame(const can::MessageSpec& spec, const hal::CanFrame& frame,
                          can::E2eReceiver& receiver) {
  if (frame.dlc != spec.dlc || frame.fd) return TcuFrameResult::kWrongLength;
  if (!can::E2eStatusIsUsable(receiver.Check(spec, frame))) return TcuFrameResult::kE2eRejected;
  if (!can::AllSignalsInRange(spec, frame.data)) return TcuFrameResult::kOutOfRange;
  return TcuFrameResult::kApplied;
}
}  // namespace

TcuFrameResult PlantBridge::ApplySolenoidCmd(const hal::CanFrame& frame, std::uint64_t now_us) {
  const TcuFrameResult r = CheckFrame(can::kTcuSolenoidCmd, frame, solenoid_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_solenoid_cmd;
  solenoid1_current_A_ = can::DecodePhysical<double>(frame.data, m::kSolenoid1Current);
  solenoid2_current_A_ = can::DecodePhysical<double>(frame.data, m::kSolenoid2Current);
  solenoid_ = {true, now_us, false};
  return r;
}

TcuFrameResult PlantBridge::ApplyEngineRequest(const hal::CanFrame& frame, std::uint64_t now_us) {
  const TcuFrameResult r = CheckFrame(can::kTcuEngineRequest, frame, engine_request_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_engine_request;
  throttle_request_ = can::DecodePhysical<double>(frame.data, m::kThrottleRequest);
  throttle_request_active_ = can::ExtractRaw(frame.data, m::kRequestActive) != 0U;
  torque_request_.type =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kTorqueRequestType));
  torque_request_.torque_Nm = can::DecodePhysical<double>(frame.data, m::kTorqueRequest);
  engine_request_ = {true, now_us, false};
  return r;
}

TcuFrameResult PlantBridge::ApplyStatus(const hal::CanFrame& frame, std::uint64_t now_us) {
  const TcuFrameResult r = CheckFrame(can::kTcuStatus, frame, status_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_status;
  status_.received = true;
  status_time_us_ = now_us;
  status_.phase = static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kPhase));
  status_.launch_mode = static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kLaunchMode));
  status_.fault_latched = can::ExtractRaw(frame.data, m::kFaultLatched) != 0U;
  status_.diagnostic_code =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kDiagnosticCode));
  status_.overrun_count = static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kOverrunCount));
  status_.clutch1_torque_target_Nm =
      can::DecodePhysical<double>(frame.data, m::kClutch1TorqueTarget);
  status_.clutch2_torque_target_Nm =
      can::DecodePhysical<double>(frame.data, m::kClutch2TorqueTarget);
  return r;
}

TcuFrameResult PlantBridge::ApplyAdaptation(const hal::CanFrame& frame) {
  const TcuFrameResult r = CheckFrame(can::kTcuAdaptation, frame, adaptation_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_adaptation;
  adaptation_.received = true;
  adaptation_.kiss_pressure_Pa[0] =
      can::DecodePhysical<double>(frame.data, m::kClutch1KissPressure);
  adaptation_.kiss_pressure_Pa[1] =
      can::DecodePhysical<double>(frame.data, m::kClutch2KissPressure);
  adaptation_.friction_factor[0] =
      can::DecodePhysical<double>(frame.data, m::kClutch1FrictionFactor);
  adaptation_.friction_factor[1] =
      can::DecodePhysical<double>(frame.data, m::kClutch2FrictionFactor);
  adaptation_.adapted_launches[0] =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kClutch1AdaptedLaunches));
  adaptation_.adapted_launches[1] =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kClutch2AdaptedLaunches));
  return r;
}

TcuFrameResult PlantBridge::ApplyMuSlope(const hal::CanFrame& frame) {
  const TcuFrameResult r = CheckFrame(can::kTcuMuSlope, frame, mu_slope_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_mu_slope;
  mu_slope_.received = true;
  mu_slope_.mu_slope_per_rad_s[0] = can::DecodePhysical<double>(frame.data, m::kClutch1MuSlope);
  mu_slope_.mu_slope_per_rad_s[1] = can::DecodePhysical<double>(frame.data, m::kClutch2MuSlope);
  mu_slope_.judder_prone[0] = can::ExtractRaw(frame.data, m::kClutch1JudderProne) != 0U;
  mu_slope_.judder_prone[1] = can::ExtractRaw(frame.data, m::kClutch2JudderProne) != 0U;
  mu_slope_.slope_launches[0] =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kClutch1SlopeLaunches));
  mu_slope_.slope_launches[1] =
      static_cast<std::uint8_t>(can::ExtractRaw(frame.data, m::kClutch2SlopeLaunches));
  return r;
}

TcuFrameResult PlantBridge::ApplyThermal(const hal::CanFrame& frame) {
  const TcuFrameResult r = CheckFrame(can::kTcuClutchThermal, frame, thermal_receiver_);
  if (r != TcuFrameResult::kApplied) return r;
  namespace m = can::tcu_clutch_thermal;
  thermal_.received = true;
  thermal_.temperature_C[0] = can::DecodePhysical<double>(frame.data, m::kClutch1Temperature);
  thermal_.temperature_C[1] = can::DecodePhysical<double>(frame.data, m::kClutch2Temperature);
  thermal_.derated[0] = can::ExtractRaw(frame.data, m::kClutch1Derated) != 0U;
  thermal_.derated[1] = can::ExtractRaw(frame.data, m::kClutch2Derated) != 0U;
  thermal_.launch_derating = can::DecodePhysical<double>(frame.data, m::kLaunchDerating);
  thermal_.temperature_valid = can::ExtractRaw(frame.data, m::kTemperatureValid) != 0U;
  return r;
}

void PlantBridge::UpdateActuators(std::uint64_t now_us, plant::PlantInputs& inputs) {
  const bool solenoid_ok =
      solenoid_.received && !TimedOut(now_us, solenoid_.time_us, can::kTcuSolenoidCmd);
  if (solenoid_.received && !solenoid_ok && !solenoid_.timed_out) {
    solenoid_.timed_out = true;
    ++counters_.solenoid_timeouts;
  }
  inputs.solenoid1_current_A = solenoid_ok ? solenoid1_current_A_ : 0.0;
  inputs.solenoid2_current_A = solenoid_ok ? solenoid2_current_A_ : 0.0;

  const bool request_ok = engine_request_.received &&
                          !TimedOut(now_us, engine_request_.time_us, can::kTcuEngineRequest);
  if (engine_request_.received && !request_ok && !engine_request_.timed_out) {
    engine_request_.timed_out = true;
    ++counters_.engine_request_timeouts;
  }
  inputs.throttle_request = request_ok ? throttle_request_ : 0.0;
  inputs.throttle_request_active = request_ok && throttle_request_active_;
  torque_request_in_force_ = request_ok ? torque_request_ : EngineTorqueRequestView{};
  inputs.engine_torque_request_type =
      static_cast<plant::EngineTorqueRequestType>(torque_request_in_force_.type);
  inputs.engine_torque_request_Nm = torque_request_in_force_.torque_Nm;

  // The ESP reads the TCU's clutch torques off the vehicle CAN for its hill-hold; a lost
  // TCU_STATUS (past its timeout) is no torque report (the ESP then holds to its time limit).
  const bool status_ok = status_.received && !TimedOut(now_us, status_time_us_, can::kTcuStatus);
  inputs.reported_clutch_torque_valid = status_ok;
  inputs.reported_clutch1_torque_Nm = status_ok ? status_.clutch1_torque_target_Nm : 0.0;
  inputs.reported_clutch2_torque_Nm = status_ok ? status_.clutch2_torque_target_Nm : 0.0;
}

}  // namespace dct::sil
