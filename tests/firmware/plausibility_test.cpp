// Plausibility beyond E2E (issue 13 part 2), on the application with synthetic frames, both
// arithmetics: every check detects its fault with its diagnostic at the debounce docs state
// (docs/controller.md, "Plausibility"), with its reaction (cut, ramp or degraded), and does
// not trip on consistent signals. The nominal launches on the plant are the closed-loop tests'
// (they fail on any fault); the safe ramp's closed-loop figures are firmware_safe_ramp_test.
#include <gtest/gtest.h>

#include <cstdint>

#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/application.hpp"
#include "dct/uds/dtc_memory.hpp"
#include "test_frames.hpp"

namespace dct::tcu {
namespace {

using hal::memory::MemoryBoard;

template <class A>
class PlausibilityTest : public ::testing::Test {
 protected:
  void SetUp() override { Store(DefaultCalibration()); }
  void Store(const CalibrationBlock& block) {
    ASSERT_TRUE(test::StoreCalibration(board.nv, block));
    make.noise = true;
    ASSERT_EQ(app.Init(), hal::Status::kOk);
  }
  // One 1 ms run at t = k ms (frames as the plant sends them), k counted by the fixture.
  void Tick() {
    if (follow_model) v.p1_Pa = ToDouble(app.plausibility().model_pressure(0));
    Deliver(make.Fast(v));
    if (k % 10 == 8) Deliver(make.Engine(v));  // as the SIL's ECM and ESP send them
    if (k % 10 == 4) Deliver(make.Vehicle(v));
    board.tick.Set(k * 1000);
    app.Poll();
    hal::CanFrame sent;
    while (hal::IsOk(board.can.TakeSent(sent))) {
    }
    ++k;
  }
  void Ticks(int n) {
    for (int i = 0; i < n; ++i) Tick();
  }
  // Runs until the fault latches (at most `limit` runs); the run it latched in, or -1.
  std::int64_t UntilLatched(int limit) {
    for (int i = 0; i < limit; ++i) {
      const std::uint64_t run = k;
      Tick();
      if (app.fault_latched()) return static_cast<std::int64_t>(run);
    }
    return -1;
  }
  // Brake released, 50 % pedal, the pressure sensor reading what the VFS model gives: in slip
  // after the fill, nothing implausible.
  void LaunchIntoSlip() {
    v.brake = false;
    v.pedal = 0.5;
    v.engine_rad_s = v.drum_rad_s = 250.0;  // above the 50 % target: the clutch torque builds
    follow_model = true;
    Ticks(300);
    ASSERT_EQ(app.phase(), Phase::kSlip);
    ASSERT_FALSE(app.fault_latched()) << int{app.diagnostic()};
    ASSERT_GT(ToDouble(app.clutch_torque_target(0)), 1.0);
  }
  // The car rolling at 10 rad/s of output shaft, the shafts geared to it.
  void Roll() {
    v.output_rad_s = 10.0;
    v.shaft1_rad_s = 37.8;
    v.shaft2_rad_s = 21.8;
  }
  std::uint32_t current(int k_clutch) const {
    return board.solenoids.current_uA(k_clutch == 0 ? hal::SolenoidChannel::kClutch1
                                                    : hal::SolenoidChannel::kClutch2);
  }
  // The signal checks sample on runs 3, 13, 23 ...: the first sample at or after run `from`.
  static std::uint64_t Sample(std::uint64_t from) { return from + (13U - from % 10U) % 10U; }
  std::uint8_t DtcStatus(Diagnostic d) const {
    return app.diagnostics().dtcs().status(uds::DtcIndexOf(static_cast<std::uint8_t>(d)));
  }
  void Deliver(const hal::CanFrame& f) { ASSERT_TRUE(hal::IsOk(board.can.Deliver(f))); }

