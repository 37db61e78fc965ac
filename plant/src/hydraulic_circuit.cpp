// Clutch hydraulic circuit, equations in docs/plant-model.md section "Hydraulics".
#include "dct/plant/hydraulic_circuit.hpp"

#include <algorithm>
#include <cmath>

#include "dct/plant/exchange_period.hpp"

namespace dct::plant {

HydraulicCircuit::HydraulicCircuit(const HydraulicParams& h, const ClutchParams& c, double step_s)
    : h_(h),
      area_(c.piston_area_m2),
      kiss_force_N_(c.return_spring_preload_N + c.return_spring_rate_N_m * c.clearance_m),
      preload_N_(c.return_spring_preload_N),
      spring_rate_(c.return_spring_rate_N_m),
      pack_rate_(c.pack_stiffness_N_m),
      clearance_m_(c.clearance_m),
      step_s_(step_s),
      driver_factor_(1.0 - std::exp(-step_s / h.driver_time_constant_s)),
      orifice_k_(h.discharge_coefficient * std::sqrt(2.0 / h.oil_density_kg_m3)),
      vfs_gain_(c.vfs_gain),
      vfs_offset_A_(c.vfs_offset_A) {
  // Stored volume V(p) = integral of the compliance: oil + air numerically (smooth), piston
  // and damper exactly (piecewise linear). Pressure steps through V, so a compliance jump
  // (kiss point, damper stops) cannot create or destroy oil.
  constexpr int kSubSamples = 4;  // midpoint rule per cell for the smooth oil + air part
  double fluid = 0.0;
  volume_[0] = 0.0;
  for (int i = 1; i < kTablePoints; ++i) {
    const double p0 = kCell_Pa * (i - 1);
    for (int k = 0; k < kSubSamples; ++k) {
      fluid +=
          FluidCompliance_m3_Pa(p0 + kCell_Pa * (k + 0.5) / kSubSamples) * kCell_Pa / kSubSamples;
    }
    volume_[static_cast<std::size_t>(i)] = fluid + MechanicalVolume_m3(kCell_Pa * i);
  }
}

double HydraulicCircuit::FluidCompliance_m3_Pa(double p) const {
  // Oil with entrained air (the Simscape "Hydraulic Fluid" formula).
  const double pa = h_.atmospheric_pressure_Pa;
  const double p_abs = std::max(p + pa, 0.1 * pa);
  const double r = std::pow(pa / p_abs, 1.0 / h_.polytropic_index);
  const double beta = h_.oil_bulk_modulus_Pa;
  const double a = h_.air_fraction;
  const double beta_eff =
      beta * (1.0 + a * r) / (1.0 + a * r * beta / (h_.polytropic_index * p_abs));
  return h_.control_volume_m3 / beta_eff;
}

double HydraulicCircuit::PistonTravel_m(double p) const {
  const double force = area_ * p;
  if (force <= preload_N_) return 0.0;
  if (force <= kiss_force_N_) {
    return spring_rate_ > 0.0 ? (force - preload_N_) / spring_rate_ : clearance_m_;
  }
  return clearance_m_ + (force - kiss_force_N_) / (spring_rate_ + pack_rate_);
}

double HydraulicCircuit::MechanicalVolume_m3(double p) const {
  double v = area_ * PistonTravel_m(p);
  if (h_.damper_enabled) {
    const double travel =
        std::clamp((p - h_.damper_preload_Pa) * h_.damper_area_m2 / h_.damper_spring_rate_N_m, 0.0,
                   h_.damper_travel_m);
    v += h_.damper_area_m2 * travel;
  }
  return v;
}

double HydraulicCircuit::ClampForce_N(double p) const {
  const double excess = area_ * p - kiss_force_N_;
  if (excess <= 0.0) return 0.0;
  // Past the kiss point the return spring and the plate pack share the extra force.
  return excess * pack_rate_ / (pack_rate_ + spring_rate_);
}

std::size_t HydraulicCircuit::Cell(double p) const {
  const double u = std::clamp(p, 0.0, kTableMax_Pa) / kCell_Pa;
  return std::min(static_cast<std::size_t>(u), std::size_t{kTablePoints - 2});
}

double HydraulicCircuit::Compliance_m3_Pa(double p) const {
  const std::size_t i = Cell(p);
  return (volume_[i + 1] - volume_[i]) / kCell_Pa;
}

double HydraulicCircuit::StoredVolume_m3(double p) const {
  const std::size_t i = Cell(p);
  return volume_[i] + (p - kCell_Pa * static_cast<double>(i)) * Compliance_m3_Pa(p);
}

double HydraulicCircuit::PressureAt_Pa(double v) const {
  return PressureNear_Pa(v, kTablePoints / 2);
}

// Inverse of StoredVolume_m3, walking from a nearby cell (pressure moves little per step).
double HydraulicCircuit::PressureNear_Pa(double v, std::size_t i) const {
  if (v <= 0.0) return 0.0;
  if (v >= volume_.back()) return kTableMax_Pa;
  while (i > 0 && v < volume_[i]) --i;
  while (i + 2 < kTablePoints && v >= volume_[i + 1]) ++i;
  return kCell_Pa * (static_cast<double>(i) + (v - volume_[i]) / (volume_[i + 1] - volume_[i]));
}

namespace {
// Turbulent orifice with a laminar region: q = k A dp / (dp^2 + pt^2)^(1/4).
double Orifice(double k_area, double dp, double pt, double* dq_ddp) {
  const double s = dp * dp + pt * pt;
  const double r4 = std::sqrt(std::sqrt(s));
  *dq_ddp = k_area * (0.5 * dp * dp + pt * pt) / (s * r4);
  return k_area * dp / r4;
}
}  // namespace

double HydraulicCircuit::NetFlow_m3_s(double x, double p, double supply, double* dq_dp) const {
  const double w = h_.metering_width_m;
  const double a_sup = w * std::max(0.0, x - h_.supply_open_at_m);
  const double a_exh = w * std::max(0.0, h_.exhaust_closed_at_m - x);
  double ds = 0.0, de = 0.0;
  const double q_sup = Orifice(orifice_k_ * a_sup, supply - p, h_.laminar_transition_Pa, &ds);
  const double q_exh = Orifice(orifice_k_ * a_exh, p, h_.laminar_transition_Pa, &de);
  *dq_dp = -ds - de;
  return q_sup - q_exh;
}

void HydraulicCircuit::Step(HydraulicState& s, double current_cmd_A, double supply_Pa) const {
  const double h = step_s_;
  // Driver: first-order lag, exact for a held command.
  const double cmd = std::clamp(current_cmd_A, 0.0, h_.max_current_A);
  s.coil_current_A += (cmd - s.coil_current_A) * driver_factor_;
  // Spool: m x'' = k_f i - (F0 + k x) - c x' - A_fb p, implicit in spring and damping.
  const double m = h_.spool_mass_kg;
  const double k = h_.spool_spring_rate_N_m;
  const double c = h_.spool_damping_N_s_m;
  // A solenoid off its table: its magnet sees gain i + offset (exactly i at the defaults).
  const double i_magnet = vfs_gain_ == 1.0 && vfs_offset_A_ == 0.0
                              ? s.coil_current_A
                              : std::max(0.0, vfs_gain_ * s.coil_current_A + vfs_offset_A_);
  const double f_ext = h_.magnet_force_per_A * i_magnet - h_.spool_spring_preload_N -
                       h_.feedback_area_m2 * s.pressure_Pa;
  const double v_new = (s.spool_velocity_m_s + h / m * (f_ext - k * s.spool_position_m)) /
                       (1.0 + h * c / m + h * h * k / m);
  double x_new = s.spool_position_m + h * v_new;
  double v_out = v_new;
  if (x_new <= 0.0) {  // end stops: inelastic
    x_new = 0.0;
    v_out = std::max(0.0, v_out);
  } else if (x_new >= h_.spool_travel_m) {
    x_new = h_.spool_travel_m;
    v_out = std::min(0.0, v_out);
  }
  s.spool_position_m = x_new;
  s.spool_velocity_m_s = v_out;
  // Pressure: C(p) dp/dt = Q(x, p), linearly implicit: dp = h Q / (C - h dQ/dp).
  double dq_dp = 0.0;
  const double q = NetFlow_m3_s(x_new, s.pressure_Pa, supply_Pa, &dq_dp);
  const double cp = Compliance_m3_Pa(s.pressure_Pa);
  const double dv = h * q / (1.0 - h * dq_dp / cp);
  const double p_new = PressureNear_Pa(StoredVolume_m3(s.pressure_Pa) + dv, Cell(s.pressure_Pa));
  s.pressure_Pa = std::min(p_new, supply_Pa);  // >= 0: no cavitation model
}

double SteadyStatePressure_Pa(const PlantParams& given, double current_A) {
  const PlantParams p = EffectiveParams(given);
  const double h = kExchangePeriod_s / (p.numerics.mech_substeps * p.numerics.hyd_substeps);
  const HydraulicCircuit circuit(p.hydraulics, p.clutch1, h);
  constexpr double kSettle_s = 1.0;   // fill plus settling of the slowest case
  constexpr double kAverage_s = 0.1;  // averaging window at the end
  HydraulicState s{};
  const int n_settle = static_cast<int>(kSettle_s / h);
  const int n_avg = static_cast<int>(kAverage_s / h);
  for (int i = 0; i < n_settle; ++i) circuit.Step(s, current_A, p.hydraulics.line_pressure_Pa);
  double sum = 0.0;
  for (int i = 0; i < n_avg; ++i) {
    circuit.Step(s, current_A, p.hydraulics.line_pressure_Pa);
    sum += s.pressure_Pa;
  }
  return sum / n_avg;
}

}  // namespace dct::plant
