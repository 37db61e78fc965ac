// Kiss-point and friction adaptation (firmware/include/dct/tcu/adaptation.hpp) on synthetic
// launches with known answers, both arithmetics; the NV record's round trip through the
// Application on the in-memory board, and a corrupted or out-of-bounds record falling back
// to the calibration's values; the mu-v slope monitor on launches of known slope.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/adaptation_frame.hpp"
#include "dct/tcu/adaptation_nv.hpp"
#include "dct/tcu/application.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/key_store_nv.hpp"
#include "test_frames.hpp"

namespace dct::tcu {
namespace {

// Clutch 1 of the default calibration: 8 x 0.090 m x 0.13 x 2.941e-3 m^2 = 2.753e-4 Nm/Pa.
constexpr double kTorquePerPressure1 = 8 * 0.090 * 0.13 * 2.941e-3;
constexpr double kEngineInertia = 0.8;  // kg m^2, the calibration's

template <class A>
class AdaptationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    c = DefaultCalibration();
    p = DeriveParams<A>(c);
    a.Reset(c, p);
  }
  // One synthetic ONE_CLUTCH launch on a clutch whose kiss point is kiss_Pa and whose torque
  // per pressure is friction x the calibration's: 1.2 s of slip with the pressure ramping
  // 220 -> 520 kPa; the engine accelerates at accel_rad_s2, so the ECU torque is the clutch
  // torque plus J_e accel. Then lock-up. Returns Observe's result at the lock-up.
  bool Launch(double kiss_Pa, double friction, double accel_rad_s2 = 20.0) {
    ControllerState<A> s;
    SensorInputs<A> in;
    Slip(a, s, in, kiss_Pa, friction, accel_rad_s2);
    s.phase = Phase::kLocked;
    return a.Observe(in, s);
  }
  // Launch's slip phase into `adaptation`; s and in are the last step's, for the lock-up.
  static void Slip(Adaptation<A>& adaptation, ControllerState<A>& s, SensorInputs<A>& in,
                   double kiss_Pa, double friction, double accel_rad_s2) {
    s.engaged[0] = true;
    s.phase = Phase::kSlip;
    double drum = 100.0;
    for (int i = 0; i < 120; ++i) {
      const double pressure = 220e3 + 300e3 * i / 120.0;
      // a clutch carries nothing under its kiss point
      const double torque = std::max(0.0, friction * kTorquePerPressure1 * (pressure - kiss_Pa));
      in.clutch1_pressure = Lit<typename A::Pressure>(pressure);
      s.engine_torque = Lit<typename A::Torque>(torque + kEngineInertia * accel_rad_s2);
      // the 40 ms mean drum speed lags the instant by 20 ms: what the estimator pairs with
      drum += accel_rad_s2 * 0.010;
      s.slip_mean = Lit<typename A::Speed>(drum - 40.0);
      s.hub_mean = Lit<typename A::Speed>(40.0);
      (void)adaptation.Observe(in, s);
    }
  }
  // A launch whose clutch's friction changes with slip, mu(s) = friction (1 + slope (s - 10)),
  // relative to the model's (mu-v slope monitor): the slip falls 140 -> 20 rad/s while the
  // pressure ramps 220 -> 520 kPa (so model torque and slip are not collinear). The 40 ms
  // mean slip is 20 ms old, as the pressure the adaptation pairs it with.
  bool SlopedLaunch(double kiss_Pa, double friction, double slope_per_rad_s) {
    ControllerState<A> s;
    SensorInputs<A> in;
    SlopedSlip(a, s, in, kiss_Pa, friction, slope_per_rad_s);
    s.phase = Phase::kLocked;
    return a.Observe(in, s);
  }
  static void SlopedSlip(Adaptation<A>& adaptation, ControllerState<A>& s, SensorInputs<A>& in,
                         double kiss_Pa, double friction, double slope_per_rad_s) {
    s.engaged[0] = true;
    s.phase = Phase::kSlip;
    constexpr double kAccel = 20.0;
    double drum = 100.0;
    const auto slip_at = [](int i) { return 140.0 - 120.0 * std::max(i, 0) / 120.0; };
    for (int i = 0; i < 120; ++i) {
      const double pressure = 220e3 + 300e3 * i / 120.0;
      const double mu = friction * (1.0 + slope_per_rad_s * (slip_at(i) - 10.0));
      const double torque = std::max(0.0, mu * kTorquePerPressure1 * (pressure - kiss_Pa));
      in.clutch1_pressure = Lit<typename A::Pressure>(pressure);
      s.engine_torque = Lit<typename A::Torque>(torque + kEngineInertia * kAccel);
      drum += kAccel * 0.010;
      s.slip_mean = Lit<typename A::Speed>(slip_at(i - 2));
      s.hub_mean = Lit<typename A::Speed>(drum - slip_at(i - 2));
      (void)adaptation.Observe(in, s);
    }
  }
  double slope() const { return 1e-6 * a.mu_slope_e6(0); }
  double kiss() const { return ToDouble(a.kiss_pressure(0)); }
  double friction() const { return ToDouble(a.friction(0)); }

