// The plant's bus interface: sensor frames decode back to the plant's values, TCU frames are
// checked before they act, and lost commands time out to the safe actuator values.
#include <gtest/gtest.h>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/sil/bridge/plant_bridge.hpp"
#include "dct/sil/keys.hpp"

namespace dct::sil {
namespace {

const secoc::KeyFile kKeys = GenerateKeys();  // this test's own, random

// The TCU's side of SecOC: its secured frames, as its firmware sends them.
class TcuAuth {
 public:
  explicit TcuAuth(const secoc::KeyFile& keys = kKeys) : key_(*keys.Find(can::Node::kTcu)) {}
  hal::CanFrame Secured(hal::CanFrame f) {
    const can::MessageSpec& spec =
        f.id == can::kTcuStatus.id ? can::kTcuStatus : can::kTcuEngineRequest;
    EXPECT_TRUE(
        hal::IsOk(secoc::SecureFrame(f.id == can::kTcuStatus.id ? status_ : request_, spec, f)));
    return f;
  }

 private:
  crypto::Cmac key_;
  secoc::Transmitter request_{key_, can::kTcuEngineRequest.e2e_data_id};
  secoc::Transmitter status_{key_, can::kTcuStatus.e2e_data_id};
};

hal::CanFrame SolenoidFrame(can::E2eSender& sender, double i1_A, double i2_A) {
  hal::CanFrame f{};
  f.id = can::kTcuSolenoidCmd.id;
  f.dlc = can::kTcuSolenoidCmd.dlc;
  EXPECT_TRUE(can::EncodeInto(f.data, can::tcu_solenoid_cmd::kSolenoid1Current, i1_A));
  EXPECT_TRUE(can::EncodeInto(f.data, can::tcu_solenoid_cmd::kSolenoid2Current, i2_A));
  sender.Protect(can::kTcuSolenoidCmd, f);
  return f;
}

constexpr DriverSwitches kTwoClutch{can::Raw(can::LaunchMode::kTwoClutch)};

TEST(PlantBridge, SensorFramesCarryThePlantValuesAndPassE2e) {
  PlantBridge bridge(kKeys);
  plant::PlantOutputs out;
  out.clutch1_pressure_sensor_Pa = 812e3;
  out.drum_speed_rad_s = 250.0;
  out.input_shaft1_speed_rad_s = -3.5;
  out.engine_speed_rad_s = 260.0;
  out.engine_torque_estimate_Nm = -12.25;
  plant::PlantInputs driver;
  driver.pedal_position = 0.5;
  driver.brake_torque_Nm = 800.0;
  hal::CanFrame frames[kMaxSensorFramesPerTick];
  can::E2eReceiver fast_rx, engine_rx, vehicle_rx;

  // ENGINE_STATUS at tick % 10 == 8, VEHICLE_STATUS at 4 (outside the TCU's strategy run).
  ASSERT_EQ(bridge.PackSensorFrames(8, out, driver, kTwoClutch, frames), 2U);  // fast + engine
  EXPECT_EQ(frames[0].id, can::kPtClutchFast.id);
  EXPECT_EQ(frames[0].timestamp_us, 8000U);
  EXPECT_TRUE(can::E2eStatusIsUsable(fast_rx.Check(can::kPtClutchFast, frames[0])));
  EXPECT_NEAR(can::DecodePhysical<double>(frames[0].data, can::pt_clutch_fast::kClutch1Pressure),
              812e3, 500.0);
  EXPECT_NEAR(can::DecodePhysical<double>(frames[0].data, can::pt_clutch_fast::kInputShaft1Speed),
              -3.5, 0.025);
  EXPECT_EQ(frames[1].id, can::kEngineStatus.id);
  EXPECT_TRUE(can::E2eStatusIsUsable(engine_rx.Check(can::kEngineStatus, frames[1])));
  EXPECT_NEAR(can::DecodePhysical<double>(frames[1].data, can::engine_status::kEngineTorque),
              -12.25, 0.125);

  ASSERT_EQ(bridge.PackSensorFrames(9, out, driver, kTwoClutch, frames), 1U);  // fast only
  EXPECT_EQ(can::E2eCounter(frames[0].data), 1U);
  EXPECT_EQ(frames[0].timestamp_us, 9000U);
  ASSERT_EQ(bridge.PackSensorFrames(0, out, driver, kTwoClutch, frames), 1U);  // fast only

  ASSERT_EQ(bridge.PackSensorFrames(4, out, driver, kTwoClutch, frames), 2U);  // fast + vehicle
  EXPECT_EQ(frames[1].id, can::kVehicleStatus.id);
  EXPECT_TRUE(can::E2eStatusIsUsable(vehicle_rx.Check(can::kVehicleStatus, frames[1])));
  EXPECT_EQ(can::ExtractRaw(frames[1].data, can::vehicle_status::kBrakePressed), 1U);
  EXPECT_EQ(can::ExtractRaw(frames[1].data, can::vehicle_status::kLaunchModeRequest),
            can::Raw(can::LaunchMode::kTwoClutch));
}

TEST(PlantBridge, SolenoidCommandAppliesAndTimesOutToZero) {
  PlantBridge bridge(kKeys);
  can::E2eSender tcu;
  plant::PlantInputs in;
  bridge.UpdateActuators(0, in);
  EXPECT_EQ(in.solenoid1_current_A, 0.0);  // nothing received yet: normally low

  EXPECT_EQ(bridge.ApplyTcuFrame(SolenoidFrame(tcu, 0.6, 0.25), 1000), TcuFrameResult::kApplied);
  bridge.UpdateActuators(1000, in);
  EXPECT_NEAR(in.solenoid1_current_A, 0.6, 25e-6);
  EXPECT_NEAR(in.solenoid2_current_A, 0.25, 25e-6);

  const std::uint64_t timeout_us = can::kTcuSolenoidCmd.timeout_ms * kTickPeriod_us;
  bridge.UpdateActuators(1000 + timeout_us, in);  // exactly at the limit: still valid
  EXPECT_NEAR(in.solenoid1_current_A, 0.6, 25e-6);
  bridge.UpdateActuators(1001 + timeout_us, in);
  EXPECT_EQ(in.solenoid1_current_A, 0.0);
  EXPECT_EQ(in.solenoid2_current_A, 0.0);
  EXPECT_EQ(bridge.counters().solenoid_timeouts, 1U);
}

TEST(PlantBridge, RejectsCorruptShortAndUnknownFrames) {
  PlantBridge bridge(kKeys);
  can::E2eSender tcu;
  hal::CanFrame f = SolenoidFrame(tcu, 0.5, 0.0);
  f.data[3] ^= 0x01;  // corrupt a payload bit
  EXPECT_EQ(bridge.ApplyTcuFrame(f, 0), TcuFrameResult::kE2eRejected);
  hal::CanFrame shortf = SolenoidFrame(tcu, 0.5, 0.0);
  shortf.dlc = 4;
  EXPECT_EQ(bridge.ApplyTcuFrame(shortf, 0), TcuFrameResult::kWrongLength);
  hal::CanFrame unknown{};
  unknown.id = 0x555;
  EXPECT_EQ(bridge.ApplyTcuFrame(unknown, 0), TcuFrameResult::kUnknownId);
  plant::PlantInputs in;
  bridge.UpdateActuators(0, in);
  EXPECT_EQ(in.solenoid1_current_A, 0.0);
  EXPECT_EQ(bridge.counters().e2e_rejected, 1U);
  EXPECT_EQ(bridge.counters().wrong_length, 1U);
  EXPECT_EQ(bridge.counters().unknown_id, 1U);
}

TEST(PlantBridge, EngineTorqueInterventionIsDecodedAndDroppedOnTimeout) {
  PlantBridge bridge(kKeys);
  hal::CanFrame f{};
  f.id = can::kTcuEngineRequest.id;
  f.dlc = can::kTcuEngineRequest.dlc;
  can::InsertRaw(f.data, can::tcu_engine_request::kTorqueRequestType,
                 can::tcu_engine_request::kTorqueRequestLimit);
  can::InsertRaw(f.data, can::tcu_engine_request::kTorqueRequest, 2400);  // -500 + 600 Nm
  can::E2eSender tcu;
  TcuAuth auth;
  tcu.Protect(can::kTcuEngineRequest, f);
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(f), 0), TcuFrameResult::kApplied);
  plant::PlantInputs in;
  bridge.UpdateActuators(1000, in);
  EXPECT_EQ(bridge.engine_torque_request().type, can::tcu_engine_request::kTorqueRequestLimit);
  EXPECT_DOUBLE_EQ(bridge.engine_torque_request().torque_Nm, 100.0);
  EXPECT_EQ(in.engine_torque_request_type, plant::EngineTorqueRequestType::kLimit);
  EXPECT_DOUBLE_EQ(in.engine_torque_request_Nm, 100.0);
  bridge.UpdateActuators(51000, in);  // 50 ms timeout of the catalogue passed
  EXPECT_EQ(bridge.engine_torque_request().type, can::tcu_engine_request::kTorqueRequestNone);
  EXPECT_EQ(in.engine_torque_request_type, plant::EngineTorqueRequestType::kNone);

