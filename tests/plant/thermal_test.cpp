// Lumped clutch thermal model (docs/plant-model.md section 16): the friction work heats each
// clutch's pack, the cooling oil pulls it back to the oil temperature with time constant C / G.
#include <gtest/gtest.h>

#include <cmath>

#include "dct/plant/plant.hpp"
#include "launch_profile.hpp"

namespace dct::plant {
namespace {

// The open-loop two-clutch launch of launch_profile.hpp, then `hold_s` more with its last input.
void Launch(Plant& plant, double hold_s) {
  const int n = static_cast<int>((test::kLaunchDuration_s + hold_s) / kExchangePeriod_s);
  for (int k = 0; k < n; ++k) {
    const double t = std::min(k * kExchangePeriod_s, test::kLaunchDuration_s);
    plant.Advance(test::LaunchInputs(t, true));
  }
}

TEST(Thermal, StartsAtTheOilTemperature) {
  PlantParams p = DefaultParams();
  p.hydraulics.oil_temperature_C = 90.0;
  const Plant plant(p);
  EXPECT_EQ(plant.outputs().clutch1_temperature_C, 90.0);
  EXPECT_EQ(plant.outputs().clutch2_temperature_C, 90.0);
}

// A pack still hot from earlier launches (clutchN.initial_temperature_rise_K): it starts that
// far above the oil and, with no friction work (clutches open at idle), cools towards the oil
// with C / G = 7 s; the heat the oil carries away is the stored heat it lost.
TEST(Thermal, AHotPackStartsAboveTheOilAndCoolsWithTheTimeConstant) {
  PlantParams p = DefaultParams();
  p.clutch1.initial_temperature_rise_K = 130.0;
  Plant plant(p);
  EXPECT_EQ(plant.outputs().clutch1_temperature_C, 170.0);
  EXPECT_EQ(plant.outputs().clutch2_temperature_C, 40.0);
  for (int k = 0; k < 7000; ++k) plant.Advance(PlantInputs{});  // 7 s = C / G
  const EnergyAccounts e = plant.energy();
  ASSERT_EQ(e.clutch1_friction_J, 0.0);
  const double rise_K = plant.outputs().clutch1_temperature_C - 40.0;
  EXPECT_NEAR(rise_K, 130.0 * std::exp(-1.0), 1e-9 * 130.0);
  EXPECT_NEAR(e.clutch1_cooling_J, 700.0 * (130.0 - rise_K), 1e-9 * 700.0 * 130.0);
  EXPECT_EQ(plant.outputs().clutch2_temperature_C, 40.0);
}

TEST(Thermal, WithoutCoolingTheRiseIsTheFrictionWorkOverTheCapacity) {
  PlantParams p = DefaultParams();
  p.clutch1.cooling_conductance_W_K = 0.0;
  p.clutch2.cooling_conductance_W_K = 0.0;
  Plant plant(p);
  Launch(plant, 0.0);
  const EnergyAccounts e = plant.energy();
  ASSERT_GT(e.clutch1_friction_J, 1000.0);
  ASSERT_GT(e.clutch2_friction_J, 1000.0);
  EXPECT_NEAR(plant.outputs().clutch1_temperature_C - 40.0, e.clutch1_friction_J / 700.0, 1e-9);
  EXPECT_NEAR(plant.outputs().clutch2_temperature_C - 40.0, e.clutch2_friction_J / 700.0, 1e-9);
  std::printf("two-clutch launch: W1 %.0f J -> +%.1f K, W2 %.0f J -> +%.1f K (no cooling)\n",
              e.clutch1_friction_J, plant.outputs().clutch1_temperature_C - 40.0,
              e.clutch2_friction_J, plant.outputs().clutch2_temperature_C - 40.0);
}

TEST(Thermal, WithCoolingSomeHeatHasGoneIntoTheOil) {
  Plant plant(DefaultParams());
  Launch(plant, 0.0);
  const double rise = plant.outputs().clutch1_temperature_C - 40.0;
  EXPECT_GT(rise, 0.0);
  EXPECT_LT(rise, plant.energy().clutch1_friction_J / 700.0);
}

TEST(Thermal, AfterLockUpTheTemperatureFallsByEOverOneTimeConstant) {
  Plant plant(DefaultParams());
  Launch(plant, 0.0);
  const double friction_J = plant.energy().clutch1_friction_J;
  const double rise = plant.outputs().clutch1_temperature_C - 40.0;
  for (int k = 0; k < 7000; ++k) {  // C / G = 700 / 100 = 7 s
    plant.Advance(test::LaunchInputs(test::kLaunchDuration_s, true));
  }
  ASSERT_EQ(plant.energy().clutch1_friction_J, friction_J);  // locked: no more heat
  EXPECT_NEAR(plant.outputs().clutch1_temperature_C - 40.0, rise * std::exp(-1.0), 1e-9 * rise);
}

// Energy balance of each pack over a launch and 10 s of cooling after it (most of the heat has
// left by then, C / G = 7 s): heat stored C (T - T_oil) plus heat carried to the oil equals
// the friction work. The plant's own cooling account closes to rounding (1e-9 relative).
// Independently of it, the cooling heat integrated from the reported temperatures,
// sum G (T_k - T_oil) dt with T_k the tick's end value, must agree within 2e-4: that rectangle
// rule reads T after the tick's cooling, low by (1 - e^-x) / (x e^-x) - 1 = x / 2 = 7.1e-5
// with x = G dt / C = 1 / 7000 (bound: 3x that).
TEST(Thermal, HeatStoredPlusHeatCooledIsTheFrictionWork) {
  PlantParams p = DefaultParams();
  p.hydraulics.oil_temperature_C = 90.0;
  Plant plant(p);
  const double oil = plant.params().hydraulics.oil_temperature_C;
  const double c = p.clutch1.thermal_capacity_J_K, g = p.clutch1.cooling_conductance_W_K;
  ASSERT_EQ(p.clutch2.thermal_capacity_J_K, c);
  ASSERT_EQ(p.clutch2.cooling_conductance_W_K, g);
  double integrated_J[2] = {0.0, 0.0};
  const int n = static_cast<int>((test::kLaunchDuration_s + 10.0) / kExchangePeriod_s);
  for (int k = 0; k < n; ++k) {
    const double t = std::min(k * kExchangePeriod_s, test::kLaunchDuration_s);
    plant.Advance(test::LaunchInputs(t, true));
    integrated_J[0] += g * (plant.outputs().clutch1_temperature_C - oil) * kExchangePeriod_s;
    integrated_J[1] += g * (plant.outputs().clutch2_temperature_C - oil) * kExchangePeriod_s;
  }
  const EnergyAccounts e = plant.energy();
  const double friction_J[2] = {e.clutch1_friction_J, e.clutch2_friction_J};
  const double cooling_J[2] = {e.clutch1_cooling_J, e.clutch2_cooling_J};
  const double stored_J[2] = {c * (plant.outputs().clutch1_temperature_C - oil),
                              c * (plant.outputs().clutch2_temperature_C - oil)};
  for (int k = 0; k < 2; ++k) {
    ASSERT_GT(friction_J[k], 1000.0);
    EXPECT_GT(cooling_J[k], 0.7 * friction_J[k]);  // 10 s > C / G: most has gone to the oil
    EXPECT_NEAR(stored_J[k] + cooling_J[k], friction_J[k], 1e-9 * friction_J[k]);
    EXPECT_NEAR(stored_J[k] + integrated_J[k], friction_J[k], 2e-4 * friction_J[k]);
    std::printf(
        "clutch %d: friction %.3f J = stored %.3f J + cooled %.3f J (balance %.2e J); "
        "cooling integrated from the temperatures %.3f J (%.2e relative)\n",
        k + 1, friction_J[k], stored_J[k], cooling_J[k], stored_J[k] + cooling_J[k] - friction_J[k],
        integrated_J[k], (stored_J[k] + integrated_J[k] - friction_J[k]) / friction_J[k]);
  }
}

}  // namespace
}  // namespace dct::plant
