// Closed-loop launches on the bench (dct/sil/bench): the standard scenarios of sil/scenarios
// (30/50/100 % pedal, flat and 10 % grade, ONE_CLUTCH and TWO_CLUTCH), float and fixed point
// (24 launches), the real firmware against the real plant coupled only by catalogue frames,
// 1 ms lockstep. Bounds and their reasoning: docs/controller.md, "Closed-loop bounds".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "dct/sil/bench/bench.hpp"
#include "dct/sil/launch_figures.hpp"

namespace dct::sil {
namespace {

constexpr double kIdle_rad_s = 83.776;      // plant idle, 800 rpm
constexpr double kStallMargin_rad_s = 5.0;  // engine never below idle - 5 rad/s
constexpr double kMaxLockTime_s = 3.6;      // pedal start to clutch 1 locked
// |d/dt| of the 10 ms mean acceleration after the brake release: the comfort strategy (the
// default) reaches 10.1..10.6 on the flat (bound 1.1 x 10.6; the paper baseline's 28.0..29.9
// fail it, PaperBaselineFailsTheFlatJerkBound) and 47.6..51.8 on 10 % (bound 55 = 1.06 x
// 51.8): there the brake release rings the driveline (~8 Hz, +-0.7 m/s^2) and the roll-back
// arrest adds to it; the baseline's 40..50 pass that bound (regression guard only; the
// issue 11 jerk targets are judged on the 10 Hz filtered jerk, launch_target_test).
constexpr double kMaxJerk_m_s3 = 11.7;
constexpr double kMaxJerkGrade_m_s3 = 55.0;
constexpr double kMinFrictionWork_J = 1000.0;   // "does friction work" in TWO_CLUTCH
constexpr double kBackwardTolerance_Nm = 0.5;   // clutch 2 torque never below -0.5 Nm
constexpr double kHandbackStep = 0.015 + 1e-6;  // 1.5 /s * 10 ms: throttle change per 10 ms

// pedal %, grade (0 or 10 %), mode, arithmetic: names a file launch_<p>_<flat|grade10>_<mode>.
using Case = std::tuple<int, int, std::string, Arithmetic>;

struct CaseRun {
  LaunchResult result;
  LaunchFigures figures;
  double clutch1_work_J = 0.0;  // the plant's energy accounts
  double clutch2_work_J = 0.0;
};

std::string ScenarioName(const Case& c) {
  return "launch_" + std::to_string(std::get<0>(c)) +
         (std::get<1>(c) > 0 ? "_grade10_" : "_flat_") + std::get<2>(c);
}

CaseRun RunCase(const Case& c) {
  std::string error;
  auto launch =
      LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/" + ScenarioName(c) + ".toml", error);
  EXPECT_TRUE(launch) << error;
  CaseRun run;
  if (!launch) return run;
  launch->arithmetic = std::get<3>(c);
  run.result = RunLaunch(*launch);
  EXPECT_TRUE(run.result.ok) << run.result.error;
  run.figures = ComputeLaunchFigures(launch->scenario, run.result.rows, run.result.tcu);
  run.clutch1_work_J = run.result.metrics["plant"]["clutch1_friction_J"].get<double>();
  run.clutch2_work_J = run.result.metrics["plant"]["clutch2_friction_J"].get<double>();
  return run;
}

class ClosedLoopLaunch : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedLoopLaunch, LocksWithinBoundsWithoutStallOrBackwardTorque) {
  const CaseRun run = RunCase(GetParam());
  const LaunchFigures& r = run.figures;
  std::printf(
      "lock %.3f s, min engine %.1f rad/s, peak jerk %.1f m/s^3, W1 %.0f J, W2 %.0f J, "
      "min T2 %.3f Nm, v_end %.2f m/s\n",
      r.lock_time_s, r.min_engine_rad_s, r.peak_jerk_m_s3, run.clutch1_work_J, run.clutch2_work_J,
      r.min_clutch2_torque_Nm, r.final_speed_m_s);
  EXPECT_TRUE(run.result.calibration_ok);
  EXPECT_FALSE(r.fault) << "diagnostic " << static_cast<int>(r.diagnostic);
  ASSERT_TRUE(r.locked);
  EXPECT_EQ(r.final_phase, static_cast<int>(can::LaunchPhase::kLocked));
  EXPECT_LE(r.lock_time_s, kMaxLockTime_s);
  EXPECT_GE(r.min_engine_rad_s, kIdle_rad_s - kStallMargin_rad_s);
  EXPECT_LE(r.peak_jerk_m_s3, std::get<1>(GetParam()) > 0 ? kMaxJerkGrade_m_s3 : kMaxJerk_m_s3);
  EXPECT_LE(r.max_throttle_step, kHandbackStep);
  EXPECT_GT(run.clutch1_work_J, kMinFrictionWork_J);
  EXPECT_GE(r.min_clutch2_torque_Nm, -kBackwardTolerance_Nm);
  if (std::get<2>(GetParam()) == "two" && std::get<1>(GetParam()) == 0) {
    EXPECT_GT(run.clutch2_work_J, kMinFrictionWork_J);
  } else if (std::get<2>(GetParam()) == "two") {
    // On 10 % the road-load share (docs/controller.md, strategy item 8) takes clutch 2's share
    // to 0 within its release time of the slip (the hill-hold's H >= ComfortShareZeroLoad x
    // T_e): clutch 2 engages, then gives its share to clutch 1 (measured 157..177 J; with the
    // share constant 7.2..8.6 kJ).
    EXPECT_GT(run.clutch2_work_J, 1.0);
    EXPECT_LT(run.clutch2_work_J, kMinFrictionWork_J);
  } else {
    EXPECT_LT(run.clutch2_work_J, 1.0);
  }
  EXPECT_EQ(r.overruns, 0U);
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  const auto& [pedal, grade, mode, arith] = info.param;
  return "pedal" + std::to_string(pedal) + (grade > 0 ? "_grade10_" : "_flat_") + mode +
         (arith == Arithmetic::kFixed ? "_fixed" : "_float");
}

INSTANTIATE_TEST_SUITE_P(
    Standard, ClosedLoopLaunch,
    ::testing::Combine(::testing::Values(30, 50, 100), ::testing::Values(0, 10),
                       ::testing::Values("one", "two"),
                       ::testing::Values(Arithmetic::kFloat, Arithmetic::kFixed)),
    Name);

// The flat jerk bound fails on the paper baseline (LaunchStrategy 0): 28.0..29.9 m/s^3.
TEST(ClosedLoopBaseline, PaperBaselineFailsTheFlatJerkBound) {
  for (const int pedal : {30, 50, 100}) {
    for (const char* mode : {"one", "two"}) {
      std::string error;
      auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/" +
                                   ScenarioName({pedal, 0, mode, Arithmetic::kFloat}) + ".toml",
                               error);
      ASSERT_TRUE(launch) << error;
      launch->calibration.Set(tcu::Param::kLaunchStrategy, 0.0F);
      const LaunchResult result = RunLaunch(*launch);
      ASSERT_TRUE(result.ok) << result.error;
      const LaunchFigures f = ComputeLaunchFigures(launch->scenario, result.rows, result.tcu);
      std::printf("baseline %d %% flat %s: peak jerk %.1f m/s^3\n", pedal, mode, f.peak_jerk_m_s3);
      EXPECT_GT(f.peak_jerk_m_s3, kMaxJerk_m_s3) << pedal << " " << mode;
    }
  }
}

