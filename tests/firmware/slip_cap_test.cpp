// The comfort slip torque cap's balance bound (docs/controller.md, strategy item 6): with the
// ECU's torque estimate low, the cap c x T_e alone lets the throttle's flare cut and the cap
// run away together; c x max(T_e, T_bal), T_bal the engine's torque by its own balance
// (LPF(T_c + J_e dw_d/dt)), lets the launch lock. Each launch on the bench (float and fixed
// point), measured by the sil/core metrics; each bound is issue 11's target and fails with the
// bound off (ComfortSlipCapBalanceTime_s = 0, the controller before it), figures in the docs.
#include <gtest/gtest.h>

#include <string>

#include "launch_targets.hpp"

namespace dct::tcu::test {
namespace {

using sil::Arithmetic;

constexpr double kIdle_rad_s = 83.776;
// Paper baseline's time to lock-up on launch_30_flat_two (launch_table 0); issue 11 allows
// 10 % more (launch_target_test's table).
constexpr double kBaselineLock30FlatTwo_s = 1.666;

CalibrationBlock Comfort(bool balance_bound) {
  CalibrationBlock c = WithStrategy(Strategy::kComfort);
  if (!balance_bound) c.Set(Param::kComfortSlipCapBalanceTime_s, 0.0F);
  return c;
}

sil::Launch Biased(const std::string& scenario, bool balance_bound, Arithmetic arithmetic,
                   double bias) {
  sil::Launch launch = StandardLaunch(scenario, Comfort(balance_bound));
  launch.arithmetic = arithmetic;
  launch.params.engine.torque_estimate_bias_fraction = bias;
  return launch;
}

// The robustness campaign's sample s79 (sil/campaigns/robustness.toml, seed 1), one of the
// five launches that never locked: clutch 1 friction 0.81, solenoid 0.86, the estimate 6.1 %
// low, 1475 kg, 0.7 % grade, oil at 108 C. Sensor noise off (the figures do not hinge on it).
sil::Launch CampaignS79(const std::string& scenario, bool balance_bound, Arithmetic arithmetic) {
  sil::Launch launch = StandardLaunch(scenario, Comfort(balance_bound));
  launch.arithmetic = arithmetic;
  plant::PlantParams& p = launch.params;
  p.clutch1.clearance_m = 1.6211536263683797e-3;
  p.clutch1.friction_scale = 0.808448916179455;
  p.clutch1.vfs_gain = 0.8576507577745986;
  p.clutch2.clearance_m = 1.4621498446351967e-3;
  p.clutch2.friction_scale = 1.0091159609029017;
  p.clutch2.vfs_gain = 1.1349357591101146;
  p.engine.torque_estimate_bias_fraction = -0.060970903900329304;
  p.hydraulics.oil_temperature_C = 107.86154405493888;
  p.vehicle.mass_kg = 1474.8042455080624;
  launch.scenario.road_grade = 0.006961001638493871;
  return launch;
}

// Locks once on clutch 1, no fault, engine above idle - 5 rad/s (the campaign's clean launch).
void ExpectCleanLock(const LaunchFigures& f, const char* what) {
  EXPECT_FALSE(f.run.fault) << what;
  EXPECT_TRUE(f.comfort.time_to_lockup_s.has_value()) << what;
  EXPECT_EQ(f.comfort.slip_to_lock_transitions[0], 1) << what;
  EXPECT_GE(f.min_engine_rad_s, kIdle_rad_s - 5.0) << what;
}

class SlipCapBalance : public ::testing::TestWithParam<Arithmetic> {};

// judder_50_flat_two with the estimate 10 % low: bound off 8 slip-to-lock transitions, 54.7
// m/s^3, lock 2.875 s; on: 1 transition, 24.4 m/s^3, 1.628 s (float).
TEST_P(SlipCapBalance, LowEstimateJudderLaunchMeetsTheJudderTargets) {
  const LaunchFigures f = MeasureLaunch(Biased("judder_50_flat_two", true, GetParam(), -0.1));
  ExpectCleanLock(f, "judder_50_flat_two, estimate -10 %");
  EXPECT_LE(f.comfort.slip_to_lock_transitions[0] + f.comfort.slip_to_lock_transitions[1], 3);
  EXPECT_LE(f.comfort.peak_jerk_filtered_m_s3, 30.0);
}

// launch_30_flat_two with the estimate 10 % low: bound off lock-up at 1.927 s, on 1.803 s
// (1.1 x the baseline's 1.666 s = 1.833 s allowed).
TEST_P(SlipCapBalance, LowEstimatePartLoadLaunchLocksInTime) {
  const LaunchFigures f = MeasureLaunch(Biased("launch_30_flat_two", true, GetParam(), -0.1));
  ExpectCleanLock(f, "launch_30_flat_two, estimate -10 %");
  ASSERT_TRUE(f.comfort.time_to_lockup_s.has_value());
  EXPECT_LE(*f.comfort.time_to_lockup_s, 1.10 * kBaselineLock30FlatTwo_s);
}

// The campaign's runaway: bound off, throttle and clutch torque fall to near zero with the
// clutch still slipping and the launch never locks (one and two clutches); on, both lock.
TEST_P(SlipCapBalance, CampaignRunawayVehicleLocks) {
  for (const char* scenario : {"launch_30_flat_one", "launch_30_flat_two"}) {
    ExpectCleanLock(MeasureLaunch(CampaignS79(scenario, true, GetParam())), scenario);
  }
}

std::string ArithmeticName(const ::testing::TestParamInfo<Arithmetic>& info) {
  return info.param == Arithmetic::kFixed ? "fixed" : "float";
}

INSTANTIATE_TEST_SUITE_P(Arithmetics, SlipCapBalance,
                         ::testing::Values(Arithmetic::kFloat, Arithmetic::kFixed), ArithmeticName);

// The same three launches fail their bounds with the balance bound off (float): what the
// bound is for, so the tests above can fail.
TEST(SlipCapBalanceOff, TheLowEstimateLaunchesFailTheirBounds) {
  const LaunchFigures judder =
      MeasureLaunch(Biased("judder_50_flat_two", false, Arithmetic::kFloat, -0.1));
  EXPECT_GT(judder.comfort.slip_to_lock_transitions[0], 3);
  EXPECT_GT(judder.comfort.peak_jerk_filtered_m_s3, 30.0);
  const LaunchFigures part =
      MeasureLaunch(Biased("launch_30_flat_two", false, Arithmetic::kFloat, -0.1));
  ASSERT_TRUE(part.comfort.time_to_lockup_s.has_value());
  EXPECT_GT(*part.comfort.time_to_lockup_s, 1.10 * kBaselineLock30FlatTwo_s);
  for (const char* scenario : {"launch_30_flat_one", "launch_30_flat_two"}) {
    const LaunchFigures f = MeasureLaunch(CampaignS79(scenario, false, Arithmetic::kFloat));
    EXPECT_FALSE(f.comfort.time_to_lockup_s.has_value()) << scenario;
  }
}

// With the estimate right or 10 % high the bound never lifts the cap on the standard flat
// launches: the same lock-up time and RMS jerk as without it, bit for bit.
TEST(SlipCapBalanceOff, ChangesNothingOnTheFlatStandardLaunchesWithARightOrHighEstimate) {
  for (const double bias : {0.0, 0.1}) {
    for (const char* scenario :
         {"launch_30_flat_one", "launch_30_flat_two", "launch_50_flat_one", "launch_50_flat_two",
          "launch_100_flat_one", "launch_100_flat_two"}) {
      const LaunchFigures on = MeasureLaunch(Biased(scenario, true, Arithmetic::kFloat, bias));
      const LaunchFigures off = MeasureLaunch(Biased(scenario, false, Arithmetic::kFloat, bias));
      ASSERT_TRUE(on.comfort.time_to_lockup_s.has_value()) << scenario << " " << bias;
      ASSERT_TRUE(off.comfort.time_to_lockup_s.has_value()) << scenario << " " << bias;
      EXPECT_EQ(*on.comfort.time_to_lockup_s, *off.comfort.time_to_lockup_s)
          << scenario << " " << bias;
      EXPECT_EQ(on.comfort.rms_jerk_filtered_m_s3, off.comfort.rms_jerk_filtered_m_s3)
          << scenario << " " << bias;
    }
  }
}

}  // namespace
}  // namespace dct::tcu::test
