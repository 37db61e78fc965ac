// Every phase transition of the launch state machine, with synthetic inputs, both arithmetics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/launch_controller.hpp"

namespace dct::tcu {
namespace {

template <class A>
class LaunchTest : public ::testing::Test {
 protected:
  using Speed = typename A::Speed;
  void SetUp() override {
    p = DeriveParams<A>(DefaultCalibration());
    ctl.Reset(p);
    Set(84, 0, 84, 10, 0.0, true);
  }
  // drum/engine speed, hub 1 speed (hub 2 follows the gear ratios), engine speed, torque,
  // pedal, brake
  void Set(double drum, double hub1, double engine, double torque, double pedal, bool brake) {
    in.drum_speed = Lit<Speed>(drum);
    in.shaft1_speed = Lit<Speed>(hub1);
    in.shaft2_speed = Lit<Speed>(hub1 * 2.18 / 3.78);
    in.engine_speed = Lit<Speed>(engine);
    in.engine_torque = Lit<typename A::Torque>(torque);
    in.pedal = Lit<typename A::Ratio>(pedal);
    in.brake_pressed = brake;
  }
  // Runs n 1 ms ticks as the scheduler does (strategy on every 10th, first).
  void Run(int n) {
    for (int i = 0; i < n; ++i) {
      if (tick_++ % 10 == 0) ctl.StrategyStep(in, p);
      ctl.ClutchStep(in, p);
    }
  }
  // True when `phase` was the phase after any of up to n ticks (transient phases included).
  bool Saw(Phase phase, int n) {
    for (int i = 0; i < n; ++i) {
      Run(1);
      if (ctl.state().phase == phase) return true;
    }
    return false;
  }
  void RunUntil(Phase phase, int max_ticks) {
    for (int i = 0; i < max_ticks && ctl.state().phase != phase; ++i) Run(1);
  }
  Phase phase() const { return ctl.state().phase; }
  double current(int k) const { return ToDouble(ctl.state().current[k]); }
  double torque(int k) const { return ToDouble(ctl.state().clutch_torque[k]); }
  // Runs `runs` strategy periods (10 ms each); no engine torque request after any of them.
  void ExpectNoTorqueRequest(int runs) {
    for (int i = 0; i < runs; ++i) {
      Run(10);
      EXPECT_EQ(ctl.state().torque_request_type, TorqueRequestType::kNone) << "run " << i;
    }
  }
  void Launch() {  // pedal 50 %, brake released, into slip
    Set(84, 0, 84, 20, 0.5, false);
    RunUntil(Phase::kSlip, 200);
    ASSERT_EQ(phase(), Phase::kSlip);
  }