  MemoryBoard board;
  Application<MemoryBoard, A> app{board};
  test::FrameFactory make{test::Frames::kSecured};
  test::SensorValues v;
  std::uint64_t k = 0;
  bool follow_model = false;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(PlausibilityTest, Arithmetics);

TYPED_TEST(PlausibilityTest, ConsistentSignalsDoNotTripInReadyOrInALaunch) {
  this->v.output_rad_s = 0.0;
  this->Ticks(500);  // held at rest, pre-filled
  EXPECT_FALSE(this->app.fault_latched());
  this->LaunchIntoSlip();
  this->Ticks(500);
  EXPECT_FALSE(this->app.fault_latched()) << int{this->app.diagnostic()};
  EXPECT_FALSE(this->app.plausibility().pressure_low(0));
  EXPECT_FALSE(this->app.plausibility().pressure_low(1));
  EXPECT_TRUE(this->app.plausibility().tested(Diagnostic::kClutch1PressureHigh));
}

// Brake and pedal (> 10 %) together for 20 samples (200 ms): 0x51, both currents 0 in that run
// (no ramp: the clutch would work against the brake).
TYPED_TEST(PlausibilityTest, BrakeWithPedalLatchesAfter200msAndCutsAtOnce) {
  this->Ticks(100);  // braked at rest: the comfort pre-fill has the clutch near the kiss point
  ASSERT_GT(this->current(0), 0U);
  this->v.pedal = 0.5;
  while (this->k % 10 != 4) this->Tick();  // the next VEHICLE_STATUS carries the pedal
  const std::uint64_t first = this->k;
  EXPECT_EQ(this->UntilLatched(400), static_cast<std::int64_t>(this->Sample(first) + 190));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kBrakeAndPedal));
  EXPECT_EQ(this->current(0), 0U);
  EXPECT_EQ(this->current(1), 0U);
  this->Ticks(10);
  EXPECT_NE(this->DtcStatus(Diagnostic::kBrakeAndPedal) & uds::kConfirmedDtc, 0U);
}

TYPED_TEST(PlausibilityTest, BrakeWithALightPedalIsNotAFault) {
  this->v.pedal = 0.08;  // under the 10 % threshold: a foot resting on the pedal
  this->Ticks(1000);
  EXPECT_FALSE(this->app.fault_latched());
}

// Engine and drum 30 rad/s apart (threshold 25) for 5 samples (50 ms): 0x52.
TYPED_TEST(PlausibilityTest, EngineAgainstDrumSpeedLatchesAfter50ms) {
  this->Ticks(100);
  this->v.drum_rad_s = this->v.engine_rad_s + 30.0;
  const std::uint64_t first = this->k;  // PT_CLUTCH_FAST: every run
  EXPECT_EQ(this->UntilLatched(200), static_cast<std::int64_t>(this->Sample(first) + 40));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kEngineDrumSpeed));
}

TYPED_TEST(PlausibilityTest, EngineAndDrumWithinTheBandAreNotAFault) {
  this->v.drum_rad_s = this->v.engine_rad_s + 20.0;
  this->Ticks(1000);
  EXPECT_FALSE(this->app.fault_latched());
}

// Input shafts against the output speed x gear ratio (3.78, 3.78 x 0.5767): 15 rad/s, 5
// samples (50 ms).
TYPED_TEST(PlausibilityTest, ShaftSpeedsAgainstOutputSpeedLatchAfter50ms) {
  this->v.brake = true;
  this->v.output_rad_s = 10.0;
  this->v.shaft1_rad_s = 37.8 + 10.0;  // within the band: not a fault
  this->v.shaft2_rad_s = 10.0 * 3.78 * 0.5767 - 10.0;
  this->Ticks(500);
  ASSERT_FALSE(this->app.fault_latched()) << int{this->app.diagnostic()};
  this->v.shaft1_rad_s = 37.8 + 16.0;
  const std::uint64_t first = this->k;
  EXPECT_EQ(this->UntilLatched(200), static_cast<std::int64_t>(this->Sample(first) + 40));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kShaft1OutputSpeed));
}

TYPED_TEST(PlausibilityTest, Shaft2AgainstOutputSpeedLatchesAfter50ms) {
  this->v.output_rad_s = 10.0;
  this->v.shaft1_rad_s = 37.8;
  this->v.shaft2_rad_s = 21.8;
  this->Ticks(100);
  this->v.shaft2_rad_s = 21.8 + 16.0;
  while (this->k % 10 != 4) this->Tick();  // VEHICLE_STATUS carries shaft 2
  const std::uint64_t first = this->k;
  EXPECT_EQ(this->UntilLatched(200), static_cast<std::int64_t>(this->Sample(first) + 40));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kShaft2OutputSpeed));
}