  can::InsertRaw(f.data, can::tcu_engine_request::kTorqueRequestType, 3);  // not a type
  tcu.Protect(can::kTcuEngineRequest, f);
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(f), 52000), TcuFrameResult::kOutOfRange);
}

TEST(PlantBridge, OutOfRangeCommandIsRejectedWhole) {
  PlantBridge bridge(kKeys);
  hal::CanFrame f{};
  f.id = can::kTcuEngineRequest.id;
  f.dlc = can::kTcuEngineRequest.dlc;
  can::InsertRaw(f.data, can::tcu_engine_request::kThrottleRequest, 1001);  // 1.001 > 1.0
  can::InsertRaw(f.data, can::tcu_engine_request::kRequestActive, 1);
  can::E2eSender tcu;
  TcuAuth auth;
  tcu.Protect(can::kTcuEngineRequest, f);
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(f), 0), TcuFrameResult::kOutOfRange);
  plant::PlantInputs in;
  bridge.UpdateActuators(0, in);
  EXPECT_FALSE(in.throttle_request_active);  // the ECU keeps following the pedal

  can::InsertRaw(f.data, can::tcu_engine_request::kThrottleRequest, 1000);  // 1.0: the limit
  tcu.Protect(can::kTcuEngineRequest, f);
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(f), 1000), TcuFrameResult::kApplied);
  bridge.UpdateActuators(1000, in);
  EXPECT_TRUE(in.throttle_request_active);
  EXPECT_DOUBLE_EQ(in.throttle_request, 1.0);
  hal::CanFrame g{};
  g.id = can::kTcuStatus.id;
  g.dlc = can::kTcuStatus.dlc;
  can::InsertRaw(g.data, can::tcu_status::kClutch1TorqueTarget, 2047);  // 1023.5 Nm: max
  can::E2eSender status;
  status.Protect(can::kTcuStatus, g);
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(g), 0), TcuFrameResult::kApplied);
  EXPECT_EQ(bridge.counters().out_of_range, 1U);
  EXPECT_DOUBLE_EQ(bridge.tcu_status().clutch1_torque_target_Nm, 1023.5);
}

