// No clutch torque against the brake across the robustness campaign's spread (issue 12,
// docs/campaign.md): the comfort pre-fill on the bench (dct/sil/bench) against plants at the
// corners of the kiss-point spread (clearance 1.2 / 1.8 mm, +-10 kPa), of the solenoid's
// (VFS gain 0.85 / 1.15) and friction scale 1.2, both clutches (TWO_CLUTCH), float and fixed.
// Bound: abs(T1) + abs(T2) <= 5 Nm while the driver's brake torque is above 1 Nm, the
// campaign's target (derived.torque_against_brake_Nm). The firmware before the fix
// (open-loop kiss current, time-only fill pulse) gave 109 Nm on the 1.2 mm / 1.15 corner.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "dct/sil/bench/bench.hpp"

namespace dct::sil {
namespace {

constexpr double kBrakeHeld_Nm = 1.0;        // as sil/campaign's derived metric
constexpr double kMaxAgainstBrake_Nm = 5.0;  // the campaign's no_torque_against_brake target
constexpr double kFrictionScale = 1.2;       // the campaign's most grippy clutch

// clearance m, VFS gain, arithmetic
using Corner = std::tuple<double, double, Arithmetic>;

class PrefillSafety : public ::testing::TestWithParam<Corner> {};

TEST_P(PrefillSafety, NoTorqueAgainstTheBrake) {
  const auto [clearance_m, vfs_gain, arithmetic] = GetParam();
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/launch_50_flat_two.toml", error);
  ASSERT_TRUE(launch) << error;
  launch->arithmetic = arithmetic;
  for (plant::ClutchParams* c : {&launch->params.clutch1, &launch->params.clutch2}) {
    c->clearance_m = clearance_m;
    c->vfs_gain = vfs_gain;
    c->friction_scale = kFrictionScale;
  }
  const LaunchResult r = RunLaunch(*launch);
  ASSERT_TRUE(r.ok) << r.error;
  double worst_Nm = 0.0;
  double worst_at_s = 0.0;
  for (const TraceRow& row : r.rows) {
    if (row.brake_torque_Nm <= kBrakeHeld_Nm) continue;
    const double against = std::abs(row.clutch1_torque_Nm) + std::abs(row.clutch2_torque_Nm);
    if (against > worst_Nm) {
      worst_Nm = against;
      worst_at_s = row.time_s;
    }
  }
  std::printf("largest torque against the brake %.2f Nm at %.3f s\n", worst_Nm, worst_at_s);
  EXPECT_LE(worst_Nm, kMaxAgainstBrake_Nm);
  EXPECT_TRUE(r.metrics["launch"]["lockup_s"].is_number()) << "the launch still locks";
}

INSTANTIATE_TEST_SUITE_P(
    Corners, PrefillSafety,
    ::testing::Combine(::testing::Values(1.2e-3, 1.8e-3), ::testing::Values(0.85, 1.15),
                       ::testing::Values(Arithmetic::kFloat, Arithmetic::kFixed)),
    [](const ::testing::TestParamInfo<Corner>& corner) {
      const double clearance = std::get<0>(corner.param);
      const double gain = std::get<1>(corner.param);
      return std::string(clearance < 1.5e-3 ? "clearance1p2" : "clearance1p8") +
             (gain > 1.0 ? "_vfs1p15" : "_vfs0p85") +
             (std::get<2>(corner.param) == Arithmetic::kFixed ? "_fixed" : "_float");
    });

}  // namespace
}  // namespace dct::sil