// A sensor above the VFS model's pressure by more than 150 kPa + 25 % for 50 ms in slip: 0x55,
// cut at once (the clutch may carry more than commanded).
TYPED_TEST(PlausibilityTest, PressureAboveTheModelLatchesAndCutsAtOnce) {
  this->LaunchIntoSlip();
  this->follow_model = false;
  const double model = ToDouble(this->app.plausibility().model_pressure(0));
  this->v.p1_Pa = model + 150e3 + 0.25 * model + 60e3;
  const std::uint64_t first = this->k;
  const std::int64_t at = this->UntilLatched(200);
  // The model moves with the current the loop commands; at most a few runs late.
  EXPECT_GE(at, static_cast<std::int64_t>(first + 49));
  EXPECT_LE(at, static_cast<std::int64_t>(first + 60));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kClutch1PressureHigh));
  EXPECT_EQ(this->current(0), 0U);
  EXPECT_EQ(this->current(1), 0U);
}

// A sensor below the model (stuck at 0 in slip): degraded after 50 ms, no safe state; the
// clutch runs open loop on the table and the DTC is stored.
TYPED_TEST(PlausibilityTest, PressureBelowTheModelDegradesToOpenLoop) {
  this->LaunchIntoSlip();
  this->follow_model = false;
  this->v.p1_Pa = 0.0;
  this->Ticks(49);
  EXPECT_FALSE(this->app.plausibility().pressure_low(0));
  this->Ticks(40);
  EXPECT_TRUE(this->app.plausibility().pressure_low(0));
  EXPECT_TRUE(this->app.controller().pressure_open_loop[0]);
  EXPECT_FALSE(this->app.fault_latched());
  EXPECT_NE(this->app.phase(), Phase::kSafe);
  this->Ticks(10);
  EXPECT_NE(this->DtcStatus(Diagnostic::kClutch1PressureLow) & uds::kConfirmedDtc, 0U);
  EXPECT_EQ(this->DtcStatus(Diagnostic::kClutch1PressureHigh) & uds::kTestFailed, 0U);
}

// Frozen: PT_CLUTCH_FAST's payload unchanged for 50 frames with the counter running, in slip
// with the car rolling: 0x59.
TYPED_TEST(PlausibilityTest, FrozenFastFrameLatchesAfter50Frames) {
  this->Roll();  // the check counts while the car rolls
  this->LaunchIntoSlip();
  this->follow_model = false;
  this->make.quiet_fast = true;  // only PT_CLUTCH_FAST freezes
  this->v.p1_Pa = ToDouble(this->app.plausibility().model_pressure(0));
  // This frame is the first of the frozen run (noise off: it differs from the last noisy one
  // or equals it; either way at most 50 identical frames are needed).
  const std::uint64_t first = this->k;
  const std::int64_t at = this->UntilLatched(200);
  EXPECT_GE(at, static_cast<std::int64_t>(first + 48));
  EXPECT_LE(at, static_cast<std::int64_t>(first + 49));
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kPtClutchFastFrozen));
  EXPECT_TRUE(this->app.safe_ramping());  // frozen: the ramp
}

// In slip the speed loop holds the engine at its target: constant ENGINE_STATUS frames there are
// not a frozen sender (the check counts them in synchronisation only).
TYPED_TEST(PlausibilityTest, ConstantEngineFramesInSlipAreNotFrozen) {
  this->Roll();
  this->LaunchIntoSlip();
  this->make.quiet_engine = true;
  this->Ticks(300);
  EXPECT_FALSE(this->app.fault_latched()) << int{this->app.diagnostic()};
  EXPECT_EQ(this->app.phase(), Phase::kSlip);
}

