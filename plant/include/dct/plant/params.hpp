#pragma once
// Every parameter of the plant, SI units. Defaults, units and sources live in ONE table
// (plant/src/param_table.cpp); DefaultParams() and docs/plant-model.md come from it.
// Parameters are plain data, kept apart from the state (Drake style).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace dct::plant {

// Piecewise-linear table y(x), x strictly increasing, clamped at both ends.
struct Curve {
  static constexpr std::size_t kMaxPoints = 8;
  std::array<double, kMaxPoints> x{};
  std::array<double, kMaxPoints> y{};
  std::size_t count = 0;
  double Eval(double at) const;
};

struct EngineParams {
  double idle_speed_rad_s;             // idle governor target
  Curve wot_torque_Nm;                 // x: speed rad/s, y: net torque at wide-open throttle
  double drag_torque_Nm;               // closed-throttle friction + pumping, constant part
  double drag_coefficient_Nm_s_rad;    // closed-throttle drag, speed-proportional part
  double drag_smoothing_rad_s;         // tanh width of the drag sign at standstill
  double fill_throttle_at_zero_speed;  // throttle that fills the cylinders at 0 rad/s
  double fill_speed_rad_s;             // speed at which only full throttle fills them
  double throttle_time_constant_s;     // actuator + manifold lag
  double governor_kp_per_rad_s;        // idle governor proportional gain (throttle per rad/s)
  double governor_ki_per_rad;          // idle governor integral gain (throttle per rad)
  double governor_max_throttle;        // idle governor authority
  // Torque intervention (TCU request): slow air path through the throttle, fast spark path
  double spark_delay_s;                 // spark retard command -> torque, pure delay
  double spark_max_reduction_fraction;  // retard can remove at most this share of T_ind
  bool pulsation_enabled;               // 4-cylinder firing pulsation
  double pulsation_fraction;            // pulsation amplitude / (indicated torque + offset)
  double pulsation_offset_Nm;           // pulsation present even at zero mean torque
  double pulsation_pulses_per_rev;      // 2 for a 4-stroke four-cylinder
  // Variation: the ECU's torque model is off by this fraction. It reports (1 + b) T_mean and
  // meets a torque request T_req with T_req / (1 + b) (docs/plant-model.md section 4).
  double torque_estimate_bias_fraction;
};

struct DrivelineParams {
  // Inertias (kg m^2), Table 1 of the paper unless said otherwise.
  double engine_inertia_kg_m2;
  double flywheel_inertia_kg_m2;
  double drum_inertia_kg_m2;
  double hub1_inertia_kg_m2;
  double hub2_inertia_kg_m2;
  double gear1_inertia_kg_m2;
  double gear2_inertia_kg_m2;
  double final_drive_inertia_kg_m2;
  double differential_inertia_kg_m2;
  double wheel_hub_inertia_kg_m2;  // J8 = J9
  // Stiffnesses (Nm/rad) K1, K2, Kc1, Kc2, K5, K6 = K7, K8 = K9 and their dampers (Nm s/rad).
  double k1_Nm_rad, k2_Nm_rad, kc1_Nm_rad, kc2_Nm_rad, k5_Nm_rad, k6_Nm_rad, k8_Nm_rad;
  double c_k1_Nm_s_rad, c_k2_Nm_s_rad, c_kc1_Nm_s_rad, c_kc2_Nm_s_rad, c_k5_Nm_s_rad, c_k6_Nm_s_rad,
      c_k8_Nm_s_rad;
  double gear1_ratio;  // input shaft 1 speed / output shaft speed (1st gear)
  double gear2_ratio;  // input shaft 2 speed / output shaft speed (2nd gear, pre-selected)
  double final_drive_ratio;
};

struct ClutchParams {
  int friction_surfaces;  // N_s
  double mean_radius_m;   // R_m
  double mu_static;       // stiction limit, >= mu(0)
  Curve mu;               // kinetic mu vs |slip| (x: rad/s)
  double piston_area_m2;
  double return_spring_preload_N;
  double return_spring_rate_N_m;
  double clearance_m;         // piston travel to the kiss point
  double pack_stiffness_N_m;  // plate pack axial stiffness after the kiss point
  // Variation (docs/plant-model.md section 15), applied once by EffectiveParams():
  double friction_scale;             // multiplies the mu curve and mu_static (ageing, lining)
  double mu_slope_delta_s_rad;       // added to the mu-v slope up to the curve's last point
  double vfs_gain;                   // this clutch's solenoid: magnet current = gain i + offset
  double vfs_offset_A;               //   (the solenoid differs from the firmware's table)
  double pressure_sensor_offset_Pa;  // added to this clutch's pressure sensor reading
  // Lumped thermal model (docs/plant-model.md section 16): plates + oil in the pack.
  double thermal_capacity_J_K;        // heat capacity C
  double cooling_conductance_W_K;     // G: cooling oil flow x c_p, towards the oil temperature
  double initial_temperature_rise_K;  // the pack above the oil temperature at Reset
};

