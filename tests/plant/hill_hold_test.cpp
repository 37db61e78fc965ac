// The ESP's hill-hold (docs/plant-model.md section 17): it keeps the torque that holds the car
// after the driver lifts off on a grade, releases it as the reported wheel torque rises, and at
// the latest after its time limit at its release rate; off, the driver's brake alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dct/plant/plant.hpp"
#include "launch_profile.hpp"

namespace dct::plant {
namespace {

constexpr double kGrade = 0.10;

PlantParams WithHillHold(bool enabled) {
  PlantParams p = DefaultParams();
  p.hill_hold.enabled = enabled;
  return p;
}

// The held torque of section 17: m g r (sin(alpha) + margin).
double HeldTorque_Nm(const PlantParams& p, double grade) {
  const double s = grade / std::sqrt(1.0 + grade * grade);
  return p.vehicle.mass_kg * p.vehicle.gravity_m_s2 * p.vehicle.tyre_radius_m *
         (s + p.hill_hold.grade_margin);
}

// The driver releases the brake over 0.3..0.4 s as in sil/scenarios, no clutch torque.
PlantInputs Released(double t) {
  PlantInputs in;
  in.road_grade = kGrade;
  in.brake_torque_Nm = test::Ramp(t, 0.3, 0.4, 1500.0, 0.0);
  in.reported_clutch_torque_valid = true;
  return in;
}

TEST(HillHold, KeepsTheCarAtRestAfterTheDriverLiftsOff) {
  for (const bool enabled : {true, false}) {
    const PlantParams params = WithHillHold(enabled);
    Plant plant(params);
    double peak_accel = 0.0, min_speed = 0.0, hold = 0.0;
    for (int n = 0; n < 2000; ++n) {  // 2 s: the driver is off the brake from 0.4 s
      const PlantOutputs& o = plant.Advance(Released(n * kExchangePeriod_s));
      peak_accel = std::max(peak_accel, std::abs(o.vehicle_accel_m_s2));
      min_speed = std::min(min_speed, o.vehicle_speed_m_s);
      hold = o.hill_hold_torque_Nm;
    }
    std::printf("hill-hold %s: peak |accel| %.3g m/s^2, min speed %.3g m/s, hold %.1f Nm\n",
                enabled ? "on" : "off", peak_accel, min_speed, hold);
    if (enabled) {
      EXPECT_LT(peak_accel, 1e-3);  // no spring-back: the brake never lets go
      EXPECT_GT(min_speed, -1e-6);
      EXPECT_NEAR(hold, HeldTorque_Nm(params, kGrade), 1e-9);
    } else {
      EXPECT_GT(peak_accel, 0.5);  // the wheels spring back and the car rolls
      EXPECT_LT(min_speed, -0.5);
      EXPECT_EQ(hold, 0.0);
    }
    EXPECT_LT(std::abs(plant.energy().Residual_J()), 1e-3);
  }
}

TEST(HillHold, ReleasesAsTheReportedWheelTorqueRises) {
  const PlantParams params = WithHillHold(true);
  Plant plant(params);
  const double held = HeldTorque_Nm(params, kGrade);
  const double to_wheel = params.driveline.final_drive_ratio * params.driveline.gear1_ratio;
  bool released = false;
  for (int n = 0; n < 1500; ++n) {
    const double t = n * kExchangePeriod_s;
    PlantInputs in = Released(t);
    in.reported_clutch1_torque_Nm = test::Ramp(t, 0.5, 1.0, 0.0, 50.0);  // 100 Nm/s
    const PlantOutputs& o = plant.Advance(in);
    if (t >= 0.4) {
      const double expected = std::max(0.0, held - to_wheel * in.reported_clutch1_torque_Nm);
      EXPECT_NEAR(o.hill_hold_torque_Nm, expected, 1e-9) << "t " << t;
    }
    if (t > 0.4 && o.hill_hold_torque_Nm == 0.0) released = true;
    if (released) {
      EXPECT_EQ(o.hill_hold_torque_Nm, 0.0) << "t " << t;  // never holds again
    }
  }
  EXPECT_TRUE(released);
}

TEST(HillHold, ReleasesAfterTheTimeLimitAtItsRate) {
  const PlantParams params = WithHillHold(true);
  Plant plant(params);
  const double held = HeldTorque_Nm(params, kGrade);
  double lift_off_s = -1.0, at_100ms = -1.0, zero_s = -1.0, min_speed = 0.0;
  for (int n = 0; n < 4000; ++n) {
    const double t = n * kExchangePeriod_s;
    PlantInputs in = Released(t);
    in.reported_clutch_torque_valid = false;  // no torque report: hold to the limit
    const PlantOutputs& o = plant.Advance(in);
    if (lift_off_s < 0.0 && o.hill_hold_torque_Nm > 0.0) lift_off_s = t;
    const double since = t - lift_off_s;
    if (lift_off_s >= 0.0 && since < params.hill_hold.max_hold_time_s - 1e-9) {
      EXPECT_NEAR(o.hill_hold_torque_Nm, held, 1e-9) << "t " << t;
    }
    if (at_100ms < 0.0 && since >= params.hill_hold.max_hold_time_s + 0.1 - 1e-9) {
      at_100ms = o.hill_hold_torque_Nm;
    }
    if (lift_off_s >= 0.0 && zero_s < 0.0 && o.hill_hold_torque_Nm == 0.0) zero_s = t;
    min_speed = std::min(min_speed, o.vehicle_speed_m_s);
  }
  ASSERT_GT(lift_off_s, 0.3);
  // 0.1 s into the ramp: 100 Nm released (one tick either way: 1 Nm).
  EXPECT_NEAR(at_100ms, held - params.hill_hold.release_rate_Nm_s * 0.1, 1.5);
  EXPECT_NEAR(zero_s - lift_off_s,
              params.hill_hold.max_hold_time_s + held / params.hill_hold.release_rate_Nm_s, 0.003);
  EXPECT_LT(min_speed, -0.1);  // then nothing holds the car
}

TEST(HillHold, NotBelowItsMinimumGradeNorWhenTheCarMoves) {
  const PlantParams params = WithHillHold(true);
  {
    Plant plant(params);
    for (int n = 0; n < 1000; ++n) {
      PlantInputs in = Released(n * kExchangePeriod_s);
      in.road_grade = 0.5 * params.hill_hold.min_grade;
      EXPECT_EQ(plant.Advance(in).hill_hold_torque_Nm, 0.0);
    }
  }
  {
    // Braking while rolling back (the brake never held the car at rest): no hold.
    Plant plant(params);
    PlantInputs in;
    in.road_grade = kGrade;
    for (int n = 0; n < 500; ++n) plant.Advance(in);  // rolls back, unbraked
    for (int n = 0; n < 500; ++n) {
      in.brake_torque_Nm = test::Ramp(n * kExchangePeriod_s, 0.0, 0.1, 0.0, 300.0);
      EXPECT_EQ(plant.Advance(in).hill_hold_torque_Nm, 0.0);
    }
  }
}

// Open-loop launch on 10 % with the plant's own clutch torque (one tick old) as the report. Its
// fill pulse (clutch 1 0 -> 25 -> 15 Nm within 50 ms) rings the shafts, and an ESP releasing
// by the static torque lets a little of that through backwards; the driver's brake alone lets
// the car roll back over five times as far.
TEST(HillHold, OpenLoopLaunchRollsBackFarLess) {
  double min_speed[2] = {0.0, 0.0};
  for (const bool enabled : {true, false}) {
    Plant plant(WithHillHold(enabled));
    double& v_min = min_speed[enabled ? 0 : 1];
    for (int n = 0; n < 3000; ++n) {
      PlantInputs in = test::LaunchInputs(n * kExchangePeriod_s);
      in.road_grade = kGrade;
      in.reported_clutch_torque_valid = true;
      in.reported_clutch1_torque_Nm = std::max(0.0, plant.outputs().clutch1_torque_Nm);
      v_min = std::min(v_min, plant.Advance(in).vehicle_speed_m_s);
    }
    std::printf("hill-hold %s: min speed %.4f m/s\n", enabled ? "on" : "off", v_min);
    EXPECT_LT(std::abs(plant.energy().Residual_J()), 0.05);
  }
  EXPECT_LT(min_speed[1], -0.1);
  EXPECT_GT(min_speed[0], 0.2 * min_speed[1]);
}

}  // namespace
}  // namespace dct::plant