// The frozen check on its own: runs of identical signal bits with the counter running.
TEST(FrozenSignals, EachMessageFailsAtItsLimitOnlyWhileItMustMove) {
  test::FrameFactory make;  // the classic frames, as the application hands them on
  test::SensorValues v;
  const int limits[3] = {50, 10, 20};
  for (int m = 0; m < 3; ++m) {
    FrozenSignals frozen;
    const auto frame = [&]() {
      return m == 0 ? make.Fast(v) : (m == 1 ? make.Engine(v) : make.Vehicle(v));
    };
    for (int i = 0; i < 200; ++i) frozen.OnAccepted(frame(), false, false);  // not moving
    EXPECT_EQ(frozen.code(), 0) << m;
    for (int i = 0; i < 200; ++i) frozen.OnAccepted(frame(), true, m != 1);  // engine: slip
    EXPECT_EQ(frozen.code(), m == 1 ? 0 : FrozenSignals::kCode[m]) << m;
    FrozenSignals fresh;
    for (int i = 1; i <= limits[m]; ++i) {
      fresh.OnAccepted(frame(), true, true);
      EXPECT_EQ(fresh.code(), i < limits[m] ? 0 : FrozenSignals::kCode[m]) << m << " " << i;
    }
  }
}

// Constant signals at rest, or in slip before the car rolls, are not frozen signals (the check
// counts in slip and sync with the output shaft over 2 rad/s only).
TYPED_TEST(PlausibilityTest, ConstantSignalsAtRestAreNotFrozen) {
  this->make.noise = false;
  this->Ticks(2000);
  EXPECT_FALSE(this->app.fault_latched());
  this->LaunchIntoSlip();
  this->follow_model = false;
  this->Ticks(500);
  EXPECT_FALSE(this->app.fault_latched()) << int{this->app.diagnostic()};
}

// The safe ramp itself (safe_ramp.hpp): the current carrying half the clutch's torque (through
// the VFS table) for SafeRampTime_s (34 runs), then 0; a clutch without torque is cut at once.
TYPED_TEST(PlausibilityTest, RampFaultHoldsHalfTheTorqueFor34RunsThenExhausts) {
  this->LaunchIntoSlip();
  const std::uint32_t before = this->current(0);
  ASSERT_GT(before, 200000U);
  const double torque = ToDouble(this->app.clutch_torque_target(0));
  hal::CanFrame bad = this->make.Fast(this->v);
  bad.data[3] ^= 0x40U;  // CRC wrong: 0x12, a ramp fault
  this->Deliver(bad);
  this->board.tick.Set(this->k * 1000);
  this->app.Poll();
  ++this->k;
  ASSERT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
  const ClutchActuationParams<TypeParam>& a = this->app.params().clutch[0];
  const double half_A = ToDouble(TorqueToCurrent<TypeParam>(
      Lit<typename TypeParam::Torque>(0.5 * torque), a));  // solenoid gain 1 (p tracks model)
  const std::uint32_t held = this->current(0);
  EXPECT_LT(held, before);
  EXPECT_NEAR(static_cast<double>(held) * 1e-6, half_A, 0.002);
  EXPECT_EQ(this->current(1), 0U);  // ONE_CLUTCH: clutch 2 carries nothing
  for (int n = 2; n <= 34; ++n) {
    this->Tick();
    EXPECT_EQ(this->current(0), held) << n;
    EXPECT_EQ(this->app.safe_ramping(), n < 34) << n;  // runs left to hold
  }
  this->Tick();  // the 35th run: exhaust
  EXPECT_EQ(this->current(0), 0U);
  EXPECT_FALSE(this->app.safe_ramping());
  EXPECT_TRUE(this->app.throttle_request_active());
  EXPECT_EQ(ToDouble(this->app.throttle_request()), 0.0);
}

TYPED_TEST(PlausibilityTest, RampTimeZeroCutsAtOnce) {
  CalibrationBlock c = DefaultCalibration();
  c.Set(Param::kSafeRampTime_s, 0.0F);
  this->Store(c);
  this->LaunchIntoSlip();
  hal::CanFrame bad = this->make.Fast(this->v);
  bad.data[3] ^= 0x40U;
  this->Deliver(bad);
  this->board.tick.Set(this->k * 1000);
  this->app.Poll();
  ASSERT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->current(0), 0U);
}

}  // namespace
}  // namespace dct::tcu
