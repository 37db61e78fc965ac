// The single table of plant parameters: value, unit, range and source, one line each.
#include "dct/plant/param_table.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace dct::plant {
namespace {

constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;  // rad/s per rpm
constexpr double kHalfVehicleInertia_kg_m2 = 67.5585;         // [paper] Table 1
constexpr double kTyreRadius_m = 0.312;                       // [src: Simscape-Dual-Clutch]

// 2 L class naturally aspirated petrol engine, net torque at wide-open throttle [typical]:
// 200 Nm plateau at 3000-4000 rpm, 104 kW at 5500 rpm, fuel cut at 6500 rpm.
const Curve kWotTorque{
    {0.0, 500 * kRpm, 1000 * kRpm, 2000 * kRpm, 3000 * kRpm, 4000 * kRpm, 5500 * kRpm, 6500 * kRpm},
    {0.0, 100.0, 150.0, 185.0, 200.0, 200.0, 180.0, 0.0},
    8};
// Wet-clutch kinetic friction with the positive mu-v slope that keeps engagement stable
// [typical: wet mu 0.10-0.15; src: ASME IMECE 2015 positive slope needed for stability].
const Curve kMuPositive{{0.0, 10.0, 50.0, 200.0}, {0.120, 0.124, 0.130, 0.140}, 4};

#define DCT_FIELD(path) [](PlantParams& p) -> void* { return &p.path; }
#define REAL(path, v, unit, lo, lo_ex, hi, src)                                    \
  ParamInfo {                                                                      \
#path, ParamKind::kReal, v, nullptr, unit, lo, lo_ex, hi, src, DCT_FIELD(path) \
  }
#define INT(path, v, unit, lo, hi, src)                                           \
  ParamInfo {                                                                     \
#path, ParamKind::kInt, v, nullptr, unit, lo, false, hi, src, DCT_FIELD(path) \
  }
#define BOOL(path, v, src)                                                      \
  ParamInfo {                                                                   \
#path, ParamKind::kBool, v, nullptr, "-", 0, false, 1, src, DCT_FIELD(path) \
  }
#define CURVE(path, c, unit, lo, lo_ex, hi, src)                               \
  ParamInfo {                                                                  \
#path, ParamKind::kCurve, 0, &c, unit, lo, lo_ex, hi, src, DCT_FIELD(path) \
  }
#define POS true    // value must be > min
#define NNEG false  // value must be >= min

#define CLUTCH(n, radius, src_radius)                                                           \
  INT(clutch##n.friction_surfaces, 8, "-", 1, 32, "[typical] 8-12 surfaces in a wet DCT"),      \
      REAL(clutch##n.mean_radius_m, radius, "m", 0, POS, 0.5, src_radius),                      \
      REAL(clutch##n.mu_static, 0.130, "-", 0, POS, 1,                                          \
           "assumed, because stiction just above mu(0) keeps lock-up chatter-free"),            \
      CURVE(clutch##n.mu, kMuPositive, "- vs rad/s", 0, POS, 1,                                 \
            "[typical] wet mu 0.10-0.15, positive slope [src: ASME IMECE 2015]"),               \
      REAL(clutch##n.piston_area_m2, 3.0e-3, "m^2", 0, POS, 0.1,                                \
           "assumed, because 5.4 kN clamp at 2 MPa gives about 2.5x engine torque"),            \
      REAL(clutch##n.return_spring_preload_N, 450.0, "N", 0, NNEG, 1e5,                         \
           "[typical] return spring about 1.5 bar equivalent"),                                 \
      REAL(clutch##n.return_spring_rate_N_m, 1.0e5, "N/m", 0, NNEG, 1e9,                        \
           "assumed, because 150 N over the clearance (0.5 bar) is a typical wave spring"),     \
      REAL(clutch##n.clearance_m, 1.5e-3, "m", 0, NNEG, 0.01, "[typical] 1-2 mm clearance"),    \
      REAL(clutch##n.pack_stiffness_N_m, 5.0e6, "N/m", 0, POS, 1e10,                            \
           "assumed, because a wet pack compresses about 1 mm at full clamp"),                  \
      REAL(clutch##n.friction_scale, 1.0, "-", 0, POS, 2,                                       \
           "variation, nominal 1; assumed range, because lining ageing and temperature move "   \
           "wet mu by tens of percent"),                                                        \
      REAL(clutch##n.mu_slope_delta_s_rad, 0.0, "s/rad", -1e-3, NNEG, 1e-3,                     \
           "variation, nominal 0; the default slope is 1e-4 s/rad, -2e-4 makes it negative "    \
           "(judder-prone)"),                                                                   \
      REAL(clutch##n.vfs_gain, 1.0, "-", 0.5, NNEG, 1.5,                                        \
           "variation, nominal 1: solenoid force per A relative to the table's"),               \
      REAL(clutch##n.vfs_offset_A, 0.0, "A", -0.2, NNEG, 0.2,                                   \
           "variation, nominal 0: solenoid current offset (0.01 A is about 22 kPa)"),           \
      REAL(clutch##n.pressure_sensor_offset_Pa, 0.0, "Pa", -1e5, NNEG, 1e5,                     \
           "variation, nominal 0: pressure sensor offset"),                                     \
      REAL(clutch##n.thermal_capacity_J_K, 700.0, "J/K", 0, POS, 1e5,                           \
           "assumed, because about 1.5 kg of steel plates (460 J/(kg K)) plus the oil in the "  \
           "pack"),                                                                             \
      REAL(clutch##n.cooling_conductance_W_K, 100.0, "W/K", 0, NNEG, 1e4,                       \
           "assumed, because about 3.5 L/min of cooling oil (850 kg/m^3, 2000 J/(kg K)) "       \
           "leaves at the pack's temperature"),                                                 \
      REAL(clutch##n.initial_temperature_rise_K, 0.0, "K", 0, NNEG, 200,                        \
           "variation, nominal 0: the pack above the oil at the start (still hot from earlier " \
           "launches); range assumed, because with the oil at most 150 C it stays inside "      \
           "PT_CLUTCH_THERMAL's 369.5 C")

const ParamInfo kTable[] = {
    // Engine
    REAL(engine.idle_speed_rad_s, 800 * kRpm, "rad/s", 0, POS, 300,
         "[src: Simscape-Dual-Clutch] idle 800 rpm"),
    CURVE(engine.wot_torque_Nm, kWotTorque, "Nm vs rad/s", 0, NNEG, 1000,
          "[typical] 2 L class: 200 Nm, 104 kW"),
    REAL(engine.drag_torque_Nm, 12.0, "Nm", 0, NNEG, 200,
         "[typical] friction mean effective pressure about 0.75 bar for 2 L"),
    REAL(engine.drag_coefficient_Nm_s_rad, 0.02, "Nm s/rad", 0, NNEG, 10,
         "[typical] drag rising to about 25 Nm at 6500 rpm"),
    REAL(engine.drag_smoothing_rad_s, 1.0, "rad/s", 0, POS, 100,
         "assumed, because drag must vanish smoothly at standstill"),
    REAL(engine.fill_throttle_at_zero_speed, 0.2, "-", 0, POS, 1,
         "assumed, because small throttle already fills the cylinders at low speed"),
    REAL(engine.fill_speed_rad_s, 6500 * kRpm, "rad/s", 0, POS, 2000,
         "assumed, because only full throttle fills them at the fuel cut speed"),
    REAL(engine.throttle_time_constant_s, 0.05, "s", 0, POS, 10,
         "assumed, because throttle body plus manifold filling lag about 50 ms"),
    REAL(engine.governor_kp_per_rad_s, 0.02, "1/(rad/s)", 0, NNEG, 10,
         "assumed, because it gives an idle loop with about 0.8 damping ratio"),
    REAL(engine.governor_ki_per_rad, 0.1, "1/rad", 0, NNEG, 100,
         "assumed, because it gives an idle loop at about 1.2 Hz"),
    REAL(engine.governor_max_throttle, 0.25, "-", 0, NNEG, 1,
         "assumed, because an idle air valve has limited authority"),
    REAL(engine.spark_delay_s, 0.01, "s", 0, NNEG, 0.05,
         "assumed, because a retard takes effect at the next firing: 10 ms apart at 3000 rpm"),
    REAL(engine.spark_max_reduction_fraction, 0.4, "-", 0, NNEG, 1,
         "assumed, because retard beyond about 40 % of the torque makes combustion unstable "
         "and overheats the exhaust"),
    BOOL(engine.pulsation_enabled, 0, "assumed off by default so tests see mean torque"),
    REAL(engine.pulsation_fraction, 0.5, "-", 0, NNEG, 5,
         "assumed, because 2nd-order gas torque is of the order of the mean torque"),
    REAL(engine.pulsation_offset_Nm, 20.0, "Nm", 0, NNEG, 1000,
         "assumed, because compression pulses remain at zero mean torque"),
    REAL(engine.pulsation_pulses_per_rev, 2.0, "1/rev", 0, POS, 12,
         "[paper] 4 cylinders, 4-stroke: 2 firings per revolution"),
    REAL(engine.torque_estimate_bias_fraction, 0.0, "-", -0.5, NNEG, 0.5,
         "variation, nominal 0: the ECU's torque model is off by this fraction"),
    // Driveline
    REAL(driveline.engine_inertia_kg_m2, 0.4, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.flywheel_inertia_kg_m2, 0.2, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.drum_inertia_kg_m2, 0.2, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.hub1_inertia_kg_m2, 0.0072, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.hub2_inertia_kg_m2, 0.0072, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.gear1_inertia_kg_m2, 0.0006, "kg m^2", 0, NNEG, 100, "[paper] Table 1"),
    REAL(driveline.gear2_inertia_kg_m2, 0.0013, "kg m^2", 0, NNEG, 100, "[paper] Table 1"),
    REAL(driveline.final_drive_inertia_kg_m2, 0.16, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.differential_inertia_kg_m2, 0.16, "kg m^2", 0, POS, 100, "[paper] Table 1"),
    REAL(driveline.wheel_hub_inertia_kg_m2, 0.25, "kg m^2", 0, POS, 100,
         "assumed, because rim, hub, brake disc and half a half-shaft are about 0.25"),
    REAL(driveline.k1_Nm_rad, 9500, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 K1"),
    REAL(driveline.k2_Nm_rad, 20000, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 K2"),
    REAL(driveline.kc1_Nm_rad, 21000, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 Kc1"),
    REAL(driveline.kc2_Nm_rad, 87000, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 Kc2"),
    REAL(driveline.k5_Nm_rad, 165000, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 K5"),
    REAL(driveline.k6_Nm_rad, 165000, "Nm/rad", 0, POS, 1e8, "[paper] Table 1 K6 = K7"),
    REAL(driveline.k8_Nm_rad, 20000, "Nm/rad", 0, POS, 1e8,
         "[paper] Table 1 K8 = K9: tyre carcass, C_x r^2 / sigma"),
    REAL(driveline.c_k1_Nm_s_rad, 1.0, "Nm s/rad", 0, NNEG, 1e4,
         "assumed, because crank/flywheel coupling is lightly damped (zeta about 0.02)"),
    REAL(driveline.c_k2_Nm_s_rad, 5.0, "Nm s/rad", 0, NNEG, 1e4,
         "assumed: paper C1, input torsion damper"),
    REAL(driveline.c_kc1_Nm_s_rad, 0.5, "Nm s/rad", 0, NNEG, 1e4,
         "assumed, because a steel shaft has about 1 % structural damping"),
    REAL(driveline.c_kc2_Nm_s_rad, 0.5, "Nm s/rad", 0, NNEG, 1e4,
         "assumed, because a steel shaft has about 1 % structural damping"),
    REAL(driveline.c_k5_Nm_s_rad, 10.0, "Nm s/rad", 0, NNEG, 1e4,
         "assumed: paper C2, final drive mesh and bearings"),
    REAL(driveline.c_k6_Nm_s_rad, 10.0, "Nm s/rad", 0, NNEG, 1e4,
         "assumed, because CV joints add some damping"),
    REAL(driveline.c_k8_Nm_s_rad, 30.0, "Nm s/rad", 0, NNEG, 1e4,
         "assumed: paper C3 = C4, tyre carcass damping"),
    REAL(driveline.gear1_ratio, 3.78, "-", 0, POS, 20, "[src: Simscape-Dual-Clutch] 1st"),
    REAL(driveline.gear2_ratio, 2.18, "-", 0, POS, 20, "[src: Simscape-Dual-Clutch] 2nd"),
    REAL(driveline.final_drive_ratio, 3.7, "-", 0, POS, 20,
         "[src: Simscape-Dual-Clutch] final drive"),
    // Clutches (clutch 1 odd gears, outer and larger; clutch 2 even gears)
    CLUTCH(1, 0.090, "[typical] mean radius 0.07-0.10 m, outer clutch"),
    CLUTCH(2, 0.075, "[typical] mean radius 0.07-0.10 m, inner clutch"),
    // Hydraulics (one circuit, used twice)
    REAL(hydraulics.line_pressure_Pa, 2.0e6, "Pa", 0, POS, 4.0e6, "[typical] 15-20 bar"),
    REAL(hydraulics.line_ripple_Pa, 2.0e4, "Pa", 0, NNEG, 1e6,
         "assumed, because a vane pump leaves about 1 % ripple"),
    REAL(hydraulics.line_ripple_per_rev, 10.0, "1/rev", 0, NNEG, 100,
         "assumed: 10-vane pump driven at engine speed"),
    REAL(hydraulics.oil_density_kg_m3, 850, "kg/m^3", 0, POS, 2000,
         "[src: Wolfram Hydraulic.Media.Oil]"),
    REAL(hydraulics.oil_bulk_modulus_Pa, 1.4e9, "Pa", 0, POS, 1e11,
         "[src: Wolfram Hydraulic.Media.Oil]"),
    REAL(hydraulics.air_fraction, 0.005, "-", 0, NNEG, 0.5,
         "assumed, because 0.5 % entrained air is common in transmission oil"),
    REAL(hydraulics.atmospheric_pressure_Pa, 101325, "Pa", 0, POS, 2e5, "standard atmosphere"),
    REAL(hydraulics.polytropic_index, 1.4, "-", 1, NNEG, 2,
         "assumed, because air bubbles compress fast (adiabatic)"),
    REAL(hydraulics.discharge_coefficient, 0.62, "-", 0, POS, 1,
         "[src: Wolfram Hydraulic library valve defaults]"),
    REAL(hydraulics.laminar_transition_Pa, 2000, "Pa", 0, POS, 1e6,
         "[derived] Re_cr 12, nu 4.6e-5 m^2/s, 0.5 mm hydraulic diameter"),
    REAL(hydraulics.control_volume_m3, 2.5e-5, "m^3", 0, POS, 1e-2,
         "assumed: VFS outlet, feed gallery and piston dead volume"),
    REAL(hydraulics.driver_time_constant_s, 3.0e-3, "s", 0, POS, 1,
         "assumed, because a PWM current loop settles in about 10 ms"),
    REAL(hydraulics.max_current_A, 1.5, "A", 0, POS, 3.27, "assumed driver saturation"),
    REAL(hydraulics.magnet_force_per_A, 12.0, "N/A", 0, POS, 1000,
         "assumed, because 0..1 A must span 0..line pressure"),
    REAL(hydraulics.spool_mass_kg, 0.012, "kg", 0, POS, 10, "assumed spool plus armature"),
    REAL(hydraulics.spool_spring_preload_N, 0.2, "N", 0, NNEG, 1000,
         "assumed, because it keeps the spool on its stop at zero current (normally low)"),
    REAL(hydraulics.spool_spring_rate_N_m, 3000, "N/m", 0, NNEG, 1e7,
         "[src: Wolfram valve default] about 80 Hz with the spool mass"),
    REAL(hydraulics.spool_damping_N_s_m, 10.0, "N s/m", 0, NNEG, 1e5,
         "assumed, because it gives a well-damped regulator (step overshoot 1.7 %)"),
    REAL(hydraulics.feedback_area_m2, 5.2e-6, "m^2", 0, POS, 1e-2,
         "assumed, because 2.6 mm feedback land puts line pressure at about 1 A"),
    REAL(hydraulics.spool_travel_m, 1.0e-3, "m", 0, POS, 0.05, "assumed spool stroke"),
    REAL(hydraulics.supply_open_at_m, 0.40e-3, "m", 0, NNEG, 0.05, "assumed land geometry"),
    REAL(hydraulics.exhaust_closed_at_m, 0.60e-3, "m", 0, NNEG, 0.05,
         "assumed, because 0.2 mm underlap gives a stable regulator"),
    REAL(hydraulics.metering_width_m, 5.0e-3, "m", 0, POS, 1,
         "assumed, because it gives about 1 L/min quiescent leakage"),
    BOOL(hydraulics.damper_enabled, 1, "[paper] damper on each clutch feed"),
    REAL(hydraulics.damper_area_m2, 2.0e-4, "m^2", 0, POS, 0.1, "assumed 16 mm piston"),
    REAL(hydraulics.damper_preload_Pa, 3.0e5, "Pa", 0, NNEG, 1e7,
         "assumed, because the damper should act above the kiss pressure"),
    REAL(hydraulics.damper_spring_rate_N_m, 4.0e4, "N/m", 0, POS, 1e9,
         "assumed, because full stroke at 1.3 MPa covers the slip range"),
    REAL(hydraulics.damper_travel_m, 5.0e-3, "m", 0, NNEG, 0.1, "assumed damper stroke"),
    REAL(hydraulics.sensor_resolution_Pa, 1000, "Pa", 0, NNEG, 1e5,
         "assumed, because the CAN signal has 1 kPa resolution"),
    REAL(hydraulics.sensor_noise_Pa, 0, "Pa", 0, NNEG, 1e6, "off by default"),
    REAL(hydraulics.oil_temperature_C, kOilReferenceTemperature_C, "C", -40, NNEG, 150,
         "variation, nominal 40 C: the temperature at which the oil and friction values "
         "above hold (assumed, because the source gives no temperature)"),
    REAL(hydraulics.oil_viscosity_40C_m2_s, 4.6e-5, "m^2/s", 0, POS, 1e-2,
         "[src: Wolfram Hydraulic.Media.Oil] 4.6e-5, taken as its 40 C value"),
    REAL(hydraulics.oil_viscosity_100C_m2_s, 7.5e-6, "m^2/s", 0, POS, 1e-2,
         "assumed, because an ISO VG 46 oil of viscosity index about 130 has about 7.5 cSt "
         "at 100 C"),
    REAL(hydraulics.bulk_modulus_temperature_coefficient_per_K, -0.004, "1/K", -0.006, NNEG, 0,
         "assumed, because mineral oil's bulk modulus falls by roughly 0.3-0.5 % per K"),
    REAL(hydraulics.friction_temperature_coefficient_per_K, -0.001, "1/K", -0.003, NNEG, 0.003,
         "assumed, because wet-clutch mu falls by a few percent from 40 to 110 C"),
    // Vehicle
    REAL(vehicle.mass_kg, 2.0 * kHalfVehicleInertia_kg_m2 / (kTyreRadius_m * kTyreRadius_m), "kg",
         0, POS, 1e5, "[derived] m r^2 / 2 = Table 1's 67.5585 kg m^2 with r = 0.312 m"),
    REAL(vehicle.tyre_radius_m, kTyreRadius_m, "m", 0, POS, 2, "[src: Simscape-Dual-Clutch]"),
    REAL(vehicle.rolling_resistance, 0.012, "-", 0, NNEG, 1, "[typical] passenger car tyre"),
    REAL(vehicle.rolling_smoothing_m_s, 0.05, "m/s", 0, POS, 10,
         "assumed, because rolling resistance must vanish smoothly at standstill"),
    REAL(vehicle.drag_area_m2, 0.66, "m^2", 0, NNEG, 20, "[typical] C_d 0.30 x 2.2 m^2"),
    REAL(vehicle.air_density_kg_m3, 1.225, "kg/m^3", 0, NNEG, 10, "standard atmosphere"),
    REAL(vehicle.gravity_m_s2, 9.80665, "m/s^2", 0, NNEG, 100, "standard gravity"),
    REAL(vehicle.tyre_inertia_kg_m2, 0.5, "kg m^2", 0, NNEG, 100,
         "[src: Simscape-Dual-Clutch] tyre inertia"),
    REAL(vehicle.driven_axle_load_fraction, 0.6, "-", 0, POS, 1,
         "assumed, because a front-engine front-drive car carries about 60 % on the front axle"),
    REAL(vehicle.tyre_slip_stiffness_per_load, 20.0, "1/slip", 0, POS, 200,
         "assumed, because passenger-car tyres have a slip stiffness of the order of 20 F_z "
         "(Pacejka, Tire and Vehicle Dynamics)"),
    REAL(vehicle.tyre_road_friction, 1.0, "-", 0, POS, 2, "[typical] dry asphalt peak mu"),
    // ESP hill-hold (docs/plant-model.md section 17)
    BOOL(hill_hold.enabled, 0,
         "off: the driver's brake alone, as before the model (section 17 says when to turn it "
         "on: most cars with a DCT and ESP have hill-start assist)"),
    REAL(hill_hold.min_grade, 0.02, "-", 0, NNEG, 0.6,
         "[src: Fiat owner's manual] the hill holder arms above a 2 % gradient"),
    REAL(hill_hold.grade_margin, 0.02, "-", 0, NNEG, 0.2,
         "assumed, because the held torque must cover the ESP's grade estimate (longitudinal "
         "accelerometer at rest) and the lag of the reported torque behind the clutch's"),
    REAL(hill_hold.max_hold_time_s, 2.0, "s", 0, POS, 10,
         "[src: Fiat owner's manual; Ford Edge workshop manual] holds for at most 2 s"),
    REAL(hill_hold.release_rate_Nm_s, 1000.0, "Nm/s", 0, POS, 1e6,
         "assumed, because the manuals say only 'gradually released' after the time limit: "
         "about 0.5 s from the torque that holds a car on 10 %"),
    REAL(hill_hold.standstill_speed_m_s, 0.05, "m/s", 0, POS, 1,
         "assumed, because wheel-speed sensors resolve a car at rest to a few cm/s"),
    // Sensors and numerics
    REAL(sensors.speed_noise_rad_s, 0, "rad/s", 0, NNEG, 100, "off by default"),
    REAL(sensors.speed_offset_rad_s, 0, "rad/s", -10, NNEG, 10,
         "variation, nominal 0: added to every speed sensor"),
    INT(sensors.noise_seed, 1, "-", 0, 2147483647.0, "any seed; noise is deterministic"),
    INT(numerics.mech_substeps, 5, "1/ms", 1, 1000,
        "converged: halving the step changes launch metrics < 0.5 %"),
    INT(numerics.hyd_substeps, 2, "-", 1, 1000,
        "hydraulic steps per mechanical step (100 us); converged to 0.03 %"),
};

}  // namespace

std::span<const ParamInfo> ParameterTable() {
  return kTable;
}

std::string ParameterTableMarkdown() {
  std::string out = "| name | default | unit | allowed | source |\n|---|---|---|---|---|\n";
  char buf[512];
  for (const ParamInfo& info : kTable) {
    std::string value;
    if (info.kind == ParamKind::kCurve) {
      for (std::size_t i = 0; i < info.curve->count; ++i) {
        std::snprintf(buf, sizeof buf, "%s(%.4g, %.4g)", i ? " " : "", info.curve->x[i],
                      info.curve->y[i]);
        value += buf;
      }
    } else {
      std::snprintf(buf, sizeof buf, "%.6g", info.value);
      value = buf;
    }
    std::snprintf(buf, sizeof buf, "%s %g .. %g", info.min_exclusive ? ">" : ">=", info.min,
                  info.max);
    out += "| `" + std::string(info.name) + "` | " + value + " | " + info.unit + " | " + buf +
           " | " + info.source + " |\n";
  }
  return out;
}

}  // namespace dct::plant
