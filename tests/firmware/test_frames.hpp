#pragma once
// Builds the plant's sensor frames for firmware tests (catalogue codec, E2E protected; for
// the Application, ENGINE_STATUS and VEHICLE_STATUS also SecOC secured as on the bus), and the
// SecOC keys of the tests (generated from a seed here: no key is in the repository's code).
#include <cstdint>
#include <random>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/secoc/key_store.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/key_store_nv.hpp"

namespace dct::tcu::test {

// Keys for TCU, ECM and ESP from a seeded generator (a failure reproduces).
inline secoc::KeyFile TestKeys(std::uint64_t seed = 13) {
  std::mt19937_64 rng(seed);
  secoc::KeyFile keys;
  for (const can::Node node : {can::Node::kTcu, can::Node::kEcm, can::Node::kEsp}) {
    secoc::NodeKey& k = keys.keys[keys.count++];
    k.node = node;
    for (std::uint8_t& b : k.key) b = static_cast<std::uint8_t>(rng() | 1U);  // never all zero
  }
  return keys;
}

// Writes the key store record into a board's NV, where Init reads it.
template <class Nv>
[[nodiscard]] bool StoreKeys(Nv& nv, const secoc::KeyFile& keys = TestKeys()) {
  std::uint8_t record[secoc::kKeyStoreRecordBytes] = {};
  return secoc::SerialiseKeyStore(keys, record) &&
         hal::IsOk(nv.Write(kKeyStoreNvOffset, record, sizeof record));
}

// Writes a calibration block and the test keys into a board's NV: what a flashed TCU holds
// before Init.
template <class Nv>
[[nodiscard]] bool StoreCalibration(Nv& nv, const CalibrationBlock& block = DefaultCalibration()) {
  std::uint8_t bytes[kCalibrationBlockBytes] = {};
  SerialiseCalibration(block, bytes);
  return hal::IsOk(nv.Write(0, bytes, sizeof bytes)) && StoreKeys(nv);
}

// The secured frames a TCU sends, opened as the engine ECU would (MAC with the TCU's key).
class TcuFrameOpener {
 public:
  explicit TcuFrameOpener(const secoc::KeyFile& keys = TestKeys())
      : key_(*keys.Find(can::Node::kTcu)) {}
  // True with `f` turned into its classic frame when it is the next authentic frame.
  bool Open(const can::MessageSpec& spec, hal::CanFrame& f) {
    secoc::Receiver& rx = spec.id == can::kTcuStatus.id ? status_ : request_;
    return secoc::OpenFrame(rx, spec, f) == secoc::Verification::kOk;
  }

 private:
  crypto::Cmac key_;
  secoc::Receiver status_{key_, can::kTcuStatus.e2e_data_id};
  secoc::Receiver request_{key_, can::kTcuEngineRequest.e2e_data_id};
};

enum class Frames : std::uint8_t { kClassic, kSecured };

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
  // kClassic: every frame as its E2E-protected classic frame (what RxMonitor checks);
  // kSecured: ENGINE_STATUS and VEHICLE_STATUS as the 12-byte SecOC frames of the bus.
  explicit FrameFactory(Frames kind = Frames::kClassic, const secoc::KeyFile& keys = TestKeys())
      : secured_(kind == Frames::kSecured),
        ecm_(*keys.Find(can::Node::kEcm)),
        esp_(*keys.Find(can::Node::kEsp)) {}
  FrameFactory(const FrameFactory&) = delete;
  FrameFactory& operator=(const FrameFactory&) = delete;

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
    if (secured_) hal::IgnoreError(secoc::SecureFrame(engine_auth_, can::kEngineStatus, f));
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
    if (secured_) hal::IgnoreError(secoc::SecureFrame(vehicle_auth_, can::kVehicleStatus, f));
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
  bool secured_;
  crypto::Cmac ecm_;
  crypto::Cmac esp_;
  secoc::Transmitter engine_auth_{ecm_, can::kEngineStatus.e2e_data_id};
  secoc::Transmitter vehicle_auth_{esp_, can::kVehicleStatus.e2e_data_id};
};

}  // namespace dct::tcu::test