  CalibrationBlock c;
  ControllerParams<A> p;
  Adaptation<A> a;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(AdaptationTest, Arithmetics);

TYPED_TEST(AdaptationTest, StartsAtTheCalibration) {
  EXPECT_NEAR(this->kiss(), 2.0e5, 1.0);
  EXPECT_NEAR(this->friction(), 1.0, 1e-6);
  EXPECT_EQ(this->a.launches(0), 0);
}

// A kiss point 50 kPa lower and friction 20 % higher than the calibration's: the first
// launch (gain 1) finds both, to the integer fit's resolution (0.1 Nm samples).
TYPED_TEST(AdaptationTest, OneLaunchFindsAShiftedKissPointAndFriction) {
  EXPECT_TRUE(this->Launch(150e3, 1.2));
  EXPECT_NEAR(this->kiss(), 150e3, 1.0e3);
  EXPECT_NEAR(this->friction(), 1.2, 0.005);
  EXPECT_EQ(this->a.launches(0), 1);
  EXPECT_EQ(this->a.launches(1), 0);  // clutch 2 never carried the torque alone
  EXPECT_NEAR(ToDouble(this->a.kiss_pressure(1)), 2.0e5, 1.0);
}

// Kiss point +50 kPa, friction -20 %: converges over launches and stays.
TYPED_TEST(AdaptationTest, RepeatedLaunchesStayOnTheAnswer) {
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(this->Launch(250e3, 0.8));
  EXPECT_NEAR(this->kiss(), 250e3, 1.0e3);
  EXPECT_NEAR(this->friction(), 0.8, 0.005);
  EXPECT_EQ(this->a.launches(0), 5);
}

// The estimates move within bounds: a launch whose fit says friction x 3 is refused, and a
// kiss point 200 kPa away stops at the +-100 kPa bound.
TYPED_TEST(AdaptationTest, ImplausibleLaunchesAreRefusedAndEstimatesBounded) {
  EXPECT_FALSE(this->Launch(200e3, 3.0));
  EXPECT_NEAR(this->friction(), 1.0, 1e-6);
  EXPECT_EQ(this->a.launches(0), 0);
  EXPECT_TRUE(this->Launch(0.0, 1.0, 0.0));
  EXPECT_NEAR(this->kiss(), 1.0e5, 1.0);
}

// A launch too short to fit (under 20 samples of sole slip) changes nothing.
TYPED_TEST(AdaptationTest, AShortLaunchChangesNothing) {
  ControllerState<TypeParam> s;
  SensorInputs<TypeParam> in;
  s.engaged[0] = true;
  s.phase = Phase::kSlip;
  s.slip_mean = Lit<typename TypeParam::Speed>(60.0);
  for (int i = 0; i < 10; ++i) (void)this->a.Observe(in, s);
  s.phase = Phase::kLocked;
  EXPECT_FALSE(this->a.Observe(in, s));
  EXPECT_EQ(this->a.launches(0), 0);
}

// The lock-up fit spread over 1 ms runs (what the Application does: ObserveDeferred, then one
// FitStep per light run) gives the estimates, and the stored record, of the whole fit in one
// call; the last stage reports the update.
TYPED_TEST(AdaptationTest, TheStagedLockUpFitGivesTheEstimatesOfTheWholeFit) {
  for (const double friction : {1.2, 0.8, 3.0}) {  // 3.0: a fit out of bounds, nothing moves
    Adaptation<TypeParam> whole;
    Adaptation<TypeParam> staged;
    whole.Reset(this->c, this->p);
    staged.Reset(this->c, this->p);
    ControllerState<TypeParam> s;
    SensorInputs<TypeParam> in;
    this->Slip(whole, s, in, 150e3, friction, 20.0);
    ControllerState<TypeParam> s2;
    SensorInputs<TypeParam> in2;
    this->Slip(staged, s2, in2, 150e3, friction, 20.0);
    s.phase = s2.phase = Phase::kLocked;
    const bool moved = whole.Observe(in, s);
    EXPECT_EQ(moved, friction < 2.0);
    EXPECT_FALSE(staged.ObserveDeferred(in2, s2));
    EXPECT_TRUE(staged.fit_pending());
    EXPECT_EQ(staged.launches(0), 0) << "nothing moves before the last stage";
    int stages = 0;
    FitStatus status = FitStatus::kBusy;
    while (status == FitStatus::kBusy) {
      status = staged.FitStep();
      ++stages;
    }
    // moments, the slope's solve in up to three parts (this launch's slip rises with its model
    // torque: too collinear, the solve gives up in its first part), the update
    EXPECT_EQ(stages, 3) << friction;
    EXPECT_EQ(status, moved ? FitStatus::kUpdated : FitStatus::kUnchanged) << friction;
    EXPECT_FALSE(staged.fit_pending());
    EXPECT_EQ(staged.FitStep(), FitStatus::kIdle);
    ClutchAdaptationRecord rw[2];
    ClutchAdaptationRecord rs[2];
    whole.Store(rw);
    staged.Store(rs);
    std::uint8_t bw[kAdaptationBlockBytes] = {};
    std::uint8_t bs[kAdaptationBlockBytes] = {};
    SerialiseAdaptation(rw, bw);
    SerialiseAdaptation(rs, bs);
    EXPECT_TRUE(std::equal(bw, bw + sizeof bw, bs)) << friction;
    EXPECT_EQ(whole.kiss_pressure(0), staged.kiss_pressure(0));
    EXPECT_EQ(whole.friction(0), staged.friction(0));
  }
}

// A launch whose friction falls with slip (the mu-v slope fits): all five stages, the slope
// solve's three parts included, and the same slope, kiss point and friction as in one call.
TYPED_TEST(AdaptationTest, TheStagedFitOfASlopedLaunchGivesTheSameSlope) {
  Adaptation<TypeParam> whole;
  whole.Reset(this->c, this->p);
  ControllerState<TypeParam> s;
  SensorInputs<TypeParam> in;
  this->SlopedSlip(whole, s, in, 200e3, 1.1, -1.5e-3);
  this->SlopedSlip(this->a, s, in, 200e3, 1.1, -1.5e-3);
  s.phase = Phase::kLocked;
  ASSERT_TRUE(whole.Observe(in, s));
  EXPECT_FALSE(this->a.ObserveDeferred(in, s));
  int stages = 0;
  FitStatus status = FitStatus::kBusy;
  while (status == FitStatus::kBusy && stages < 10) {
    status = this->a.FitStep();
    ++stages;
  }
  EXPECT_EQ(status, FitStatus::kUpdated);
  EXPECT_EQ(stages, 5);
  EXPECT_EQ(this->a.slope_launches(0), 1);
  EXPECT_EQ(this->a.mu_slope_e6(0), whole.mu_slope_e6(0));
  EXPECT_EQ(this->a.kiss_pressure(0), whole.kiss_pressure(0));
  EXPECT_EQ(this->a.friction(0), whole.friction(0));
}

// Runs lost to overruns: a fit still pending at the next 10 ms observation is finished there,
// before that observation, with the same result.
TYPED_TEST(AdaptationTest, AFitStillPendingAtTheNextObservationIsFinishedFirst) {
  Adaptation<TypeParam> whole;
  whole.Reset(this->c, this->p);
  ControllerState<TypeParam> s;
  SensorInputs<TypeParam> in;
  this->Slip(whole, s, in, 150e3, 1.2, 20.0);
  this->Slip(this->a, s, in, 150e3, 1.2, 20.0);
  s.phase = Phase::kLocked;
  ASSERT_TRUE(whole.Observe(in, s));
  EXPECT_FALSE(this->a.ObserveDeferred(in, s));
  EXPECT_EQ(this->a.FitStep(), FitStatus::kBusy);  // one stage, then the next observation
  EXPECT_TRUE(this->a.ObserveDeferred(in, s));
  EXPECT_FALSE(this->a.fit_pending());
  EXPECT_EQ(this->a.kiss_pressure(0), whole.kiss_pressure(0));
  EXPECT_EQ(this->a.friction(0), whole.friction(0));
  EXPECT_EQ(this->a.launches(0), 1);
}

// A board NV for the writer's failure: too small for the record.
struct TinyNv {
  [[nodiscard]] std::size_t size() const { return kAdaptationNvOffset; }
  hal::Status Write(std::size_t, const std::uint8_t*, std::size_t) { return hal::Status::kOk; }
};

// The record's write spread over seven calls (the bytes, five CRC parts, the write) puts the
// bytes SerialiseAdaptation gives into NV, once; a new Request restarts it; an NV too small
// is a failure, not a write.
TYPED_TEST(AdaptationTest, TheStagedNvWriteStoresTheSerialisedRecord) {
  EXPECT_TRUE(this->Launch(150e3, 1.2));
  hal::memory::MemoryBoard board;
  AdaptationNvWriter writer;
  EXPECT_EQ(writer.Step(this->a, board.nv), NvWriteStatus::kIdle);
  writer.Request();
  EXPECT_EQ(writer.Step(this->a, board.nv), NvWriteStatus::kBusy);
  EXPECT_EQ(writer.Step(this->a, board.nv), NvWriteStatus::kBusy);
  writer.Request();  // newer estimates: from the start
  int steps = 0;
  NvWriteStatus status = NvWriteStatus::kBusy;
  while (status == NvWriteStatus::kBusy && steps < 20) {
    status = writer.Step(this->a, board.nv);
    ++steps;
  }
  EXPECT_EQ(status, NvWriteStatus::kWritten);
  EXPECT_EQ(steps, 7);
  EXPECT_FALSE(writer.busy());
  ClutchAdaptationRecord r[2];
  this->a.Store(r);
  std::uint8_t expected[kAdaptationBlockBytes] = {};
  SerialiseAdaptation(r, expected);
  EXPECT_TRUE(
      std::equal(expected, expected + sizeof expected, board.nv.data() + kAdaptationNvOffset));
  TinyNv tiny;
  writer.Request();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(writer.Step(this->a, tiny), NvWriteStatus::kBusy);
  EXPECT_EQ(writer.Step(this->a, tiny), NvWriteStatus::kFailed);
  EXPECT_FALSE(writer.busy());
}

// --- The mu-v slope monitor ----------------------------------------------------------------

// The monitor's slope is relative to the friction at zero slip: for mu = f (1 + m (s - 10))
// that is m / (1 - 10 m).
double RelativeToZeroSlip(double m) {
  return m / (1.0 - 10.0 * m);
}

// A judder-prone clutch (friction falling by 1.5e-3 per rad/s, the judder scenarios' order):
// the slope is found in one launch, the clutch is judder-prone, and the friction factor is
// its value at the lowest sampled slip (10 rad/s), not the launch mean (the plain line gives
// 0.99 here).
TYPED_TEST(AdaptationTest, MonitorFindsAFallingFrictionAndAdaptsAtLowSlip) {
  EXPECT_TRUE(this->SlopedLaunch(200e3, 1.1, -1.5e-3));
  EXPECT_NEAR(this->slope(), RelativeToZeroSlip(-1.5e-3), 2e-5);
  EXPECT_TRUE(this->a.judder_prone(0));
  EXPECT_FALSE(this->a.judder_prone(1));
  EXPECT_EQ(this->a.slope_launches(0), 1);
  EXPECT_NEAR(this->friction(), 1.1, 0.005);
  EXPECT_NEAR(this->kiss(), 200e3, 1.0e3);
}

// With the kiss point 30 kPa low as well, one launch's three-parameter line is biased (the
// kiss error's torque changes with the friction, so with slip: 23 of the 30 kPa found), and
// successive launches reduce it: within issue 12's 10 kPa after five, friction within 5 %.
TYPED_TEST(AdaptationTest, MonitorConvergesWithAShiftedKissPoint) {
  EXPECT_TRUE(this->SlopedLaunch(170e3, 1.1, -1.5e-3));
  EXPECT_GT(this->kiss(), 171e3);  // one launch: biased
  for (int i = 1; i < 5; ++i) EXPECT_TRUE(this->SlopedLaunch(170e3, 1.1, -1.5e-3));
  EXPECT_TRUE(this->a.judder_prone(0));
  EXPECT_NEAR(this->kiss(), 170e3, 10.0e3);
  EXPECT_NEAR(this->friction(), 1.1, 0.055);
  EXPECT_NEAR(this->slope(), RelativeToZeroSlip(-1.5e-3), 1e-4);
}

// A rising friction (the nominal curve's +7e-4 per rad/s) is not judder-prone: the update
// is the launch's plain line, as without the monitor.
TYPED_TEST(AdaptationTest, MonitorLeavesARisingFrictionToThePlainLine) {
  EXPECT_TRUE(this->SlopedLaunch(200e3, 1.0, 7e-4));
  EXPECT_NEAR(this->slope(), RelativeToZeroSlip(7e-4), 2e-5);
  EXPECT_FALSE(this->a.judder_prone(0));
  EXPECT_GE(this->friction(), 1.0);
  EXPECT_LT(this->friction(), 1.0 + 7e-4 * 130.0);
}

// The slope estimate converges with the adaptation's gain schedule (1, 1/2, ...): a second
// launch of another slope averages the two; a flat friction reads zero.
TYPED_TEST(AdaptationTest, MonitorAveragesItsLaunches) {
  EXPECT_TRUE(this->SlopedLaunch(200e3, 1.0, 0.0));
  EXPECT_NEAR(this->slope(), 0.0, 2e-5);
  EXPECT_FALSE(this->a.judder_prone(0));
  EXPECT_TRUE(this->SlopedLaunch(200e3, 1.0, -1.0e-3));
  EXPECT_NEAR(this->slope(), 0.5 * RelativeToZeroSlip(-1.0e-3), 2e-5);
  EXPECT_TRUE(this->a.judder_prone(0));  // -5e-4 < -2e-4
  EXPECT_EQ(this->a.slope_launches(0), 2);
}

// A launch whose slip hardly changes (60 -> 84 rad/s) cannot separate the friction from its
// slope: the kiss point and friction adapt, the slope is not fitted.
TYPED_TEST(AdaptationTest, MonitorNeedsSlipSpread) {
  EXPECT_TRUE(this->Launch(150e3, 1.2));
  EXPECT_EQ(this->a.launches(0), 1);
  EXPECT_EQ(this->a.slope_launches(0), 0);
  EXPECT_FALSE(this->a.judder_prone(0));
}

TYPED_TEST(AdaptationTest, ApplyMovesTheActuationChain) {
  ASSERT_TRUE(this->Launch(150e3, 1.2));
  ControllerParams<TypeParam> q = this->p;
  this->a.Apply(q);
  EXPECT_NEAR(ToDouble(q.clutch[0].kiss_pressure), 150e3, 1.0e3);
  EXPECT_NEAR(ToDouble(q.clutch[0].pressure_per_torque),
              ToDouble(this->p.clutch[0].pressure_per_torque) / 1.2, 5.0);
}

// --- NV: the record over a reset, and the fallback ---------------------------------------

using hal::memory::MemoryBoard;

void StoreCalibration(MemoryBoard& board) {
  ASSERT_TRUE(test::StoreCalibration(board.nv));
}

void StoreRecord(MemoryBoard& board, std::int32_t kiss1_Pa, std::int32_t friction1_e4,
                 std::int32_t slope1_e6 = -1300) {
  ClutchAdaptationRecord r[2];
  r[0] = {kiss1_Pa, friction1_e4, 3, slope1_e6, 2};
  r[1] = {200000, 10000, 0};
  std::uint8_t bytes[kAdaptationBlockBytes] = {};
  SerialiseAdaptation(r, bytes);
  ASSERT_TRUE(hal::IsOk(board.nv.Write(kAdaptationNvOffset, bytes, sizeof bytes)));
}

TYPED_TEST(AdaptationTest, RecordSurvivesAResetAndMovesTheParameters) {
  MemoryBoard board;
  StoreCalibration(board);
  StoreRecord(board, 160000, 11500);
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  EXPECT_EQ(app.adaptation_source(), AdaptationSource::kStored);
  EXPECT_NEAR(ToDouble(app.adaptation().kiss_pressure(0)), 160e3, 1.0);
  EXPECT_NEAR(ToDouble(app.adaptation().friction(0)), 1.15, 1e-4);
  EXPECT_EQ(app.adaptation().launches(0), 3);
  EXPECT_EQ(app.adaptation().mu_slope_e6(0), -1300);
  EXPECT_EQ(app.adaptation().slope_launches(0), 2);
  EXPECT_TRUE(app.adaptation().judder_prone(0));
  EXPECT_NEAR(ToDouble(app.params().clutch[0].kiss_pressure), 160e3, 1.0);
  EXPECT_NEAR(ToDouble(app.params().clutch[0].pressure_per_torque),
              1.0 / kTorquePerPressure1 / 1.15, 5.0);
  ClutchAdaptationRecord back[2];
  app.adaptation().Store(back);
  EXPECT_EQ(back[0].kiss_pressure_Pa, 160000);
  EXPECT_EQ(back[0].friction_e4, 11500);
  EXPECT_EQ(back[0].slope_e6, -1300);
  EXPECT_EQ(back[0].slope_launches, 2);
}

// A flipped bit (CRC), a wrong magic or a value out of bounds: the calibration's values,
// no fault (adaptation starts again from scratch), and the source says why.
TYPED_TEST(AdaptationTest, BadRecordFallsBackToTheCalibration) {
  for (int kind = 0; kind < 5; ++kind) {
    MemoryBoard board;
    StoreCalibration(board);
    // 50 kPa: 150 kPa off, refused; a slope of -0.011 /(rad/s): outside +-0.01, refused
    StoreRecord(board, kind == 2 ? 50000 : 160000, 11500, kind == 3 ? -11000 : -1300);
    if (kind == 4) {  // a version 1 record (before the slope): not used
      board.nv.data()[kAdaptationNvOffset + 4] = 0x01U;
    }
    if (kind == 0) board.nv.data()[kAdaptationNvOffset + 9] ^= 0x04U;
    if (kind == 1) board.nv.data()[kAdaptationNvOffset] = 0x00U;
    Application<MemoryBoard, TypeParam> app{board};
    ASSERT_TRUE(hal::IsOk(app.Init())) << kind;
    EXPECT_FALSE(app.fault_latched());
    EXPECT_EQ(app.adaptation_source(), AdaptationSource::kRejected) << kind;
    EXPECT_NEAR(ToDouble(app.params().clutch[0].kiss_pressure), 2.0e5, 1.0) << kind;
    EXPECT_NEAR(ToDouble(app.adaptation().friction(0)), 1.0, 1e-6) << kind;
  }
}

// The NV layout (tcu/key_store_nv.hpp): the three records written over a full NV of other
// bytes, each read back intact by Init (one overlapping another fails its CRC), and the key
// store's region the last one of the layout, which every board's NV holds.
TYPED_TEST(AdaptationTest, CalibrationAdaptationAndKeyStoreDoNotOverlap) {
  MemoryBoard board;
  ASSERT_GE(board.nv.size(), kNvLayoutBytes);
  EXPECT_EQ(kKeyStoreNvOffset + kKeyStoreRegionBytes, kNvLayoutBytes);
  EXPECT_LE(kAdaptationNvOffset + kAdaptationBlockBytes, kKeyStoreNvOffset);
  for (std::size_t i = 0; i < board.nv.size(); ++i) board.nv.data()[i] = 0xA5U;
  StoreRecord(board, 160000, 11500);
  StoreCalibration(board);  // the calibration block, then the key store
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  EXPECT_TRUE(app.keys_ok());
  EXPECT_EQ(app.adaptation_source(), AdaptationSource::kStored);
  EXPECT_NEAR(ToDouble(app.adaptation().kiss_pressure(0)), 160e3, 1.0);
}

// TCU_ADAPTATION: every 100 ms on the run with period % 100 == 57, E2E-protected, carrying
// the stored estimates (kiss 1 kPa, friction 0.001, launches saturating at 7 on the bus).
TYPED_TEST(AdaptationTest, AdaptationFrameReportsTheEstimatesEvery100ms) {
  MemoryBoard board;
  StoreCalibration(board);
  ClutchAdaptationRecord r[2];
  r[0] = {163000, 11500, 3};
  r[1] = {241000, 8700, 9};
  std::uint8_t bytes[kAdaptationBlockBytes] = {};
  SerialiseAdaptation(r, bytes);
  ASSERT_TRUE(hal::IsOk(board.nv.Write(kAdaptationNvOffset, bytes, sizeof bytes)));
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  ASSERT_EQ(app.adaptation_source(), AdaptationSource::kStored);
  test::FrameFactory make{test::Frames::kSecured};
  const test::SensorValues v;
  can::E2eReceiver rx;
  int frames = 0;
  for (std::uint64_t k = 0; k < 300; ++k) {
    ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Fast(v))));
    if (k % 10 == 8) {
      ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Engine(v))));
    }
    if (k % 10 == 4) {
      ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Vehicle(v))));
    }
    board.tick.Set(k * 1000);
    app.Poll();
    hal::CanFrame f;
    while (hal::IsOk(board.can.TakeSent(f))) {
      if (f.id != can::kTcuAdaptation.id) continue;
      ++frames;
      EXPECT_EQ(k % kAdaptationFrameDivider, kAdaptationFramePhase) << k;
      EXPECT_FALSE(f.fd);
      ASSERT_EQ(f.dlc, can::kTcuAdaptation.dlc);
      EXPECT_TRUE(can::E2eStatusIsUsable(rx.Check(can::kTcuAdaptation, f))) << k;
      namespace m = can::tcu_adaptation;
      EXPECT_EQ(can::DecodePhysical<double>(f.data, m::kClutch1KissPressure), 163000.0);
      EXPECT_NEAR(can::DecodePhysical<double>(f.data, m::kClutch1FrictionFactor), 1.150, 1e-9);
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch1AdaptedLaunches), 3U);
      EXPECT_EQ(can::DecodePhysical<double>(f.data, m::kClutch2KissPressure), 241000.0);
      EXPECT_NEAR(can::DecodePhysical<double>(f.data, m::kClutch2FrictionFactor), 0.870, 1e-9);
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch2AdaptedLaunches), 7U);  // 9, saturated
    }
  }
  EXPECT_FALSE(app.fault_latched()) << static_cast<int>(app.diagnostic());
  EXPECT_EQ(frames, 3);
}

