// The plant: structure, exchange period, outputs. Mechanics in mechanics.cpp.
#include "dct/plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/LU>

#include "engine.hpp"
#include "noise.hpp"
#include "tyre.hpp"

namespace dct::plant {
namespace {

constexpr double kMaxCurrentInput_A = 3.27;        // CAN range of the current command
constexpr double kMaxBrakeTorque_Nm = 2.0e4;       // beyond any service brake
constexpr double kMaxGrade = 0.6;                  // 60 % is beyond any road
constexpr double kMaxPressureSignal_Pa = 4.095e6;  // CAN range of the pressure signals
constexpr double kMinTorqueRequest_Nm = -500.0;    // CAN range of TorqueRequest
constexpr double kMaxTorqueRequest_Nm = 1500.0;
constexpr double kMaxReportedClutchTorque_Nm = 1100.0;  // beyond TCU_STATUS's 1023.5 Nm

double Clamp(double v, double lo, double hi, bool& clamped) {
  if (!std::isfinite(v)) {
    clamped = true;
    return lo > 0.0 ? lo : (hi < 0.0 ? hi : 0.0);
  }
  if (v < lo || v > hi) clamped = true;
  return std::clamp(v, lo, hi);
}

}  // namespace

Plant::Plant(const PlantParams& params) : p_(EffectiveParams(params)), given_(params) {
  if (auto e = Validate(params)) {
    std::fprintf(stderr, "dct::plant::Plant: invalid parameters: %s\n", e->c_str());
    std::abort();
  }
  BuildStructure();
  Reset();
}

Result<Plant> Plant::Create(const PlantParams& params) {
  if (auto e = Validate(params)) return Result<Plant>::Error(*e);
  return Plant(params);
}

void Plant::BuildStructure() {
  const DrivelineParams& d = p_.driveline;
  const double i1 = d.gear1_ratio, i2 = d.gear2_ratio;
  inertia_[kEngine] = d.engine_inertia_kg_m2;
  inertia_[kFlywheel] = d.flywheel_inertia_kg_m2;
  inertia_[kDrum] = d.drum_inertia_kg_m2;
  inertia_[kHub1] = d.hub1_inertia_kg_m2;
  inertia_[kHub2] = d.hub2_inertia_kg_m2;
  // Gears mesh rigidly with the output shaft: their inertia reflected by ratio squared.
  inertia_[kOutput] = d.final_drive_inertia_kg_m2 + i1 * i1 * d.gear1_inertia_kg_m2 +
                      i2 * i2 * d.gear2_inertia_kg_m2;
  inertia_[kDifferential] = d.differential_inertia_kg_m2;
  // The tyre rotates with the hub; its carcass compliance is the contact deflection state.
  const VehicleParams& v = p_.vehicle;
  inertia_[kWheelHubLeft] = inertia_[kWheelHubRight] =
      d.wheel_hub_inertia_kg_m2 + v.tyre_inertia_kg_m2;
  const double r = v.tyre_radius_m;
  inertia_[kVehicle] = v.mass_kg * r * r;
  inv_inertia_ = inertia_.cwiseInverse();

  // Twist of spring n: gi * q[i] - gj * q[j].
  const double fd = 1.0 / d.final_drive_ratio;
  springs_ = {{
      {kEngine, 1.0, kFlywheel, 1.0, d.k1_Nm_rad, d.c_k1_Nm_s_rad},
      {kFlywheel, 1.0, kDrum, 1.0, d.k2_Nm_rad, d.c_k2_Nm_s_rad},
      {kHub1, 1.0, kOutput, i1, d.kc1_Nm_rad, d.c_kc1_Nm_s_rad},
      {kHub2, 1.0, kOutput, i2, d.kc2_Nm_rad, d.c_kc2_Nm_s_rad},
      {kOutput, fd, kDifferential, 1.0, d.k5_Nm_rad, d.c_k5_Nm_s_rad},
      {kDifferential, 1.0, kWheelHubLeft, 1.0, d.k6_Nm_rad, d.c_k6_Nm_s_rad},
      {kDifferential, 1.0, kWheelHubRight, 1.0, d.k6_Nm_rad, d.c_k6_Nm_s_rad},
  }};
  // Driven tyres: static load without load transfer, C_x proportional to it, and the
  // relaxation length that makes the carcass stiffness at zero force the paper's K8.
  const double fz = 0.5 * v.driven_axle_load_fraction * v.mass_kg * v.gravity_m_s2;
  tyre_.peak_force_N = v.tyre_road_friction * fz;
  tyre_.slip_stiffness_N = v.tyre_slip_stiffness_per_load * fz;
  tyre_.theta = tyre_.slip_stiffness_N / (3.0 * tyre_.peak_force_N);
  tyre_.relaxation_m = tyre_.slip_stiffness_N * r * r / d.k8_Nm_rad;
  tyre_.carcass_damping_N_s_m = d.c_k8_Nm_s_rad / (r * r);

  // Contact directions: slip = g^T w.
  g_.setZero();
  g_(kDrum, kClutch1) = 1.0;
  g_(kHub1, kClutch1) = -1.0;
  g_(kDrum, kClutch2) = 1.0;
  g_(kHub2, kClutch2) = -1.0;
  g_(kWheelHubLeft, kBrakeLeft) = 1.0;
  g_(kWheelHubRight, kBrakeRight) = 1.0;
  const Mat4 w = g_.transpose() * inv_inertia_.asDiagonal() * g_;
  for (unsigned mask = 0; mask < w_inv_.size(); ++mask) {
    Mat4 sub = Mat4::Identity();
    for (int a = 0; a < kNumContacts; ++a) {
      for (int b = 0; b < kNumContacts; ++b) {
        if ((mask >> a & 1U) && (mask >> b & 1U)) sub(a, b) = w(a, b);
      }
    }
    Mat4 inv = sub.inverse();
    for (int a = 0; a < kNumContacts; ++a) {
      if (!(mask >> a & 1U)) inv.row(a).setZero(), inv.col(a).setZero();
    }
    w_inv_[mask] = inv;
  }

  const double h_mech = kExchangePeriod_s / p_.numerics.mech_substeps;
  throttle_gain_ = 1.0 - std::exp(-h_mech / p_.engine.throttle_time_constant_s);
  throttle_gain_half_ = 1.0 - std::exp(-0.5 * h_mech / p_.engine.throttle_time_constant_s);
  const double h_hyd = h_mech / p_.numerics.hyd_substeps;
  circuits_[0] = HydraulicCircuit(p_.hydraulics, p_.clutch1, h_hyd);
  circuits_[1] = HydraulicCircuit(p_.hydraulics, p_.clutch2, h_hyd);
}

void Plant::Reset() {
  s_ = PlantState{};
  const double idle = p_.engine.idle_speed_rad_s;
  s_.speed_rad_s[kEngine] = s_.speed_rad_s[kFlywheel] = s_.speed_rad_s[kDrum] = idle;
  s_.slip_direction.fill(1);
  s_.start_at_rest = true;
  s_.spark_target_Nm.fill(HUGE_VAL);
  spark_cmd_ = torque_target_ = 0.0;
  s_.throttle_position = engine::IdleThrottle(p_.engine);
  s_.governor_integral = s_.throttle_position;  // the governor holds idle air at rest
  s_.rng_state = static_cast<std::uint64_t>(p_.sensors.noise_seed);
  s_.clutch_temperature_C = {
      p_.hydraulics.oil_temperature_C + p_.clutch1.initial_temperature_rise_K,
      p_.hydraulics.oil_temperature_C + p_.clutch2.initial_temperature_rise_K};
  s_.kinetic0_J = KineticEnergy();
  s_.spring0_J = SpringEnergy();
  const PlantInputs idle_inputs{};
  UpdateOutputs(idle_inputs, false, 0.0);
}

void Plant::set_state(const PlantState& s) {
  s_ = s;
}

double Plant::KineticEnergy() const {
  const Eigen::Map<const Vec> w(s_.speed_rad_s.data());
  return 0.5 * w.cwiseProduct(w).dot(inertia_);
}

double Plant::SpringEnergy() const {
  double e = 0.0;
  const Eigen::Map<const Vec> q(s_.angle_rad.data());
  for (const Spring& sp : springs_) {
    const double twist = sp.gi * q[sp.i] - sp.gj * q[sp.j];
    e += 0.5 * sp.k * twist * twist;
  }
  for (double u : s_.tyre_deflection_m) {
    e += tyre::BrushEnergy_J(u / tyre_.relaxation_m, tyre_.peak_force_N, tyre_.theta,
                             tyre_.relaxation_m);
  }
  return e;
}

EnergyAccounts Plant::energy() const {
  EnergyAccounts e;
  e.engine_work_J = s_.engine_work_J;
  e.kinetic_J = KineticEnergy();
  e.kinetic0_J = s_.kinetic0_J;
  e.spring_J = SpringEnergy();
  e.spring0_J = s_.spring0_J;
  e.clutch1_friction_J = s_.friction_J[kClutch1];
  e.clutch2_friction_J = s_.friction_J[kClutch2];
  e.damping_J = s_.damping_J;
  e.road_load_J = s_.road_load_J;
  e.brake_J = s_.friction_J[kBrakeLeft] + s_.friction_J[kBrakeRight];
  e.tyre_J = s_.tyre_J;
  e.clutch1_cooling_J = s_.cooling_heat_J[0];
  e.clutch2_cooling_J = s_.cooling_heat_J[1];
  return e;
}

void Plant::GovernorAndSupply(const PlantInputs& in) {
  const EngineParams& e = p_.engine;
  const double err = e.idle_speed_rad_s - s_.speed_rad_s[kEngine];
  s_.governor_integral =
      std::clamp(s_.governor_integral + e.governor_ki_per_rad * err * kExchangePeriod_s, 0.0,
                 e.governor_max_throttle);
  governor_ = std::clamp(e.governor_kp_per_rad_s * err + s_.governor_integral, 0.0,
                         e.governor_max_throttle);
  const double request = in.throttle_request_active ? in.throttle_request : in.pedal_position;
  TorqueIntervention(in, std::clamp(request + governor_, 0.0, 1.0));
}

// The ECU's torque intervention (docs/plant-model.md section 4). Air path: the throttle command
// for the target (through the throttle lag). Spark path: the target reaches the firings
// spark_delay_s later; then the torque the air in the cylinders gives above it is cut by
// retard, within its range. Type none: the driver's command, no cut (bit for bit the ECU
// without the intervention).
void Plant::TorqueIntervention(const PlantInputs& in, double driver_command) {
  const EngineParams& e = p_.engine;
  const double w = s_.speed_rad_s[kEngine];
  double spark_target = HUGE_VAL;
  throttle_cmd_ = driver_command;
  torque_target_ = engine::MeanTorque_Nm(e, driver_command, w);
  if (in.engine_torque_request_type != EngineTorqueRequestType::kNone) {
    // The ECU meets the request with its own (biased) torque model: true = request / (1 + b).
    const double req = in.engine_torque_request_Nm / (1.0 + e.torque_estimate_bias_fraction);
    const double air = std::clamp(engine::ThrottleForTorque(e, req, w) + governor_, 0.0, 1.0);
    if (in.engine_torque_request_type == EngineTorqueRequestType::kLimit) {
      torque_target_ = std::min(torque_target_, req);
      throttle_cmd_ = std::min(driver_command, air);
    } else {
      torque_target_ = req;
      throttle_cmd_ = air;
    }
    spark_target = torque_target_;
  }
  const std::size_t n =
      static_cast<std::size_t>(std::lround(e.spark_delay_s / kExchangePeriod_s)) + 1;
  s_.spark_target_Nm[s_.tick % n] = spark_target;
  const double delayed = s_.spark_target_Nm[(s_.tick + 1) % n];
  spark_cmd_ = delayed == HUGE_VAL
                   ? 0.0
                   : std::max(0.0, engine::MeanTorque_Nm(e, s_.throttle_position, w) - delayed);
}

const PlantOutputs& Plant::Advance(const PlantInputs& raw) {
  bool clamped = false;
  PlantInputs in = raw;
  in.solenoid1_current_A = Clamp(raw.solenoid1_current_A, 0.0, kMaxCurrentInput_A, clamped);
  in.solenoid2_current_A = Clamp(raw.solenoid2_current_A, 0.0, kMaxCurrentInput_A, clamped);
  in.throttle_request = Clamp(raw.throttle_request, 0.0, 1.0, clamped);
  in.pedal_position = Clamp(raw.pedal_position, 0.0, 1.0, clamped);
  in.brake_torque_Nm = Clamp(raw.brake_torque_Nm, 0.0, kMaxBrakeTorque_Nm, clamped);
  in.road_grade = Clamp(raw.road_grade, -kMaxGrade, kMaxGrade, clamped);
  const auto type = static_cast<std::uint8_t>(raw.engine_torque_request_type);
  if (type > static_cast<std::uint8_t>(EngineTorqueRequestType::kSet) ||
      !std::isfinite(raw.engine_torque_request_Nm)) {
    in.engine_torque_request_type = EngineTorqueRequestType::kNone;
    clamped = true;
  }
  in.engine_torque_request_Nm =
      Clamp(raw.engine_torque_request_Nm, kMinTorqueRequest_Nm, kMaxTorqueRequest_Nm, clamped);
  in.reported_clutch1_torque_Nm =
      Clamp(raw.reported_clutch1_torque_Nm, 0.0, kMaxReportedClutchTorque_Nm, clamped);
  in.reported_clutch2_torque_Nm =
      Clamp(raw.reported_clutch2_torque_Nm, 0.0, kMaxReportedClutchTorque_Nm, clamped);

  // The brakes hold with the larger of the driver's torque and the ESP's hill-hold.
  in.brake_torque_Nm = std::max(in.brake_torque_Nm, HillHold(in));
  if (s_.start_at_rest) StartAtRest(in);
  const double v_before = VehicleSpeed();
  const double friction1_J = s_.friction_J[kClutch1], friction2_J = s_.friction_J[kClutch2];
  GovernorAndSupply(in);
  const double h = kExchangePeriod_s / p_.numerics.mech_substeps;
  for (int n = 0; n < p_.numerics.mech_substeps; ++n) MechStep(in, h);
  HeatClutches(friction1_J, friction2_J);
  ++s_.tick;
  s_.time_s = static_cast<double>(s_.tick) * kExchangePeriod_s;
  const double accel = (VehicleSpeed() - v_before) / kExchangePeriod_s;
  s_.jerk_m_s3 = (accel - s_.vehicle_accel_m_s2) / kExchangePeriod_s;
  s_.vehicle_accel_m_s2 = accel;
  UpdateOutputs(in, clamped, governor_);
  return out_;
}

double Plant::VehicleSpeed() const {
  return s_.speed_rad_s[kVehicle] * p_.vehicle.tyre_radius_m;
}

// The car at rest on its grade, held by the brake if the brake can: each driven tyre carries
// half the grade force (rolling resistance is zero at standstill), the wheel hub is held by
// the brake, nothing else is loaded (clutches open). Not held: it starts unloaded and rolls.
void Plant::StartAtRest(const PlantInputs& in) {
  s_.start_at_rest = false;
  const VehicleParams& v = p_.vehicle;
  const double grade_sin = in.road_grade / std::sqrt(1.0 + in.road_grade * in.road_grade);
  const double force = 0.5 * v.mass_kg * v.gravity_m_s2 * grade_sin;
  if (std::abs(force) * v.tyre_radius_m > 0.5 * in.brake_torque_Nm) return;
  if (std::abs(force) >= tyre_.peak_force_N) return;
  const double kappa = tyre::BrushSlipForForce(force, tyre_.peak_force_N, tyre_.theta);
  s_.tyre_deflection_m.fill(kappa * tyre_.relaxation_m);
  s_.spring0_J = SpringEnergy();
}

// Lumped thermal model per clutch (docs/plant-model.md section 16): the tick's friction work
// heats the pack, the cooling oil pulls it towards the oil temperature, exactly over 1 ms:
// T <- T_oil + (T + dE / C - T_oil) exp(-G dt / C). Truth only: nothing in the plant depends on it.
void Plant::HeatClutches(double friction1_before_J, double friction2_before_J) {
  const double before[2] = {friction1_before_J, friction2_before_J};
  const ClutchParams* clutch[2] = {&p_.clutch1, &p_.clutch2};
  const double oil = p_.hydraulics.oil_temperature_C;
  for (std::size_t k = 0; k < 2; ++k) {
    const double c = clutch[k]->thermal_capacity_J_K;
    const double heat_J = s_.friction_J[k] - before[k];
    const double decay = std::exp(-clutch[k]->cooling_conductance_W_K * kExchangePeriod_s / c);
    const double heated_C = s_.clutch_temperature_C[k] + heat_J / c;
    s_.clutch_temperature_C[k] = oil + (heated_C - oil) * decay;
    // The exact integral of G (T - T_oil) over the tick: what the pack lost to the oil.
    s_.cooling_heat_J[k] += c * (heated_C - s_.clutch_temperature_C[k]);
  }
}

void Plant::UpdateOutputs(const PlantInputs& in, bool clamped, double governor) {
  PlantOutputs& o = out_;
  const auto& w = s_.speed_rad_s;
  o.time_s = s_.time_s;
  o.throttle_position = s_.throttle_position;
  o.idle_governor_active = governor > 0.0;
  o.vehicle_speed_m_s = VehicleSpeed();
  o.vehicle_accel_m_s2 = s_.vehicle_accel_m_s2;
  o.jerk_m_s3 = s_.jerk_m_s3;
  const double mean = engine::NetTorque_Nm(p_.engine, s_.throttle_position, w[kEngine], spark_cmd_);
  o.engine_torque_estimate_Nm = mean * (1.0 + p_.engine.torque_estimate_bias_fraction);
  o.engine_torque_Nm = mean + engine::Pulsation_Nm(p_.engine, s_.throttle_position, w[kEngine],
                                                   s_.angle_rad[kEngine], spark_cmd_);
  o.spark_torque_reduction_Nm =
      engine::SparkReduction_Nm(p_.engine, s_.throttle_position, w[kEngine], spark_cmd_);
  o.engine_torque_target_Nm = torque_target_;
  o.clutch1_temperature_C = s_.clutch_temperature_C[0];
  o.clutch2_temperature_C = s_.clutch_temperature_C[1];
  o.oil_temperature_C = p_.hydraulics.oil_temperature_C;
  // Contact torques at the end state, from the same equations the integrator used.
  const Ctx c = MakeCtx(in);
  Vec a;
  TyreVec du;
  std::array<double, kNumPowers> power{};
  std::array<double, kNumContacts> torque{};
  const Eigen::Map<const Vec> q(s_.angle_rad.data()), wv(s_.speed_rad_s.data());
  const TyreVec u(s_.tyre_deflection_m[0], s_.tyre_deflection_m[1]);
  Derivative(q, wv, u, c, a, du, power, torque);
  o.clutch1_torque_Nm = torque[kClutch1];
  o.clutch2_torque_Nm = torque[kClutch2];
  o.clutch1_slip_rad_s = w[kDrum] - w[kHub1];
  o.clutch2_slip_rad_s = w[kDrum] - w[kHub2];
  o.clutch1_pressure_Pa = s_.hydraulics[0].pressure_Pa;
  o.clutch2_pressure_Pa = s_.hydraulics[1].pressure_Pa;
  o.clutch1_state = c.capacity[kClutch1] <= 0.0 ? ClutchState::kOpen
                    : s_.locked[kClutch1]       ? ClutchState::kLocked
                                                : ClutchState::kSlipping;
  o.clutch2_state = c.capacity[kClutch2] <= 0.0 ? ClutchState::kOpen
                    : s_.locked[kClutch2]       ? ClutchState::kLocked
                                                : ClutchState::kSlipping;
  o.solenoid1_coil_current_A = s_.hydraulics[0].coil_current_A;
  o.solenoid2_coil_current_A = s_.hydraulics[1].coil_current_A;
  o.line_pressure_Pa = c.supply_Pa;
  o.brake_torque_Nm = torque[kBrakeLeft] + torque[kBrakeRight];
  o.hill_hold_torque_Nm = s_.hill_hold.torque_Nm;  // 0 unless holding
  o.clutch1_lock_events = s_.lock_events[0];
  o.clutch2_lock_events = s_.lock_events[1];
  o.clutch1_breakaway_events = s_.breakaway_events[0];
  o.clutch2_breakaway_events = s_.breakaway_events[1];
  o.input_clamped = clamped;
  double* shaft_torque[2] = {&o.input_shaft1_torque_Nm, &o.input_shaft2_torque_Nm};
  double* path_power[2] = {&o.gear1_path_power_W, &o.gear2_path_power_W};
  for (std::size_t k = 0; k < 2; ++k) {
    const Spring& sp = springs_[kShaft1Spring + k];  // hub k -> gear k on the output shaft
    const double t =
        sp.k * (sp.gi * q[sp.i] - sp.gj * q[sp.j]) + sp.c * (sp.gi * wv[sp.i] - sp.gj * wv[sp.j]);
    *shaft_torque[k] = t;
    *path_power[k] = t * sp.gj * wv[sp.j];
  }
  // Sensors: resolution, optional deterministic noise, CAN range.
  const double sn = p_.sensors.speed_noise_rad_s;
  const double so = p_.sensors.speed_offset_rad_s;
  auto speed = [&](double v) {
    if (sn > 0.0) v += sn * Gaussian(s_.rng_state);
    return so != 0.0 ? v + so : v;
  };
  o.engine_speed_rad_s = speed(w[kEngine]);
  o.drum_speed_rad_s = speed(w[kDrum]);
  o.input_shaft1_speed_rad_s = speed(w[kHub1]);
  o.input_shaft2_speed_rad_s = speed(w[kHub2]);
  o.output_shaft_speed_rad_s = speed(w[kOutput]);
  o.wheel_speed_rad_s = speed(0.5 * (w[kWheelHubLeft] + w[kWheelHubRight]));
  const HydraulicParams& hp = p_.hydraulics;
  auto pressure = [&](double v, double offset_Pa) {
    if (hp.sensor_noise_Pa > 0.0) v += hp.sensor_noise_Pa * Gaussian(s_.rng_state);
    if (offset_Pa != 0.0) v += offset_Pa;
    if (hp.sensor_resolution_Pa > 0.0) {
      v = std::round(v / hp.sensor_resolution_Pa) * hp.sensor_resolution_Pa;
    }
    return std::clamp(v, 0.0, kMaxPressureSignal_Pa);
  };
  o.clutch1_pressure_sensor_Pa =
      pressure(o.clutch1_pressure_Pa, p_.clutch1.pressure_sensor_offset_Pa);
  o.clutch2_pressure_sensor_Pa =
      pressure(o.clutch2_pressure_Pa, p_.clutch2.pressure_sensor_offset_Pa);
}

}  // namespace dct::plant
