// Issue 11's launch targets on the 12 standard launches (sil/scenarios/launch_*.toml on the
// bench, float build, nominal plant), measured by the sil/core metrics (launch_targets.hpp). A
// bound is the target, or where the comfort strategy does not reach it, what it reaches with at
// most 10 % margin (docs/controller.md, "Launch targets", lists those shortfalls). The peak and RMS
// jerk bounds also fail on the paper baseline (PaperBaselineFailsTheJerkBounds).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "launch_targets.hpp"

namespace dct::tcu::test {
namespace {

constexpr double kIdle_rad_s = 83.776;
constexpr double kMargin = 1.10;        // at most 10 % over what is reached
constexpr double kDampingTarget = 0.3;  // first-mode damping ratio after lock-up

struct Case {
  const char* name;
  double pedal, grade;
  LaunchMode mode;
  // reached by the comfort strategy (launch_table 1), bound = target or 1.1 x this; where
  // an earlier measurement reached less (peak jerk on the grade before the roll-back arrest,
  // some p2p before the pre-fill) and today's value is still under its bound, the earlier one
  // is kept, so no bound is loosened; except (strategy item 8, the road-load share) the RMS
  // jerk and damping ratio of 50_grade10_two and 100_grade10_two, which the share rule traded
  // for the friction work (RMS 6.02 / 6.11 -> 6.97 / 7.07, zeta 0.317 / 0.310 -> 0.274 /
  // 0.302: the launch locks 0.5 s sooner, so the RMS window holds less than the brake release's
  // ringing; docs/controller.md, "Two clutches and the grade")
  double peak_jerk, rms_jerk, p2p, delay_s, work_per_ke;
  double baseline_lock_s;  // paper baseline's time to lock-up (launch_table 0)
  // first-mode damping ratio after lock-up as reached (bound: the 0.3 target where met, else
  // this / 1.1), only on the launches the micro-slip close (strategy item 7) raised; 0: no
  // bound (on the 30 % launches and 50_grade10_one the comfort strategy without the micro-slip
  // and the paper baseline reach about as much, so such a bound could not fail on them)
  double zeta = 0.0;
};

constexpr LaunchMode kOne = LaunchMode::kOneClutch;
constexpr LaunchMode kTwo = LaunchMode::kTwoClutch;
const Case kCases[] = {
    {"30_flat_one", 0.3, 0.0, kOne, 9.4, 3.84, 0.020, 0.072, 0.80, 1.595},
    {"30_flat_two", 0.3, 0.0, kTwo, 8.0, 2.98, 0.024, 0.077, 1.04, 1.666},
    {"30_grade10_one", 0.3, 0.1, kOne, 32.2, 6.42, 0.034, 0.129, 1.15, 2.040},
    {"30_grade10_two", 0.3, 0.1, kTwo, 32.2, 5.89, 0.031, 0.134, 1.20, 2.452},
    {"50_flat_one", 0.5, 0.0, kOne, 9.5, 4.50, 0.030, 0.069, 0.69, 1.615, 0.311},
    {"50_flat_two", 0.5, 0.0, kTwo, 8.1, 3.58, 0.035, 0.074, 0.85, 1.686, 0.308},
    {"50_grade10_one", 0.5, 0.1, kOne, 32.2, 7.02, 0.027, 0.135, 0.99, 1.791},
    {"50_grade10_two", 0.5, 0.1, kTwo, 32.2, 6.97, 0.031, 0.140, 1.06, 2.331, 0.274},
    {"100_flat_one", 1.0, 0.0, kOne, 9.6, 4.53, 0.097, 0.063, 0.69, 2.424, 0.293},
    {"100_flat_two", 1.0, 0.0, kTwo, 8.1, 3.58, 0.097, 0.068, 0.85, 2.528, 0.2995},
    {"100_grade10_one", 1.0, 0.1, kOne, 32.2, 7.10, 0.136, 0.139, 1.00, 2.699, 0.302},
    {"100_grade10_two", 1.0, 0.1, kTwo, 32.2, 7.07, 0.083, 0.143, 1.07, 2.822, 0.302},
};

double PeakJerkTarget(const Case& c) {
  return c.pedal > 0.75 ? 15.0 : 10.0;
}
// The target where it is met, else what is reached with at most 10 % margin (a met target is
// never loosened to 1.1 x what happens to be reached under it).
double Bound(double target, double reached) {
  return reached <= target ? target : kMargin * reached;
}

// A lower bound: the target where met, else what is reached with at most 10 % margin.
double DampingBound(double reached) {
  return reached >= kDampingTarget ? kDampingTarget : reached / kMargin;
}

LaunchFigures RunLaunchCase(const Case& c, Strategy strategy) {
  const sil::Launch launch =
      StandardLaunch(std::string("launch_") + c.name, WithStrategy(strategy));
  EXPECT_EQ(launch.scenario.road_grade, c.grade) << c.name;
  EXPECT_EQ(launch.scenario.launch_mode, c.mode) << c.name;
  EXPECT_EQ(launch.scenario.pedal.points().back().value, c.pedal) << c.name;
  return MeasureLaunch(launch);
}

class LaunchTarget : public ::testing::TestWithParam<Case> {};

TEST_P(LaunchTarget, ComfortStrategyMeetsItsBounds) {
  const Case& c = GetParam();
  const LaunchFigures f = RunLaunchCase(c, Strategy::kComfort);
  const sil::ComfortMetrics& m = f.comfort;
  ASSERT_FALSE(f.run.fault);
  ASSERT_TRUE(m.time_to_lockup_s.has_value());
  EXPECT_LE(m.peak_jerk_filtered_m_s3, Bound(PeakJerkTarget(c), c.peak_jerk));
  EXPECT_LE(m.rms_jerk_filtered_m_s3, Bound(4.0, c.rms_jerk));
  ASSERT_TRUE(m.post_lockup_accel_p2p_m_s2.has_value());
  EXPECT_LE(*m.post_lockup_accel_p2p_m_s2, Bound(0.15, c.p2p));
  EXPECT_LE(*m.time_to_lockup_s, 1.10 * c.baseline_lock_s);
  ASSERT_TRUE(m.response_delay_s.has_value());
  EXPECT_LE(*m.response_delay_s, Bound(0.150, c.delay_s));
  ASSERT_TRUE(m.friction_work_per_kinetic_energy.has_value());
  EXPECT_LE(*m.friction_work_per_kinetic_energy, Bound(1.3, c.work_per_ke));
  EXPECT_GE(f.min_engine_rad_s, kIdle_rad_s - 5.0);
  EXPECT_LE(f.pressure_rms_error_Pa, 15e3);
  EXPECT_EQ(m.slip_to_lock_transitions[0], 1);  // exactly one lock-up, on clutch 1
  EXPECT_EQ(m.slip_to_lock_transitions[1], 0);  // clutch 2 is released before it
  if (c.zeta > 0.0) {
    ASSERT_TRUE(m.shuffle.has_value());
    EXPECT_GE(m.shuffle->damping_ratio, DampingBound(c.zeta));
  }
}

// The paper's strategy fails the bounds: the response delay on every launch, the peak jerk on
// every flat launch (on the grade the peak is set by the roll-back at the brake release:
// 32.2..35.8 in the baseline, 32.2..32.9 with the arrest), the RMS jerk on every launch but
// 100_grade10_one (7.58 against a bound of 1.1 x 7.10 = 7.81) and 100_grade10_two (7.49 against
// 1.1 x 7.07 = 7.78 since the road-load share, strategy item 8), the post-lock-up p2p on every
// launch (0.181..0.716 against 0.15). The friction-work, lock-time, stall and pressure bounds are
// met by the baseline in some or all cases: they guard regressions only (docs/controller.md).
TEST_P(LaunchTarget, PaperBaselineFailsTheBounds) {
  const Case& c = GetParam();
  const LaunchFigures f = RunLaunchCase(c, Strategy::kPaperBaseline);
  ASSERT_TRUE(f.comfort.response_delay_s.has_value());
  EXPECT_GT(*f.comfort.response_delay_s, Bound(0.150, c.delay_s));
  ASSERT_TRUE(f.comfort.post_lockup_accel_p2p_m_s2.has_value());
  EXPECT_GT(*f.comfort.post_lockup_accel_p2p_m_s2, Bound(0.15, c.p2p));
  if (c.grade == 0.0) {
    EXPECT_GT(f.comfort.peak_jerk_filtered_m_s3, Bound(PeakJerkTarget(c), c.peak_jerk));
  }
  if (std::string(c.name) != "100_grade10_one" && std::string(c.name) != "100_grade10_two") {
    EXPECT_GT(f.comfort.rms_jerk_filtered_m_s3, Bound(4.0, c.rms_jerk));
  }
}

// The post-lock-up torque hold is what meets the p2p target at part load: without it (hold
// time 0) the engine torque falls with speed at constant pedal and the p2p is 0.25..0.75 m/s^2
// on the 8 launches at 30 and 50 % pedal. (At 100 % pedal there is no hold: the comfort p2p is
// 0.082..0.137 m/s^2 without it.)
TEST(TorqueHold, WithoutItPartLoadFailsTheP2pBound) {
  CalibrationBlock calibration = WithStrategy(Strategy::kComfort);
  calibration.Set(Param::kComfortTorqueHoldTime_s, 0.0F);
  int part_load = 0;
  for (const Case& c : kCases) {
    if (c.pedal > 0.75) continue;
    ++part_load;
    const LaunchFigures f =
        MeasureLaunch(StandardLaunch(std::string("launch_") + c.name, calibration));
    ASSERT_TRUE(f.comfort.post_lockup_accel_p2p_m_s2.has_value()) << c.name;
    EXPECT_GT(*f.comfort.post_lockup_accel_p2p_m_s2, Bound(0.15, c.p2p)) << c.name;
  }
  EXPECT_EQ(part_load, 8);
}

// The micro-slip close (strategy item 7) is what meets the damping bounds: without it
// (ComfortMicroSlip_rad_s 0, the controller before it) 5 of the 7 bounded launches fail them,
// 0.219..0.283 (50_flat_two, 0.309, and since the road-load share 50_grade10_two, 0.302, meet
// their bounds either way: regression guards only there); the paper baseline fails them on
// 50_grade10_two (0.240).
TEST(MicroSlip, WithoutItTheDampingBoundFails) {
  CalibrationBlock calibration = WithStrategy(Strategy::kComfort);
  calibration.Set(Param::kComfortMicroSlip_rad_s, 0.0F);
  int failed = 0;
  for (const Case& c : kCases) {
    if (c.zeta <= 0.0 || std::string(c.name) == "50_flat_two" ||
        std::string(c.name) == "50_grade10_two") {
      continue;
    }
    const LaunchFigures f =
        MeasureLaunch(StandardLaunch(std::string("launch_") + c.name, calibration));
    ASSERT_TRUE(f.comfort.shuffle.has_value()) << c.name;
    EXPECT_LT(f.comfort.shuffle->damping_ratio, DampingBound(c.zeta)) << c.name;
    ++failed;
  }
  EXPECT_EQ(failed, 5);
}

TEST(MicroSlip, PaperBaselineFailsTheDampingBoundOnTheGrade) {
  const LaunchFigures f = MeasureLaunch(
      StandardLaunch("launch_50_grade10_two", WithStrategy(Strategy::kPaperBaseline)));
  ASSERT_TRUE(f.comfort.shuffle.has_value());
  EXPECT_LT(f.comfort.shuffle->damping_ratio, DampingBound(0.274));
}

// The road-load share (strategy item 8) is what meets the friction-work target on
// 30_grade10_two: with the share constant (ComfortShareZeroLoad 0, the controller before it)
// W/KE is 1.76 against 1.3; on the flat the rule changes nothing (H = 0).
TEST(LoadShare, WithoutItTheGradeFailsTheWorkBound) {
  CalibrationBlock calibration = WithStrategy(Strategy::kComfort);
  calibration.Set(Param::kComfortShareZeroLoad, 0.0F);
  const LaunchFigures off = MeasureLaunch(StandardLaunch("launch_30_grade10_two", calibration));
  ASSERT_TRUE(off.comfort.friction_work_per_kinetic_energy.has_value());
  EXPECT_GT(*off.comfort.friction_work_per_kinetic_energy, 1.3);
  const LaunchFigures flat_off = MeasureLaunch(StandardLaunch("launch_50_flat_two", calibration));
  const LaunchFigures flat_on =
      MeasureLaunch(StandardLaunch("launch_50_flat_two", WithStrategy(Strategy::kComfort)));
  ASSERT_TRUE(flat_on.comfort.time_to_lockup_s.has_value());
  ASSERT_TRUE(flat_off.comfort.time_to_lockup_s.has_value());
  EXPECT_EQ(*flat_on.comfort.time_to_lockup_s, *flat_off.comfort.time_to_lockup_s);
  EXPECT_EQ(flat_on.comfort.rms_jerk_filtered_m_s3, flat_off.comfort.rms_jerk_filtered_m_s3);
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  return std::string("pedal") + info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Standard, LaunchTarget, ::testing::ValuesIn(kCases), Name);

// Judder-prone friction (sil/scenarios/judder_50_flat_*.toml, mu falling with slip, static
// above kinetic): at most 3 stick-slip transitions and peak jerk <= 30 m/s^3, and the
// two-clutch launch no worse than the one-clutch one (peak and RMS jerk), issue 11. Comfort:
// 1 transition on each; before the stuck-clutch torque hold in synchronisation 5 on one clutch;
// the paper baseline 5 and 4.
struct JudderFigures {
  sil::ComfortMetrics one, two;
};

JudderFigures RunJudder(Strategy strategy) {
  return {MeasureLaunch(StandardLaunch("judder_50_flat_one", WithStrategy(strategy))).comfort,
          MeasureLaunch(StandardLaunch("judder_50_flat_two", WithStrategy(strategy))).comfort};
}

TEST(Judder, ComfortStrategyMeetsTheTargets) {
  const JudderFigures j = RunJudder(Strategy::kComfort);
  for (const sil::ComfortMetrics* m : {&j.one, &j.two}) {
    EXPECT_LE(m->slip_to_lock_transitions[0] + m->slip_to_lock_transitions[1], 3);
    EXPECT_LE(m->peak_jerk_filtered_m_s3, 30.0);
  }
  EXPECT_LE(j.two.peak_jerk_filtered_m_s3, j.one.peak_jerk_filtered_m_s3);
  EXPECT_LE(j.two.rms_jerk_filtered_m_s3, j.one.rms_jerk_filtered_m_s3);
}

TEST(Judder, PaperBaselineFailsTheTransitionBound) {
  const JudderFigures j = RunJudder(Strategy::kPaperBaseline);
  EXPECT_GT(j.one.slip_to_lock_transitions[0], 3);
  EXPECT_GT(j.two.slip_to_lock_transitions[0], 3);
}

// The 1 ms pressure loop tracks better than the open-loop chain on the same launch.
TEST(PressureLoop, ClosedLoopTracksBetterThanOpenLoop) {
  const Case c = kCases[4];  // 50 % flat, one clutch
  const LaunchFigures closed = RunLaunchCase(c, Strategy::kComfort);
  const LaunchFigures open = RunLaunchCase(c, Strategy::kPaperBaseline);
  EXPECT_LT(closed.pressure_rms_error_Pa, 0.5 * open.pressure_rms_error_Pa);
}

}  // namespace
}  // namespace dct::tcu::test