// TCU_MU_SLOPE: every 100 ms on the run with period % 100 == 37, E2E-protected, carrying the
// stored slope estimates (1e-5 /(rad/s)), judder-prone and the launches fitted (saturating at
// 7 on the bus).
TYPED_TEST(AdaptationTest, MuSlopeFrameReportsTheMonitorEvery100ms) {
  MemoryBoard board;
  StoreCalibration(board);
  ClutchAdaptationRecord r[2];
  r[0] = {190000, 8900, 3, -1270, 2};
  r[1] = {200000, 10000, 0, 700, 9};
  std::uint8_t bytes[kAdaptationBlockBytes] = {};
  SerialiseAdaptation(r, bytes);
  ASSERT_TRUE(hal::IsOk(board.nv.Write(kAdaptationNvOffset, bytes, sizeof bytes)));
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  ASSERT_EQ(app.adaptation_source(), AdaptationSource::kStored);
  test::FrameFactory make{test::Frames::kSecured};
  const test::SensorValues v;
  can::E2eReceiver rx;
  int frames = 0;
  for (std::uint64_t k = 0; k < 300; ++k) {
    ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Fast(v))));
    if (k % 10 == 8) {
      ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Engine(v))));
    }
    if (k % 10 == 4) {
      ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Vehicle(v))));
    }
    board.tick.Set(k * 1000);
    app.Poll();
    hal::CanFrame f;
    while (hal::IsOk(board.can.TakeSent(f))) {
      if (f.id != can::kTcuMuSlope.id) continue;
      ++frames;
      EXPECT_EQ(k % kMuSlopeFrameDivider, kMuSlopeFramePhase) << k;
      EXPECT_FALSE(f.fd);
      ASSERT_EQ(f.dlc, can::kTcuMuSlope.dlc);
      EXPECT_TRUE(can::E2eStatusIsUsable(rx.Check(can::kTcuMuSlope, f))) << k;
      namespace m = can::tcu_mu_slope;
      EXPECT_NEAR(can::DecodePhysical<double>(f.data, m::kClutch1MuSlope), -0.00127, 1e-12);
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch1JudderProne), 1U);
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch1SlopeLaunches), 2U);
      EXPECT_NEAR(can::DecodePhysical<double>(f.data, m::kClutch2MuSlope), 0.0007, 1e-12);
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch2JudderProne), 0U);    // a rising friction
      EXPECT_EQ(can::ExtractRaw(f.data, m::kClutch2SlopeLaunches), 7U);  // 9, saturated
    }
  }
  EXPECT_FALSE(app.fault_latched()) << static_cast<int>(app.diagnostic());
  EXPECT_EQ(frames, 3);
}

