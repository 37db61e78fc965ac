#pragma once
// Builds the plant's sensor frames for firmware tests (catalogue codec, E2E protected).
#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/hal/can_frame.hpp"

namespace dct::tcu::test {

struct SensorValues {
  double p1_Pa = 0, p2_Pa = 0, drum_rad_s = 84, shaft1_rad_s = 0;
  double engine_rad_s = 84, engine_torque_Nm = 10, throttle = 0.05;
  bool idle = true;
  double shaft2_rad_s = 0, output_rad_s = 0, wheel_rad_s = 0, pedal = 0;
  bool brake = true;
  unsigned mode_request = 0;
};

class FrameFactory {
 public:
  // Sensor noise of one LSB on the drum speed, the engine torque and the wheel speed, on every
  // other frame: real sensors never send the same payload for long, and the firmware's
  // frozen-signal check (frozen_signal.hpp) takes a payload that does not move in a launch for
  // a stuck sender.
  bool noise = false;
  bool quiet_fast = false;    // ... but not on PT_CLUTCH_FAST
  bool quiet_engine = false;  // ... nor on ENGINE_STATUS

  hal::CanFrame Fast(const SensorValues& v) {
    namespace m = can::pt_clutch_fast;
    hal::CanFrame f = Empty(can::kPtClutchFast);
    can::EncodeInto(f.data, m::kClutch1Pressure, v.p1_Pa);
    can::EncodeInto(f.data, m::kClutch2Pressure, v.p2_Pa);
    can::EncodeInto(f.data, m::kDrumSpeed, v.drum_rad_s);
    can::EncodeInto(f.data, m::kInputShaft1Speed, v.shaft1_rad_s);
    if (!quiet_fast) Noise(f, m::kDrumSpeed, fast_noise_);
    fast_.Protect(can::kPtClutchFast, f);
    return f;
  }
  hal::CanFrame Engine(const SensorValues& v) {
    namespace m = can::engine_status;
    hal::CanFrame f = Empty(can::kEngineStatus);
    can::EncodeInto(f.data, m::kEngineSpeed, v.engine_rad_s);
    can::EncodeInto(f.data, m::kEngineTorque, v.engine_torque_Nm);
    can::EncodeInto(f.data, m::kThrottlePosition, v.throttle);
    can::InsertRaw(f.data, m::kIdleGovernorActive, v.idle ? 1U : 0U);
    if (!quiet_engine) Noise(f, m::kEngineTorque, engine_noise_);
    engine_.Protect(can::kEngineStatus, f);
    return f;
  }
  hal::CanFrame Vehicle(const SensorValues& v) {
    namespace m = can::vehicle_status;
    hal::CanFrame f = Empty(can::kVehicleStatus);
    can::EncodeInto(f.data, m::kInputShaft2Speed, v.shaft2_rad_s);
    can::EncodeInto(f.data, m::kOutputShaftSpeed, v.output_rad_s);
    can::EncodeInto(f.data, m::kWheelSpeed, v.wheel_rad_s);
    can::EncodeInto(f.data, m::kPedalPosition, v.pedal);
    can::InsertRaw(f.data, m::kBrakePressed, v.brake ? 1U : 0U);
    can::InsertRaw(f.data, m::kLaunchModeRequest, v.mode_request);
    Noise(f, m::kWheelSpeed, vehicle_noise_);
    vehicle_.Protect(can::kVehicleStatus, f);
    return f;
  }
  // Re-protects a frame whose payload a test changed (so only the change is wrong).
  static void Reprotect(const can::MessageSpec& spec, hal::CanFrame& f) {
    f.data[0] = can::E2eCrc(f.data, spec.dlc, spec.e2e_data_id);
  }

 private:
  static hal::CanFrame Empty(const can::MessageSpec& spec) {
    hal::CanFrame f;
    f.id = spec.id;
    f.dlc = spec.dlc;
    return f;
  }
  void Noise(hal::CanFrame& f, const can::SignalSpec& s, bool& odd) {
    odd = !odd;
    const std::uint32_t raw = can::ExtractRaw(f.data, s);
    if (noise && odd) can::InsertRaw(f.data, s, raw > 0U ? raw - 1U : raw + 1U);
  }
  can::E2eSender fast_, engine_, vehicle_;
  bool fast_noise_ = false, engine_noise_ = false, vehicle_noise_ = false;
};

}  // namespace dct::tcu::test