  ControllerParams<A> p;
  LaunchController<A> ctl;
  SensorInputs<A> in;
  int tick_ = 0;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(LaunchTest, Arithmetics);

TYPED_TEST(LaunchTest, ReadyHoldsWithTheBrakeAndKeepsClutchesOpen) {
  CalibrationBlock c = DefaultCalibration();
  c.Set(Param::kLaunchStrategy, 0.0F);  // paper baseline: no pre-fill
  this->p = DeriveParams<TypeParam>(c);
  this->ctl.Reset(this->p);
  this->Set(84, 0, 84, 10, 0.6, true);
  this->Run(100);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_EQ(this->current(0), 0.0);
  EXPECT_EQ(this->current(1), 0.0);
  EXPECT_FALSE(this->ctl.state().throttle_active);
}

// Inverse VFS table of the default calibration (Pa -> A), for the expected currents.
double TableCurrent(double p_Pa) {
  const double p[] = {0, 59707, 165620, 385214, 719787};
  const double i[] = {0.122, 0.15, 0.20, 0.30, 0.45};
  for (int k = 0; k < 4; ++k) {
    if (p_Pa <= p[k + 1]) return i[k] + (p_Pa - p[k]) / (p[k + 1] - p[k]) * (i[k + 1] - i[k]);
  }
  return i[4];
}

// Comfort: held at rest by the brake, the launch clutch is pre-filled: the 30 ms probe at the
// table's current for 90 kPa, the fill pulse, then the hold 14 kPa below the kiss point (no
// torque); the launch then skips the fill and ramps a preload in over the fill time. The
// pressure sensor reads what is aimed at (a solenoid as the table).
TYPED_TEST(LaunchTest, ComfortPrefillsWithTheBrakeAndLaunchesWithAPreload) {
  const auto sensor_follows_target = [this] {
    this->in.clutch1_pressure = this->ctl.state().pressure_target[0];
  };
  this->Set(84, 0, 84, 10, 0.0, true);
  this->Run(1);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_NEAR(this->current(0), TableCurrent(90e3), 1e-5);  // the probe
  EXPECT_EQ(this->current(1), 0.0);                         // ONE_CLUTCH
  for (int i = 0; i < 29; ++i) {
    sensor_follows_target();
    this->Run(1);
  }
  this->in.clutch1_pressure = {};  // the stroke: the spring's pressure, under the pulse's end
  this->Run(1);
  EXPECT_NEAR(this->current(0), 1.0, 1e-6);  // fill pulse
  for (int i = 0; i < 200; ++i) {
    sensor_follows_target();
    this->Run(1);
  }
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_NEAR(ToDouble(this->ctl.state().pressure_target[0]), 2.0e5 - 14e3, 1.0);
  // The sensor lags the target by a tick, so the hold's trim (10 /s) saw the 186 kPa error
  // once, at the pulse's end: 1 ms x 10 /s x 186 kPa = 1.86 kPa.
  EXPECT_NEAR(this->current(0), TableCurrent(2.0e5 - 14e3 + 1.86e3), 1e-4);
  EXPECT_EQ(this->torque(0), 0.0);
  this->Set(84, 0, 84, 20, 0.5, false);  // brake off, pedal on: no second pulse
  this->RunUntil(Phase::kFill, 20);
  ASSERT_EQ(this->phase(), Phase::kFill);
  for (int i = 0; i < 80; ++i) {
    sensor_follows_target();
    this->Run(1);
    EXPECT_LT(this->current(0), 0.3);  // at the kiss point plus a few Nm, never 1 A again
  }
  EXPECT_GT(this->torque(0), 5.0);  // the preload ramp (6 Nm over 85 ms)
  EXPECT_LE(this->torque(0), 6.0 + 1e-3);
  this->RunUntil(Phase::kSlip, 20);
  EXPECT_EQ(this->phase(), Phase::kSlip);
}

// The probe finds a solenoid 15 % strong (the valve gives the table's pressure at 1.15 x the
// current) and the hold's current is divided by it; the fill pulse ends as soon as the
// pressure is 35 kPa under the kiss point (a short clearance), not after its 25 ms.
TYPED_TEST(LaunchTest, ComfortPrefillProbesTheSolenoidAndEndsThePulseOnThePressure) {
  const double strong_Pa = 59707 + (1.15 * TableCurrent(90e3) - 0.15) / 0.05 * (165620 - 59707);
  this->Set(84, 0, 84, 10, 0.0, true);
  for (int i = 0; i < 30; ++i) {
    this->in.clutch1_pressure = Lit<typename TypeParam::Pressure>(strong_Pa);
    this->Run(1);
  }
  this->in.clutch1_pressure = Lit<typename TypeParam::Pressure>(150e3);
  this->Run(3);
  EXPECT_NEAR(this->current(0), 1.0, 1e-6);  // pulsing
  this->in.clutch1_pressure = Lit<typename TypeParam::Pressure>(2.0e5 - 35e3);
  this->Run(1);  // the pulse ends here, 4 ms into it
  EXPECT_LT(this->current(0), 0.3);
  this->in.clutch1_pressure = Lit<typename TypeParam::Pressure>(2.0e5 - 14e3);  // at the hold
  this->Run(50);
  EXPECT_NEAR(this->current(0), TableCurrent(2.0e5 - 14e3) / 1.15, 2e-3);
  EXPECT_EQ(this->torque(0), 0.0);
}

// Comfort hill-hold: a car rolling back at the launch (hub turning backwards) gets the torque
// that stops it (a PI on the roll-back speed), well above the 6 Nm preload; on the flat not.
TYPED_TEST(LaunchTest, ComfortHillHoldBuildsTorqueAgainstRollBack) {
  for (const double hub : {0.0, -3.0}) {
    this->ctl.Reset(this->p);
    this->Set(84, 0, 84, 10, 0.0, true);
    this->Run(200);  // pre-filled
    this->Set(84, hub, 84, 40, 0.5, false);
    this->RunUntil(Phase::kFill, 20);
    ASSERT_EQ(this->phase(), Phase::kFill);
    this->Run(80);
    if (hub < 0.0) {
      EXPECT_GT(this->torque(0), 12.0);  // P 2 x 2.9 + I 60 x 2.9 x ~0.04 s, rate-limited
    } else {
      EXPECT_LE(this->torque(0), 6.0 + 1e-3);
    }
  }
}

// ... and already in ready, once the brake is released and before the pedal is pressed.
TYPED_TEST(LaunchTest, ComfortHillHoldInReadyHoldsARollingCarBeforeThePedal) {
  this->Set(84, 0, 84, 10, 0.0, true);
  this->Run(200);  // pre-filled
  this->Set(84, -3.0, 84, 10, 0.0, false);
  this->Run(100);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_GT(this->torque(0), 5.0);
  this->Set(84, -3.0, 84, 10, 0.0, true);  // brake again: the hold is let go
  this->Run(1);
  EXPECT_EQ(this->torque(0), 0.0);
}

// A car that moves is not pre-filled (a clutch still stroked after an abort gets no pulse).
TYPED_TEST(LaunchTest, ComfortDoesNotPrefillAMovingCar) {
  this->Set(84, 40, 84, 10, 0.0, true);
  this->in.output_speed = Lit<typename TypeParam::Speed>(40.0 / 3.78);
  this->Run(50);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_EQ(this->current(0), 0.0);
}

TYPED_TEST(LaunchTest, OptionalCreepEngagesClutchOneOnlyWithTheBrakeReleased) {
  CalibrationBlock c = DefaultCalibration();
  c.Set(Param::kCreepTorque_Nm, 20.0F);
  this->p = DeriveParams<TypeParam>(c);
  this->ctl.Reset(this->p);
  this->Set(84, 0, 84, 10, 0.0, true);
  this->Run(20);
  EXPECT_EQ(this->torque(0), 0.0);  // brake held: no creep (comfort pre-fills: kiss point)
  this->in.brake_pressed = false;
  this->Run(20);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_NEAR(this->torque(0), 20.0, 1e-4);
  EXPECT_GT(this->current(0), 0.2);  // above the kiss current
  EXPECT_EQ(this->current(1), 0.0);
}

TYPED_TEST(LaunchTest, ReadyToFillPulseThenKissPointThenSlip) {
  this->Set(84, 0, 84, 10, 0.5, false);
  this->Run(1);
  EXPECT_EQ(this->phase(), Phase::kFill);
  EXPECT_NEAR(this->current(0), 1.0, 1e-6);  // fast fill
  EXPECT_EQ(this->current(1), 0.0);          // ONE_CLUTCH: clutch 2 stays empty
  this->Run(static_cast<int>(this->p.fill_ticks));
  // kiss point: 2.0e5 Pa -> 0.20 + (200000 - 165620) / (274779... table) ~ 0.2157 A
  EXPECT_NEAR(this->current(0), 0.20 + (2.0e5 - 165620.0) / (385214.0 - 165620.0) * 0.10, 1e-5);
  this->RunUntil(Phase::kSlip, 200);
  EXPECT_EQ(this->phase(), Phase::kSlip);
  EXPECT_EQ(this->ctl.state().phase_ticks, 0U);
}

TYPED_TEST(LaunchTest, TwoClutchModeFillsBothAndSharesTheTorque) {
  this->in.launch_mode_request = can::Raw(LaunchMode::kTwoClutch);
  this->Launch();
  EXPECT_EQ(this->ctl.state().mode, LaunchMode::kTwoClutch);
  this->Set(190, 20, 190, 150, 0.5, false);  // engine above target: torque builds
  this->Run(300);
  const double t1 = this->torque(0), t2 = this->torque(1);
  EXPECT_GT(t2, 1.0);
  EXPECT_NEAR(t2 / (t1 + t2), 0.4, 1e-3);  // kTwoClutchShare
}

TYPED_TEST(LaunchTest, ClutchTwoNeverCarriesTorqueWithoutForwardSlip) {
  this->in.launch_mode_request = can::Raw(LaunchMode::kTwoClutch);
  this->Launch();
  this->Set(190, 20, 190, 150, 0.5, false);
  this->in.shaft2_speed = this->in.drum_speed;  // no forward slip on clutch 2
  this->Run(100);
  EXPECT_EQ(this->torque(1), 0.0);
  EXPECT_GT(this->torque(0), 1.0);
}

TYPED_TEST(LaunchTest, PedalReleaseDuringFillAborts) {
  this->Set(84, 0, 84, 10, 0.5, false);
  this->Run(5);
  ASSERT_EQ(this->phase(), Phase::kFill);
  this->Set(84, 0, 84, 10, 0.0, false);
  // Abort lasts one tick here (no torque to ramp out yet), then ready with clutches open.
  this->RunUntil(Phase::kReady, 20);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_EQ(this->current(0), 0.0);
  EXPECT_FALSE(this->ctl.state().throttle_active);
}

TYPED_TEST(LaunchTest, BrakeDuringSlipAbortsAndRampsTheTorqueOut) {
  this->Launch();
  this->Set(190, 20, 190, 150, 0.5, false);
  this->Run(400);
  const double before = this->torque(0);
  ASSERT_GT(before, 50.0);
  this->in.brake_pressed = true;
  this->RunUntil(Phase::kAbort, 20);
  ASSERT_EQ(this->phase(), Phase::kAbort);
  const double abort_step = ToDouble(this->p.abort_step);  // 3 Nm per ms
  const double t0 = this->torque(0);
  this->Run(1);
  EXPECT_NEAR(t0 - this->torque(0), abort_step, 1e-3);  // a ramp, not a step
  this->RunUntil(Phase::kReady, 1000);
  EXPECT_EQ(this->phase(), Phase::kReady);
  EXPECT_EQ(this->torque(0), 0.0);
}

TYPED_TEST(LaunchTest, ModeChangeDuringALaunchAborts) {
  this->Launch();
  this->Set(190, 20, 190, 150, 0.5, false);
  this->Run(300);  // torque to ramp out
  this->in.launch_mode_request = can::Raw(LaunchMode::kTwoClutch);
  EXPECT_TRUE(this->Saw(Phase::kAbort, 20));
  // The pedal is still pressed: the launch starts again in the new mode.
  this->RunUntil(Phase::kFill, 300);
  EXPECT_EQ(this->phase(), Phase::kFill);
  EXPECT_EQ(this->ctl.state().mode, LaunchMode::kTwoClutch);
}

TYPED_TEST(LaunchTest, ModeRequestIsTakenInReady) {
  this->in.launch_mode_request = can::Raw(LaunchMode::kTwoClutch);
  this->Run(10);
  EXPECT_EQ(this->ctl.state().mode, LaunchMode::kTwoClutch);
  this->in.launch_mode_request = can::Raw(LaunchMode::kCalibrationDefault);  // ONE_CLUTCH
  this->Run(10);
  EXPECT_EQ(this->ctl.state().mode, LaunchMode::kOneClutch);
}

TYPED_TEST(LaunchTest, SlipToSyncToLockedWithSlipAndItsRateReachingZeroTogether) {
  this->Launch();
  this->Set(190, 20, 190, 150, 0.5, false);  // slip 170 rad/s: over the largest entry slip
  this->Run(600);  // torque builds until the model says the slip is closing
  EXPECT_EQ(this->phase(), Phase::kSlip);
  this->Set(190, 185, 190, 150, 0.5, false);  // slip 5 rad/s: well inside the entry slip
  this->RunUntil(Phase::kSync, 100);
  ASSERT_EQ(this->phase(), Phase::kSync);
  // The slip target follows s0 (1 - tau/T)^2 down to 0 at tau = T.
  const double duration = ToDouble(this->ctl.state().sync_duration);
  EXPECT_GE(duration, 0.25 - 1e-6);
  EXPECT_LE(duration, 1.0 + 1e-6);
  this->Set(190, 190, 190, 150, 0.5, false);  // slip gone
  this->RunUntil(Phase::kLocked, 200);
  EXPECT_EQ(this->phase(), Phase::kLocked);
  EXPECT_EQ(this->current(1), 0.0);
}

TYPED_TEST(LaunchTest, TwoClutchSyncReleasesClutchTwoBeforeLocking) {
  this->in.launch_mode_request = can::Raw(LaunchMode::kTwoClutch);
  this->Launch();
  this->Set(190, 100, 190, 150, 0.5, false);
  this->Run(100);
  this->Set(190, 190, 190, 150, 0.5, false);
  this->RunUntil(Phase::kSync, 100);
  ASSERT_EQ(this->phase(), Phase::kSync);
  int ticks = 0;
  while (this->phase() == Phase::kSync && ticks < 1000) {
    this->Run(1);
    ++ticks;
  }
  EXPECT_EQ(this->phase(), Phase::kLocked);
  // the share ramps out over kClutch2ReleaseTime_s = 0.2 s, then kLockConfirmTime_s
  EXPECT_GE(ticks, 200);
  EXPECT_EQ(this->current(1), 0.0);
}

TYPED_TEST(LaunchTest, LockedHoldsWithMarginAndHandsTheThrottleBackWithoutAStep) {
  this->Launch();
  this->Set(190, 190, 190, 150, 0.5, false);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  // The throttle as the ECU reports it (the comfort torque hold hands back from it).
  this->in.throttle_position = Lit<typename TypeParam::Ratio>(0.5);
  this->in.pedal = Lit<typename TypeParam::Ratio>(0.8);  // pedal moved: the throttle follows
  double last = ToDouble(this->ctl.state().throttle);
  bool was_active = this->ctl.state().throttle_active;
  for (int i = 0; i < 100 && was_active; ++i) {
    this->Run(10);
    const double now = ToDouble(this->ctl.state().throttle);
    EXPECT_LE(std::abs(now - last), ToDouble(this->p.handback_step) + 1e-6);
    last = now;
    was_active = this->ctl.state().throttle_active;
  }
  EXPECT_FALSE(was_active);
  EXPECT_NEAR(last, 0.8, 0.005);
  this->Run(3000);  // hold capacity: 1.3 * 150 + 40 = 235 Nm
  EXPECT_NEAR(this->torque(0), 1.3 * 150 + 40, 0.01);
}

// Comfort torque hold (docs/controller.md): after lock-up a 'set' request at the lock-up
// torque for ComfortTorqueHoldTime_s, whatever the estimate does meanwhile; then none, and the
// throttle handed back from the reported throttle at ComfortHandbackRate_per_s.
TYPED_TEST(LaunchTest, ComfortHoldsTheLockUpTorqueThenHandsBackSlowly) {
  using Ratio = typename TypeParam::Ratio;
  this->Launch();
  this->Set(190, 190, 190, 150, 0.5, false);
  this->in.throttle_position = Lit<Ratio>(0.5);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  this->in.engine_torque = Lit<typename TypeParam::Torque>(120);  // would fall with speed
  this->in.throttle_position = Lit<Ratio>(0.7);                   // the ECU opened the throttle
  const int hold_ms = 2500;                                       // the default hold time
  this->Run(hold_ms - 20);
  EXPECT_EQ(this->ctl.state().torque_request_type, TorqueRequestType::kSet);
  EXPECT_NEAR(ToDouble(this->ctl.state().torque_request), 150.0, 1e-3);
  EXPECT_TRUE(this->ctl.state().throttle_active);
  this->Run(40);
  EXPECT_EQ(this->ctl.state().torque_request_type, TorqueRequestType::kNone);
  ASSERT_TRUE(this->ctl.state().throttle_active);
  double last = ToDouble(this->ctl.state().throttle);
  EXPECT_GT(last, 0.69);  // from the reported throttle, not from the pedal
  const double step = ToDouble(this->p.comfort_handback_step);
  EXPECT_NEAR(step, 0.003, 1e-6);  // 0.3 /s per 10 ms
  int runs = 0;
  while (this->ctl.state().throttle_active && runs < 200) {
    this->Run(10);
    const double now = ToDouble(this->ctl.state().throttle);
    // the last run also closes the gap left under the release tolerance (as the baseline's)
    const double bound =
        this->ctl.state().throttle_active ? step : step + ToDouble(this->p.handback_tolerance);
    EXPECT_LE(std::abs(now - last), bound + 1e-6);
    EXPECT_EQ(this->ctl.state().torque_request_type, TorqueRequestType::kNone);
    last = now;
    ++runs;
  }
  EXPECT_FALSE(this->ctl.state().throttle_active);
  EXPECT_GT(runs, 60);  // 0.2 of throttle at 0.003 per run
}

TYPED_TEST(LaunchTest, ComfortTorqueHoldEndsOnAPedalMoveAndNotAtFullPedal) {
  using Ratio = typename TypeParam::Ratio;
  this->Launch();
  this->Set(190, 190, 190, 150, 0.5, false);
  this->in.throttle_position = Lit<Ratio>(0.5);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  this->Run(20);
  EXPECT_EQ(this->ctl.state().torque_request_type, TorqueRequestType::kSet);
  this->in.pedal = Lit<Ratio>(0.2);  // the driver lifts: no torque above what he asks for
  this->Run(10);  // the hold ends and the hand-back takes its first step at the baseline rate
  EXPECT_EQ(this->ctl.state().torque_request_type, TorqueRequestType::kNone);
  const double step = ToDouble(this->p.handback_step);
  EXPECT_NEAR(ToDouble(this->ctl.state().throttle), 0.5 - step, 1e-6);
  this->Run(10);
  EXPECT_NEAR(ToDouble(this->ctl.state().throttle), 0.5 - 2.0 * step, 1e-6);

  LaunchController<TypeParam> full;  // pedal over ComfortTorqueHoldPedalMax: no hold
  full.Reset(this->p);
  this->ctl = full;
  this->tick_ = 0;
  this->Set(84, 0, 84, 10, 1.0, true);
  this->Run(100);
  this->Set(84, 0, 84, 20, 1.0, false);
  this->RunUntil(Phase::kSlip, 200);
  this->Set(190, 190, 190, 150, 1.0, false);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  this->ExpectNoTorqueRequest(50);
}

TYPED_TEST(LaunchTest, PaperBaselineNeverRequestsTorque) {
  CalibrationBlock c = DefaultCalibration();
  c.Set(Param::kLaunchStrategy, 0.0F);
  this->p = DeriveParams<TypeParam>(c);
  this->ctl.Reset(this->p);
  this->Launch();
  this->Set(190, 190, 190, 150, 0.5, false);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  this->ExpectNoTorqueRequest(300);
}

// Comfort: once the 1 ms slip reads under 0.5 rad/s (the clutch has stuck), the sync torque
// does not fall any further until the lock-up is confirmed; the baseline's falls on.
TYPED_TEST(LaunchTest, ComfortSyncTorqueDoesNotFallOnceTheClutchSticks) {
  for (const float strategy : {1.0F, 0.0F}) {
    CalibrationBlock c = DefaultCalibration();
    c.Set(Param::kLaunchStrategy, strategy);
    this->p = DeriveParams<TypeParam>(c);
    this->ctl.Reset(this->p);
    this->tick_ = 0;
    this->Set(84, 0, 84, 10, 0.5, true);
    this->Run(200);
    this->Launch();
    this->Set(190, 170, 190, 150, 0.5, false);
    this->RunUntil(Phase::kSync, 2000);
    ASSERT_EQ(this->phase(), Phase::kSync);
    this->Set(190, 189.7, 190, 150, 0.5, false);  // stuck: 0.3 rad/s
    double fall = 0.0;
    double last = ToDouble(this->ctl.state().total_torque);
    while (this->phase() == Phase::kSync) {
      this->Run(1);
      const double now = ToDouble(this->ctl.state().total_torque);
      fall = std::max(fall, last - now);
      last = now;
    }
    EXPECT_EQ(this->phase(), Phase::kLocked);
    if (strategy == 1.0F) {
      EXPECT_EQ(fall, 0.0);
    } else {
      EXPECT_GT(fall, 0.01);
    }
  }
}

TYPED_TEST(LaunchTest, StallGuardAbortsALockedLaunch) {
  this->Launch();
  this->Set(190, 190, 190, 150, 0.5, false);
  this->RunUntil(Phase::kSync, 200);
  this->RunUntil(Phase::kLocked, 500);
  ASSERT_EQ(this->phase(), Phase::kLocked);
  this->Set(60, 60, 60, 50, 0.5, false);  // under idle 83.8 - margin 15
  EXPECT_TRUE(this->Saw(Phase::kAbort, 20));
}

TYPED_TEST(LaunchTest, SafeStateOpensBothClutchesIdlesTheThrottleAndLatches) {
  this->Launch();
  this->Set(190, 20, 190, 150, 0.5, false);
  this->Run(200);
  this->ctl.EnterSafe();
  this->Run(500);
  EXPECT_EQ(this->phase(), Phase::kSafe);
  EXPECT_EQ(this->current(0), 0.0);
  EXPECT_EQ(this->current(1), 0.0);
  EXPECT_TRUE(this->ctl.state().throttle_active);
  EXPECT_EQ(ToDouble(this->ctl.state().throttle), 0.0);
}

TYPED_TEST(LaunchTest, ThrottleCutsFlareAndAddsAgainstStall) {
  this->Launch();
  this->Set(190, 20, 300, 150, 0.5, false);  // engine far above target: flare
  this->Run(10);
  EXPECT_LT(ToDouble(this->ctl.state().throttle), 0.5);
  this->Set(70, 20, 70, 150, 0.5, false);  // engine under idle + margin
  this->Run(10);
  EXPECT_GT(ToDouble(this->ctl.state().throttle), 0.5);
}

}  // namespace
}  // namespace dct::tcu