// The image a flashing tool (and the SIL) writes in one piece: calibration, adaptation record
// and key store, each where Init looks for it.
TYPED_TEST(AdaptationTest, AComposedNvImageIsWhatInitReads) {
  ClutchAdaptationRecord r[2];
  r[0] = {160000, 11500, 3};
  r[1] = {200000, 10000, 0};
  std::uint8_t adaptation[kAdaptationBlockBytes] = {};
  SerialiseAdaptation(r, adaptation);
  std::uint8_t keys[secoc::kKeyStoreRecordBytes] = {};
  ASSERT_TRUE(secoc::SerialiseKeyStore(test::TestKeys(), keys));
  CalibrationBlock calibration = DefaultCalibration();
  calibration.Set(Param::kPedalLaunchThreshold, 0.125F);
  std::uint8_t image[kNvImageBytes];
  for (std::uint8_t& b : image) b = 0xA5U;  // every byte is written
  ComposeNvImage(calibration, adaptation, keys, image);
  MemoryBoard board;
  ASSERT_TRUE(hal::IsOk(board.nv.Write(0, image, sizeof image)));
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  EXPECT_TRUE(app.keys_ok());
  EXPECT_EQ(app.adaptation_source(), AdaptationSource::kStored);
  EXPECT_NEAR(ToDouble(app.adaptation().kiss_pressure(0)), 160e3, 1.0);
  EXPECT_EQ(app.calibration().Get(Param::kPedalLaunchThreshold), 0.125F);

  // Without the optional records: blank adaptation (the calibration's values), no keys.
  ComposeNvImage(calibration, nullptr, nullptr, image);
  EXPECT_EQ(std::count(image + kCalibrationBlockBytes, image + kNvImageBytes, 0),
            static_cast<long>(kNvImageBytes - kCalibrationBlockBytes));
  MemoryBoard blank;
  ASSERT_TRUE(hal::IsOk(blank.nv.Write(0, image, sizeof image)));
  Application<MemoryBoard, TypeParam> bare{blank};
  EXPECT_FALSE(hal::IsOk(bare.Init()));  // a TCU without keys does not run (docs/secoc.md)
  EXPECT_FALSE(bare.keys_ok());
  EXPECT_EQ(bare.adaptation_source(), AdaptationSource::kCalibration);
}

TYPED_TEST(AdaptationTest, BlankNvIsTheCalibration) {
  MemoryBoard board;
  StoreCalibration(board);
  Application<MemoryBoard, TypeParam> app{board};
  ASSERT_TRUE(hal::IsOk(app.Init()));
  EXPECT_EQ(app.adaptation_source(), AdaptationSource::kCalibration);
  EXPECT_NEAR(ToDouble(app.params().clutch[0].kiss_pressure), 2.0e5, 1.0);
}

}  // namespace
}  // namespace dct::tcu
