// Adaptation in closed loop on the bench (dct/sil/bench): successive launches of one vehicle
// (launch_50_flat_one), the TCU's NV adaptation record carried from each launch to the next
// as a power cycle would keep it, both arithmetics. Issue 12's targets:
//   kiss point shifted by +-50 kPa (return spring preload 450 -/+ 150 N: (F0 + k x_c) / A_p,
//   docs/plant-model.md section 15) -> estimate within 10 kPa after <= 5 launches;
//   friction off by +-20 % -> feed-forward torque error <= 5 % after <= 10 launches, the error
//   being sum |T_model(p) - T_plant| / sum T_plant over slip and synchronisation (clutch 1
//   torque above 20 Nm), T_model(p) = (p - p_kiss^) N_s R_m mu A f^ with the values in force;
//   a negative mu-v slope -> no sustained stick-slip after adaptation (the mu-v slope monitor).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "dct/can/values.hpp"
#include "dct/sil/bench/bench.hpp"

namespace dct::sil {
namespace {

constexpr double kTorquePerPressure1 = 8 * 0.090 * 0.13 * 2.941e-3;  // the calibration's, Nm/Pa
constexpr double kSpringRate_N_m = 1e5;
constexpr double kClearance_m = 1.5e-3;
constexpr double kPistonArea_m2 = 3.0e-3;

struct Adapted {
  double kiss_Pa = 2.0e5;
  double friction = 1.0;
};

// Runs one launch from `record` (empty: blank NV); returns the record and estimates after it.
LaunchResult RunFrom(Launch launch, const std::vector<std::uint8_t>& record,
                     std::vector<std::uint8_t>& next, Adapted& after) {
  launch.adaptation = record;
  LaunchResult r = RunLaunch(launch);
  EXPECT_TRUE(r.ok) << r.error;
  const nlohmann::json& a = r.metrics["tcu"]["board"]["adaptation"];
  after.kiss_Pa = a["clutch1"]["kiss_pressure_Pa"].get<double>();
  after.friction = a["clutch1"]["friction_factor"].get<double>();
  const std::string hex = a["nv_hex"].get<std::string>();
  next.clear();
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    next.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return r;
}

double FeedForwardError(const LaunchResult& r, const Adapted& in_force) {
  double error = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < r.rows.size() && i < r.tcu.size(); ++i) {
    const int phase = r.tcu[i].phase;
    const double t = r.rows[i].clutch1_torque_Nm;
    const bool slipping = phase == static_cast<int>(can::LaunchPhase::kSlip) ||
                          phase == static_cast<int>(can::LaunchPhase::kSync);
    if (!slipping || t <= 20.0) continue;
    const double model = (r.rows[i].clutch1_pressure_Pa - in_force.kiss_Pa) * kTorquePerPressure1 *
                         in_force.friction;
    error += std::abs(model - t);
    total += t;
  }
  return total > 0.0 ? error / total : 1.0;
}

Launch LoadStandard(Arithmetic arithmetic) {
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/launch_50_flat_one.toml", error);
  EXPECT_TRUE(launch) << error;
  Launch l = launch ? *launch : Launch{};
  l.arithmetic = arithmetic;
  return l;
}

using KissCase = std::tuple<double, Arithmetic>;  // preload N, arithmetic
class KissAdaptation : public ::testing::TestWithParam<KissCase> {};

TEST_P(KissAdaptation, WithinTenKilopascalsAfterFiveLaunches) {
  Launch launch = LoadStandard(std::get<1>(GetParam()));
  launch.params.clutch1.return_spring_preload_N = std::get<0>(GetParam());
  const double true_kiss_Pa =
      (std::get<0>(GetParam()) + kSpringRate_N_m * kClearance_m) / kPistonArea_m2;
  std::vector<std::uint8_t> record;
  std::vector<std::uint8_t> next;
  Adapted after;
  for (int i = 1; i <= 5; ++i) {
    (void)RunFrom(launch, record, next, after);
    record = next;
    std::printf("launch %d: kiss %.1f kPa (true %.1f), friction %.4f\n", i, after.kiss_Pa / 1e3,
                true_kiss_Pa / 1e3, after.friction);
  }
  EXPECT_NEAR(after.kiss_Pa, true_kiss_Pa, 10e3);
}

INSTANTIATE_TEST_SUITE_P(
    Shifted, KissAdaptation,
    ::testing::Combine(::testing::Values(300.0, 600.0),
                       ::testing::Values(Arithmetic::kFloat, Arithmetic::kFixed)),
    [](const ::testing::TestParamInfo<KissCase>& c) {
      return std::string(std::get<0>(c.param) < 450.0 ? "minus50kPa" : "plus50kPa") +
             (std::get<1>(c.param) == Arithmetic::kFixed ? "_fixed" : "_float");
    });

using FrictionCase = std::tuple<double, Arithmetic>;  // friction scale, arithmetic
class FrictionAdaptation : public ::testing::TestWithParam<FrictionCase> {};

TEST_P(FrictionAdaptation, FeedForwardWithinFivePercentAfterTenLaunches) {
  Launch launch = LoadStandard(std::get<1>(GetParam()));
  launch.params.clutch1.friction_scale = std::get<0>(GetParam());
  std::vector<std::uint8_t> record;
  std::vector<std::uint8_t> next;
  Adapted in_force;
  Adapted after;
  double first = 0.0;
  double last = 0.0;
  for (int i = 1; i <= 10; ++i) {
    const LaunchResult r = RunFrom(launch, record, next, after);
    last = FeedForwardError(r, in_force);
    if (i == 1) first = last;
    std::printf("launch %d: feed-forward torque error %.2f %% -> friction %.4f\n", i, 100.0 * last,
                after.friction);
    record = next;
    in_force = after;
  }
  EXPECT_GT(first, 0.10) << "the calibration's model is off on this plant";
  EXPECT_LE(last, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Off20Percent, FrictionAdaptation,
                         ::testing::Combine(::testing::Values(0.8, 1.2),
                                            ::testing::Values(Arithmetic::kFloat,
                                                              Arithmetic::kFixed)),
                         [](const ::testing::TestParamInfo<FrictionCase>& c) {
                           return std::string(std::get<0>(c.param) < 1.0 ? "minus20" : "plus20") +
                                  (std::get<1>(c.param) == Arithmetic::kFixed ? "_fixed"
                                                                              : "_float");
                         });

// --- The mu-v slope monitor on judder-prone plants ---------------------------------------
// Issue 12: "on a negative mu-v slope plant, no sustained stick-slip after adaptation". Five
// launches of one vehicle, NV carried over; after the first the monitor has the slope and
// clutch 1 is judder-prone, and every later launch (adapted) locks with at most one
// stick-slip transition on clutch 1 (the campaign's criterion, docs/campaign.md) and a peak
// jerk within issue 11's judder bound (30 m/s^3). Without the monitor's reaction (the
// launch-mean friction line) launch 2 had a peak jerk of 43 m/s^3 on judder_50_flat_one and
// 29 stick-slip transitions on the -4e-4 s/rad plant. The -4e-4 plant at 30 % pedal too: the
// judder campaign's case that failed before the slip torque cap's balance bound (its first
// launch's slope fit was refused, docs/controller.md, "Mu-v slope monitor").
struct JudderCase {
  const char* name;
  const char* scenario;
  double slope_delta_s_rad;  // added to both clutches' mu-v slope (0: the scenario's curve)
  Arithmetic arithmetic;
};
void PrintTo(const JudderCase& c, std::ostream* os) {
  *os << c.name;
}
class JudderAdaptation : public ::testing::TestWithParam<JudderCase> {};

TEST_P(JudderAdaptation, NoSustainedStickSlipAfterAdaptation) {
  const JudderCase& c = GetParam();
  std::string error;
  auto loaded = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/" + c.scenario, error);
  ASSERT_TRUE(loaded) << error;
  Launch launch = *loaded;
  launch.arithmetic = c.arithmetic;
  launch.params.clutch1.mu_slope_delta_s_rad = c.slope_delta_s_rad;
  launch.params.clutch2.mu_slope_delta_s_rad = c.slope_delta_s_rad;
  std::vector<std::uint8_t> record;
  std::vector<std::uint8_t> next;
  Adapted after;
  for (int i = 1; i <= 5; ++i) {
    const LaunchResult r = RunFrom(launch, record, next, after);
    record = next;
    const nlohmann::json& a = r.metrics["tcu"]["board"]["adaptation"]["clutch1"];
    const int transitions = r.metrics["launch"]["clutch1"]["stick_slip_transitions"].get<int>();
    const double peak = r.metrics["comfort"]["peak_jerk_filtered_m_s3"].get<double>();
    std::printf(
        "launch %d: stick-slip transitions %d, peak jerk %.1f m/s^3, lock-up %.3f s; "
        "then slope %.2e /(rad/s), judder-prone %d, friction %.4f, kiss %.1f kPa\n",
        i, transitions, peak, r.metrics["launch"]["lockup_s"].get<double>(),
        a["mu_slope_per_rad_s"].get<double>(), a["judder_prone"].get<bool>() ? 1 : 0,
        after.friction, after.kiss_Pa / 1e3);
    EXPECT_TRUE(a["judder_prone"].get<bool>()) << "launch " << i;
    if (i == 1) continue;  // the first launch runs on the calibration's values
    EXPECT_LE(transitions, 1) << "launch " << i;
    EXPECT_LE(peak, 30.0) << "launch " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(
    NegativeMuSlope, JudderAdaptation,
    ::testing::Values(
        JudderCase{"judder_50_flat_one_float", "judder_50_flat_one.toml", 0.0, Arithmetic::kFloat},
        JudderCase{"judder_50_flat_one_fixed", "judder_50_flat_one.toml", 0.0, Arithmetic::kFixed},
        JudderCase{"slope_minus4e4_50_flat_one_float", "launch_50_flat_one.toml", -4e-4,
                   Arithmetic::kFloat},
        JudderCase{"slope_minus4e4_50_flat_one_fixed", "launch_50_flat_one.toml", -4e-4,
                   Arithmetic::kFixed},
        JudderCase{"slope_minus4e4_30_flat_one_float", "launch_30_flat_one.toml", -4e-4,
                   Arithmetic::kFloat},
        JudderCase{"slope_minus4e4_30_flat_one_fixed", "launch_30_flat_one.toml", -4e-4,
                   Arithmetic::kFixed}),
    [](const ::testing::TestParamInfo<JudderCase>& c) { return std::string(c.param.name); });

// The nominal (rising) friction is not judder-prone: the monitor reads a positive slope and
// changes nothing of the adaptation as it was.
TEST(JudderAdaptation, TheNominalClutchIsNotJudderProne) {
  for (const Arithmetic arithmetic : {Arithmetic::kFloat, Arithmetic::kFixed}) {
    std::vector<std::uint8_t> next;
    Adapted after;
    const LaunchResult r = RunFrom(LoadStandard(arithmetic), {}, next, after);
    const nlohmann::json& a = r.metrics["tcu"]["board"]["adaptation"]["clutch1"];
    EXPECT_GT(a["mu_slope_per_rad_s"].get<double>(), 2e-4);
    EXPECT_EQ(a["slope_launches"].get<int>(), 1);
    EXPECT_FALSE(a["judder_prone"].get<bool>());
  }
}

}  // namespace
}  // namespace dct::sil