struct HydraulicParams {  // one circuit; the plant has two identical ones
  double line_pressure_Pa;
  double line_ripple_Pa;       // pump ripple amplitude on the line pressure
  double line_ripple_per_rev;  // ripple periods per engine revolution
  double oil_density_kg_m3;
  double oil_bulk_modulus_Pa;  // pure oil
  double air_fraction;         // entrained air volume fraction at atmospheric pressure
  double atmospheric_pressure_Pa;
  double polytropic_index;  // air compression index
  double discharge_coefficient;
  double laminar_transition_Pa;  // orifice law turns laminar below this pressure drop
  double control_volume_m3;      // VFS outlet + feed + piston chamber dead volume
  // VFS: driver, magnet, spool
  double driver_time_constant_s;  // commanded current -> coil current
  double max_current_A;           // driver saturation
  double magnet_force_per_A;      // N/A
  double spool_mass_kg;
  double spool_spring_preload_N;
  double spool_spring_rate_N_m;
  double spool_damping_N_s_m;  // incl. the feedback-chamber damping orifice
  double feedback_area_m2;
  double spool_travel_m;       // end stop
  double supply_open_at_m;     // supply land opens beyond this travel
  double exhaust_closed_at_m;  // exhaust land closes at this travel
  double metering_width_m;     // orifice area per metre of opening
  // Damper (spring-loaded piston accumulator on the clutch feed)
  bool damper_enabled;
  double damper_area_m2;
  double damper_preload_Pa;  // pressure at which the damper piston starts to move
  double damper_spring_rate_N_m;
  double damper_travel_m;
  // Pressure sensor
  double sensor_resolution_Pa;
  double sensor_noise_Pa;  // standard deviation, 0 = off
  // Oil temperature and what depends on it (docs/plant-model.md section 15): the values above
  // and the clutches' mu curves hold at kOilReferenceTemperature_C.
  double oil_temperature_C;
  double oil_viscosity_40C_m2_s;   // kinematic, at 40 C
  double oil_viscosity_100C_m2_s;  // kinematic, at 100 C (Walther / ASTM D341 through both)
  double bulk_modulus_temperature_coefficient_per_K;  // relative change of beta per K
  double friction_temperature_coefficient_per_K;      // relative change of mu per K
};

struct VehicleParams {
  double mass_kg;  // so that J10 = J11 = m r^2 / 2 = Table 1's 67.5585
  double tyre_radius_m;
  double rolling_resistance;     // coefficient
  double rolling_smoothing_m_s;  // tanh width of the rolling-resistance sign
  double drag_area_m2;           // C_d * A
  double air_density_kg_m3;
  double gravity_m_s2;
  // Longitudinal tyre slip (docs/plant-model.md section 5): brush model with a relaxation
  // length, one contact per driven wheel. The paper's K8 = K9 is the tyre's carcass stiffness.
  double tyre_inertia_kg_m2;            // rotates with the wheel hub (J8, J9)
  double driven_axle_load_fraction;     // share of the weight on the driven axle at rest
  double tyre_slip_stiffness_per_load;  // C_x / F_z (N per unit slip per N of load)
  double tyre_road_friction;            // peak mu of the brush model
};

// The ESP's hill-hold (hill-start assist, docs/plant-model.md section 17): the brake system
// keeps the torque that holds the car after the driver lifts off on a grade, and releases it as
// the powertrain's reported wheel torque rises, at the latest after max_hold_time_s.
struct HillHoldParams {
  bool enabled;                 // false: the driver's brake alone (the behaviour before it)
  double min_grade;             // rise over run above which it arms
  double grade_margin;          // added to sin(alpha) in the held torque (ESP's grade tolerance)
  double max_hold_time_s;       // hold time limit after the driver's lift-off
  double release_rate_Nm_s;     // release ramp after the time limit
  double standstill_speed_m_s;  // the ESP's standstill: wheel and vehicle speed below this
};

struct SensorParams {
  double speed_noise_rad_s;   // standard deviation on speed sensors, 0 = off
  double speed_offset_rad_s;  // added to every speed sensor reading
  int noise_seed;             // seed of the deterministic noise generator
};

struct NumericsParams {
  int mech_substeps;  // RK4 steps per 1 ms exchange period
  int hyd_substeps;   // hydraulic steps per mechanical step
};

struct PlantParams {
  EngineParams engine;
  DrivelineParams driveline;
  ClutchParams clutch1;
  ClutchParams clutch2;
  HydraulicParams hydraulics;
  VehicleParams vehicle;
  HillHoldParams hill_hold;
  SensorParams sensors;
  NumericsParams numerics;
};

// The documented default vehicle (docs/plant-model.md).
PlantParams DefaultParams();

// The oil temperature at which the table's oil and friction values hold (ISO 3448 grades oils
// by their viscosity at 40 C).
inline constexpr double kOilReferenceTemperature_C = 40.0;

// Kinematic oil viscosity at temp_C (m^2/s): Walther's equation (ASTM D341)
// log10(log10(nu_cSt + 0.7)) = A - B log10(T_K) through the 40 C and 100 C values.
double OilViscosity_m2_s(const HydraulicParams& h, double temp_C);

// The parameters the plant runs with: the variation parameters folded into the ones they
// act on (mu curves and mu_static of each clutch scaled by friction_scale and the oil
// temperature, mu-v slope changed by mu_slope_delta_s_rad; bulk modulus and laminar transition
// at the oil temperature). At the defaults it returns `p` bit for bit.
PlantParams EffectiveParams(const PlantParams& p);

// nullopt when valid; else one message naming the first bad field, e.g.
// "hydraulics.line_pressure_Pa must be > 0 (got -1)".
std::optional<std::string> Validate(const PlantParams& p);

}  // namespace dct::plant