// SecOC: the sensor frames go out secured (after fault injection), the TCU's secured frames
// are accepted only with the TCU's MAC at a fresh freshness value.
TEST(PlantBridge, SecuresVehicleFramesAndChecksTheTcusMac) {
  PlantBridge bridge(kKeys);
  plant::PlantOutputs out;
  out.engine_speed_rad_s = 260.0;
  plant::PlantInputs driver;
  hal::CanFrame frames[kMaxSensorFramesPerTick];
  ASSERT_EQ(bridge.PackSensorFrames(8, out, driver, kTwoClutch, frames), 2U);
  hal::CanFrame fast = frames[0];
  hal::CanFrame engine = frames[1];
  ASSERT_TRUE(bridge.Secure(fast));
  EXPECT_FALSE(fast.fd) << "PT_CLUTCH_FAST stands in for wiring: not secured";
  ASSERT_TRUE(bridge.Secure(engine));
  EXPECT_TRUE(engine.fd);
  EXPECT_EQ(engine.dlc, can::kSecuredFrameBytes);
  crypto::Cmac ecm(*kKeys.Find(can::Node::kEcm));
  secoc::Receiver rx(ecm, can::kEngineStatus.e2e_data_id);
  hal::CanFrame opened = engine;
  ASSERT_EQ(secoc::OpenFrame(rx, can::kEngineStatus, opened), secoc::Verification::kOk);
  can::E2eReceiver e2e;
  EXPECT_TRUE(can::E2eStatusIsUsable(e2e.Check(can::kEngineStatus, opened)));
  EXPECT_NEAR(can::DecodePhysical<double>(opened.data, can::engine_status::kEngineSpeed), 260.0,
              0.01);

  // TCU frames: the genuine one applies, a forgery (another key) and a replay do not.
  hal::CanFrame g{};
  g.id = can::kTcuStatus.id;
  g.dlc = can::kTcuStatus.dlc;
  can::E2eSender status;
  status.Protect(can::kTcuStatus, g);
  TcuAuth genuine;
  TcuAuth forger(GenerateKeys());
  const hal::CanFrame first = genuine.Secured(g);
  EXPECT_EQ(bridge.ApplyTcuFrame(first, 0), TcuFrameResult::kApplied);
  status.Protect(can::kTcuStatus, g);
  EXPECT_EQ(bridge.ApplyTcuFrame(forger.Secured(g), 10000), TcuFrameResult::kNotAuthentic);
  EXPECT_EQ(bridge.ApplyTcuFrame(first, 10000), TcuFrameResult::kReplayed);
  EXPECT_EQ(bridge.ApplyTcuFrame(g, 10000), TcuFrameResult::kNotAuthentic) << "classic frame";
  EXPECT_EQ(bridge.ApplyTcuFrame(genuine.Secured(g), 10000), TcuFrameResult::kApplied);
  EXPECT_EQ(bridge.counters().not_authentic, 2U);
  EXPECT_EQ(bridge.counters().replayed, 1U);
  EXPECT_EQ(bridge.counters().applied, 2U);
}

}  // namespace
}  // namespace dct::sil