// The two arithmetics are one controller: the same launch within stated tolerances.
TEST(ClosedLoopArithmetics, FixedPointTracksFloat) {
  for (const char* mode : {"one", "two"}) {
    const CaseRun f = RunCase({50, 0, mode, Arithmetic::kFloat});
    const CaseRun q = RunCase({50, 0, mode, Arithmetic::kFixed});
    EXPECT_NEAR(q.figures.lock_time_s, f.figures.lock_time_s, 0.010);
    EXPECT_NEAR(q.clutch1_work_J, f.clutch1_work_J, 0.01 * f.clutch1_work_J);
    EXPECT_NEAR(q.clutch2_work_J, f.clutch2_work_J, 0.01 * f.clutch1_work_J);
    EXPECT_NEAR(q.figures.final_speed_m_s, f.figures.final_speed_m_s, 0.02);
  }
}

// Lockstep determinism: the same launch twice is bit-identical.
TEST(ClosedLoopDeterminism, SameInputsSameOutputs) {
  const CaseRun a = RunCase({50, 0, "one", Arithmetic::kFixed});
  const CaseRun b = RunCase({50, 0, "one", Arithmetic::kFixed});
  ASSERT_EQ(a.result.rows.size(), b.result.rows.size());
  ASSERT_EQ(a.result.tcu.size(), b.result.tcu.size());
  for (std::size_t i = 0; i < a.result.rows.size(); ++i) {
    ASSERT_EQ(a.result.rows[i].solenoid1_current_A, b.result.rows[i].solenoid1_current_A) << i;
    ASSERT_EQ(a.result.tcu[i].throttle_request, b.result.tcu[i].throttle_request) << i;
  }
}

}  // namespace
}  // namespace dct::sil
