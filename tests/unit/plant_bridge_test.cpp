// The plant's bus interface: sensor frames decode back to the plant's values, TCU frames are
// checked before they act, and lost commands time out to the safe actuator values.
#include <gtest/gtest.h>

#include <vector>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/sil/bridge/plant_bridge.hpp"
#include "dct/sil/keys.hpp"

namespace dct::sil {
namespace {

const secoc::KeyFile kKeys = GenerateKeys();  // this test's own, random

// The TCU's side of SecOC: its secured frames, as its firmware sends them (TCU_ENGINE_REQUEST,
// TCU_STATUS) and as the SIL's I/O adapter secures the wiring stand-in TCU_SOLENOID_CMD.
class TcuAuth {
 public:
  explicit TcuAuth(const secoc::KeyFile& keys = kKeys) : key_(*keys.Find(can::Node::kTcu)) {}
  hal::CanFrame Secured(hal::CanFrame f) {
    const can::MessageSpec& spec = *can::FindMessage(f.id);
    secoc::Transmitter& tx = f.id == can::kTcuStatus.id        ? status_
                             : f.id == can::kTcuSolenoidCmd.id ? solenoid_
                                                               : request_;
    EXPECT_TRUE(hal::IsOk(secoc::SecureFrame(tx, spec, f)));
    return f;
  }

 private:
  crypto::Cmac key_;
  secoc::Transmitter request_{key_, can::kTcuEngineRequest.e2e_data_id};
  secoc::Transmitter status_{key_, can::kTcuStatus.e2e_data_id};
  secoc::Transmitter solenoid_{key_, can::kTcuSolenoidCmd.e2e_data_id};
};

// TCU_SOLENOID_CMD as the board's driver packs it (classic, E2E), before the adapter secures it.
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
  TcuAuth auth;
  plant::PlantInputs in;
  bridge.UpdateActuators(0, in);
  EXPECT_EQ(in.solenoid1_current_A, 0.0);  // nothing received yet: normally low

  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(SolenoidFrame(tcu, 0.6, 0.25)), 1000),
            TcuFrameResult::kApplied);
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
  TcuAuth auth;
  hal::CanFrame f = SolenoidFrame(tcu, 0.5, 0.0);
  f.data[3] ^= 0x01;  // a payload bit the sender corrupted before securing: E2E finds it
  EXPECT_EQ(bridge.ApplyTcuFrame(auth.Secured(f), 0), TcuFrameResult::kE2eRejected);
  hal::CanFrame on_bus = auth.Secured(SolenoidFrame(tcu, 0.5, 0.0));
  on_bus.data[3] ^= 0x01;  // corrupted on the bus: the MAC fails first
  EXPECT_EQ(bridge.ApplyTcuFrame(on_bus, 0), TcuFrameResult::kNotAuthentic);
  hal::CanFrame shortf = SolenoidFrame(tcu, 0.5, 0.0);
  shortf.dlc = 4;  // not the stand-in's secured frame at all
  EXPECT_EQ(bridge.ApplyTcuFrame(shortf, 0), TcuFrameResult::kNotAuthentic);
  hal::CanFrame unknown{};
  unknown.id = 0x555;
  EXPECT_EQ(bridge.ApplyTcuFrame(unknown, 0), TcuFrameResult::kUnknownId);
  plant::PlantInputs in;
  bridge.UpdateActuators(0, in);
  EXPECT_EQ(in.solenoid1_current_A, 0.0);
  EXPECT_EQ(bridge.counters().e2e_rejected, 1U);
  EXPECT_EQ(bridge.counters().not_authentic, 2U);
  EXPECT_EQ(bridge.counters().solenoid_not_authentic, 2U);
  EXPECT_EQ(bridge.counters().unknown_id, 1U);
}

// The wiring stand-in TCU_SOLENOID_CMD on the SIL's shared bus (issue 13): a foreign node's
// command with a correct E2E CRC and counter, classic or with a guessed MAC, and a replay of
// a genuine one never reach the valves; the genuine stream goes on.
TEST(PlantBridge, ForgedAndReplayedSolenoidCommandsNeverDriveTheValves) {
  PlantBridge bridge(kKeys);
  can::E2eSender tcu;
  can::E2eSender forger_e2e;
  TcuAuth auth;
  TcuAuth forger(GenerateKeys());  // another key: what a node without the TCU's key can do
  std::vector<hal::CanFrame> genuine;
  plant::PlantInputs in;
  std::uint64_t now_us = 0;
  int forgeries = 0;
  int replays = 0;
  for (int k = 0; k < 300; ++k, now_us += 1000) {
    const double i1_A = 0.001 * k;
    genuine.push_back(auth.Secured(SolenoidFrame(tcu, i1_A, 0.0)));
    ASSERT_EQ(bridge.ApplyTcuFrame(genuine.back(), now_us), TcuFrameResult::kApplied) << k;
    hal::CanFrame classic = SolenoidFrame(forger_e2e, 2.0, 2.0);
    EXPECT_EQ(bridge.ApplyTcuFrame(classic, now_us), TcuFrameResult::kNotAuthentic);
    EXPECT_EQ(bridge.ApplyTcuFrame(forger.Secured(SolenoidFrame(forger_e2e, 2.0, 2.0)), now_us),
              TcuFrameResult::kNotAuthentic);
    forgeries += 2;
    if (k >= 5) {
      EXPECT_EQ(bridge.ApplyTcuFrame(genuine[static_cast<std::size_t>(k - 5)], now_us),
                TcuFrameResult::kReplayed);
      ++replays;
    }
    bridge.UpdateActuators(now_us, in);
    EXPECT_NEAR(in.solenoid1_current_A, i1_A, 25e-6) << k;
    EXPECT_EQ(in.solenoid2_current_A, 0.0) << k;
  }
  EXPECT_EQ(bridge.counters().solenoid_not_authentic, static_cast<std::uint32_t>(forgeries));
  EXPECT_EQ(bridge.counters().solenoid_replayed, static_cast<std::uint32_t>(replays));
  EXPECT_EQ(bridge.counters().applied, 300U);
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
  EXPECT_TRUE(fast.fd) << "PT_CLUTCH_FAST, a wiring stand-in, is secured in the SIL too";
  EXPECT_EQ(fast.dlc, can::kSecuredFrameBytes);
  crypto::Cmac io(*kKeys.Find(can::Node::kDctIo));
  secoc::Receiver fast_rx(io, can::kPtClutchFast.e2e_data_id);
  hal::CanFrame fast_opened = fast;
  ASSERT_EQ(secoc::OpenFrame(fast_rx, can::kPtClutchFast, fast_opened), secoc::Verification::kOk);
  EXPECT_EQ(fast_opened.dlc, can::kPtClutchFast.dlc);
  EXPECT_EQ(bridge.counters().pt_clutch_fast_sent, 1U);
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
