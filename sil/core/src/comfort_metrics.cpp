#include "dct/sil/comfort_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

constexpr double kJerkFilterCutoff_Hz = 10.0;  // issue 11; comfort practice filters at 10 Hz
constexpr double kVdvAfterLockup_s = 1.0;
constexpr double kP2pFrom_s = 0.5;  // after lock-up: the lock-up transient itself is excluded
constexpr double kP2pTo_s = 2.0;
constexpr double kRmsJerkAfterLockup_s = 0.5;  // the same window as launch_metrics' RMS jerk
constexpr double kShuffleWindow_s = 3.0;
// The shuffle is measured on the filtered jerk: a mode's decay rate and frequency are those
// of the acceleration, but the launch's slowly falling acceleration becomes a near-constant
// offset, which neither removes turning points nor (by the amplitude formula) biases them.
// Assumed, because: a 1 mm/s^2 acceleration swing at 3 Hz is a 0.019 m/s^3 jerk swing, far
// below the 0.15 m/s^2 target; smaller turns are not counted.
constexpr double kShuffleHysteresis_m_s3 = 0.02;
constexpr double kShuffleFloorFraction = 0.05;  // amplitudes below 5 % of the largest: noise
constexpr double kResponseAccel_m_s2 = 0.1;     // issue 11: pedal to 0.1 m/s^2
// Assumed, because: turning points of one mode are evenly spaced; a half-period 30 % off the
// first one belongs to another motion.
constexpr double kHalfPeriodTolerance = 0.3;
constexpr int kSlipping = 1;  // plant::ClutchState
constexpr int kLocked = 2;

std::size_t Clamp(std::size_t end, std::size_t size) {
  return std::min(end, size);
}

std::size_t IndexAt(const std::vector<TraceRow>& rows, double t) {
  const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                   [](const TraceRow& r, double v) { return r.time_s < v; });
  return static_cast<std::size_t>(it - rows.begin());
}

struct Extremum {
  double t_s;
  double value;
};

// Vertex of the parabola through x[i-1], x[i], x[i+1] (sub-sample peak time and value).
Extremum Refine(const std::vector<double>& x, std::size_t i, std::size_t begin, std::size_t end,
                double dt) {
  if (i <= begin || i + 1 >= end) return {static_cast<double>(i) * dt, x[i]};
  const double l = x[i - 1], c = x[i], r = x[i + 1];
  const double den = l - 2.0 * c + r;
  if (den == 0.0) return {static_cast<double>(i) * dt, c};
  const double p = 0.5 * (l - r) / den;  // in samples, |p| <= 0.5
  return {(static_cast<double>(i) + p) * dt, c - 0.25 * (l - r) * p};
}

// Turning points of x[begin, end) with hysteresis h.
std::vector<Extremum> Extrema(const std::vector<double>& x, std::size_t begin, std::size_t end,
                              double dt, double h) {
  std::vector<Extremum> out;
  if (end <= begin) return out;
  int dir = 0;  // +1 rising (candidate is a maximum), -1 falling, 0 not yet known
  std::size_t cand = begin;
  std::size_t lo = begin, hi = begin;
  for (std::size_t i = begin + 1; i < end; ++i) {
    if (dir == 0) {
      if (x[i] > x[hi]) hi = i;
      if (x[i] < x[lo]) lo = i;
      if (x[i] - x[lo] > h) {
        dir = 1;
        cand = i;
      } else if (x[hi] - x[i] > h) {
        dir = -1;
        cand = i;
      }
      continue;
    }
    if (dir > 0) {
      if (x[i] >= x[cand])
        cand = i;
      else if (x[cand] - x[i] > h) {
        out.push_back(Refine(x, cand, begin, end, dt));
        dir = -1;
        cand = i;
      }
    } else {
      if (x[i] <= x[cand])
        cand = i;
      else if (x[i] - x[cand] > h) {
        out.push_back(Refine(x, cand, begin, end, dt));
        dir = 1;
        cand = i;
      }
    }
  }
  return out;
}

}  // namespace

Biquad ButterworthLowPass(double cutoff_Hz, double dt_s) {
  const double k = std::tan(std::numbers::pi * cutoff_Hz * dt_s);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  Biquad f;
  f.b0 = k * k * norm;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  return f;
}

std::vector<double> FilterCausal(const Biquad& f, const std::vector<double>& x) {
  std::vector<double> y(x.size());
  if (x.empty()) return y;
  // Filters the deviation from x[0] (state at rest at 0), so a constant passes exactly.
  const double x0 = x[0];
  double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double u = x[n] - x0;
    const double v = f.b0 * u + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
    x2 = x1;
    x1 = u;
    y2 = y1;
    y1 = v;
    y[n] = x0 + v;
  }
  return y;
}

std::vector<double> BackwardDifference(const std::vector<double>& x, double dt_s) {
  std::vector<double> d(x.size(), 0.0);
  for (std::size_t n = 1; n < x.size(); ++n) d[n] = (x[n] - x[n - 1]) / dt_s;
  return d;
}

double PeakAbs(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  double peak = 0.0;
  for (std::size_t i = begin; i < Clamp(end, x.size()); ++i) peak = std::max(peak, std::abs(x[i]));
  return peak;
}

double Rms(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  end = Clamp(end, x.size());
  if (end <= begin) return 0.0;
  double sum = 0.0;
  for (std::size_t i = begin; i < end; ++i) sum += x[i] * x[i];
  return std::sqrt(sum / static_cast<double>(end - begin));
}

double PeakToPeak(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  end = Clamp(end, x.size());
  if (end <= begin) return 0.0;
  const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<std::ptrdiff_t>(begin),
                                            x.begin() + static_cast<std::ptrdiff_t>(end));
  return *hi - *lo;
}

DetrendedSwing DetrendedPeakToPeak(const std::vector<double>& x, std::size_t begin, std::size_t end,
                                   double dt_s) {
  DetrendedSwing d;
  end = Clamp(end, x.size());
  if (end < begin + 2) return d;
  const double n = static_cast<double>(end - begin);
  double mean_t = 0.0, mean_x = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    mean_t += static_cast<double>(i - begin) * dt_s;
    mean_x += x[i];
  }
  mean_t /= n;
  mean_x /= n;
  double stt = 0.0, stx = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = static_cast<double>(i - begin) * dt_s - mean_t;
    stt += t * t;
    stx += t * (x[i] - mean_x);
  }
  d.slope_per_s = stx / stt;
  double lo = 0.0, hi = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = static_cast<double>(i - begin) * dt_s - mean_t;
    const double r = x[i] - mean_x - d.slope_per_s * t;
    lo = i == begin ? r : std::min(lo, r);
    hi = i == begin ? r : std::max(hi, r);
  }
  d.peak_to_peak = hi - lo;
  return d;
}

double VibrationDoseValue(const std::vector<double>& x, std::size_t begin, std::size_t end,
                          double dt_s) {
  double sum = 0.0;
  for (std::size_t i = begin; i < Clamp(end, x.size()); ++i) sum += std::pow(x[i], 4) * dt_s;
  return std::pow(sum, 0.25);
}

std::optional<DampingEstimate> LogDecrementDamping(const std::vector<double>& x, std::size_t begin,
                                                   std::size_t end, double dt_s, double hysteresis,
                                                   double floor_fraction) {
  const std::vector<Extremum> e = Extrema(x, begin, Clamp(end, x.size()), dt_s, hysteresis);
  if (e.size() < 4) return std::nullopt;
  std::vector<double> amp;  // amp[k] belongs to e[k + 1]
  for (std::size_t k = 1; k + 1 < e.size(); ++k) {
    amp.push_back(std::abs(e[k].value - 0.5 * (e[k - 1].value + e[k + 1].value)));
  }
  const std::size_t first =
      static_cast<std::size_t>(std::max_element(amp.begin(), amp.end()) - amp.begin());
  // The run of amplitudes ends below the floor, or at a turn whose spacing is not the
  // mode's (another, slower motion): turning points of one mode are evenly spaced.
  const double half_period_s = e[first + 2].t_s - e[first + 1].t_s;
  std::size_t last = first;
  while (last + 1 < amp.size() && amp[last + 1] >= floor_fraction * amp[first] &&
         std::abs(e[last + 2].t_s - e[last + 1].t_s - half_period_s) <=
             kHalfPeriodTolerance * half_period_s) {
    ++last;
  }
  const std::size_t n = last - first + 1;
  if (n < 2 || amp[first] <= 0.0) return std::nullopt;
  // Least-squares slope of ln(amp) against the half-period index.
  double sk = 0.0, sl = 0.0, skk = 0.0, skl = 0.0;
  for (std::size_t k = first; k <= last; ++k) {
    const double kk = static_cast<double>(k - first);
    const double l = std::log(amp[k]);
    sk += kk;
    sl += l;
    skk += kk * kk;
    skl += kk * l;
  }
  const double nn = static_cast<double>(n);
  const double slope = (nn * skl - sk * sl) / (nn * skk - sk * sk);
  DampingEstimate d;
  d.log_decrement = -2.0 * slope;
  const double two_pi = 2.0 * std::numbers::pi;
  d.damping_ratio =
      d.log_decrement / std::sqrt(two_pi * two_pi + d.log_decrement * d.log_decrement);
  const double span_s = e[last + 1].t_s - e[first + 1].t_s;
  d.frequency_Hz = 0.5 * static_cast<double>(n - 1) / span_s;
  d.swings = static_cast<int>(n);
  return d;
}

int SlipToLockTransitions(const std::vector<int>& state) {
  int count = 0;
  for (std::size_t i = 1; i < state.size(); ++i) {
    if (state[i - 1] == kSlipping && state[i] == kLocked) ++count;
  }
  return count;
}

ComfortMetrics ComputeComfortMetrics(const std::vector<TraceRow>& rows, const LaunchMetrics& launch,
                                     const VehicleFacts& vehicle) {
  ComfortMetrics m;
  m.vehicle = vehicle;
  m.min_engine_speed_rad_s = launch.min_engine_speed_rad_s;
  m.filter_cutoff_Hz = kJerkFilterCutoff_Hz;
  const double dt = rows.size() > 1 ? rows[1].time_s - rows[0].time_s : kTickPeriod_s;
  m.filter = ButterworthLowPass(kJerkFilterCutoff_Hz, dt);
  std::vector<double> accel, jerk_raw;
  std::vector<int> state[2];
  for (const TraceRow& r : rows) {
    accel.push_back(r.vehicle_accel_m_s2);
    jerk_raw.push_back(r.jerk_m_s3);
    state[0].push_back(r.clutch1_state);
    state[1].push_back(r.clutch2_state);
    m.friction_work_J += (std::abs(r.clutch1_torque_Nm * r.clutch1_slip_rad_s) +
                          std::abs(r.clutch2_torque_Nm * r.clutch2_slip_rad_s)) *
                         dt;
  }
  for (int c = 0; c < 2; ++c) m.slip_to_lock_transitions[c] = SlipToLockTransitions(state[c]);
  if (!launch.launch_start_s) return m;
  const std::vector<double> accel_f = FilterCausal(m.filter, accel);
  const std::vector<double> jerk_f = BackwardDifference(accel_f, dt);
  const double t0 = *launch.launch_start_s;
  const std::size_t start = IndexAt(rows, t0);
  m.peak_jerk_filtered_m_s3 = PeakAbs(jerk_f, start, rows.size());
  m.peak_jerk_unfiltered_m_s3 = PeakAbs(jerk_raw, start, rows.size());
  for (std::size_t i = start; i < rows.size(); ++i) {
    if (rows[i].vehicle_accel_m_s2 >= kResponseAccel_m_s2) {
      m.response_delay_s = rows[i].time_s - t0;
      break;
    }
  }
  const std::optional<double> lock = launch.lockup_s;
  const std::size_t rms_end = lock ? IndexAt(rows, *lock + kRmsJerkAfterLockup_s) : rows.size();
  m.rms_jerk_filtered_m_s3 = Rms(jerk_f, start, rms_end);
  if (!lock) return m;
  const std::size_t lock_i = IndexAt(rows, *lock);
  m.time_to_lockup_s = *lock - t0;
  m.vdv_m_s1_75 = VibrationDoseValue(accel, start, IndexAt(rows, *lock + kVdvAfterLockup_s), dt);
  if (lock_i < rows.size()) {
    const double v = rows[lock_i].vehicle_speed_m_s;
    m.kinetic_energy_at_lockup_J = 0.5 * vehicle.mass_kg * v * v;
    if (*m.kinetic_energy_at_lockup_J > 0.0) {
      m.friction_work_per_kinetic_energy = m.friction_work_J / *m.kinetic_energy_at_lockup_J;
    }
  }
  // A run that ends early gives a shorter window; its length is reported with the figure.
  const std::size_t p2p_begin = IndexAt(rows, *lock + kP2pFrom_s);
  const std::size_t p2p_end = IndexAt(rows, *lock + kP2pTo_s);
  if (p2p_end > p2p_begin + 1) {
    m.post_lockup_accel_p2p_m_s2 = PeakToPeak(accel_f, p2p_begin, p2p_end);
    m.post_lockup_window_s = rows[p2p_end - 1].time_s - rows[p2p_begin].time_s + dt;
    const DetrendedSwing swing = DetrendedPeakToPeak(accel_f, p2p_begin, p2p_end, dt);
    m.post_lockup_accel_p2p_detrended_m_s2 = swing.peak_to_peak;
    m.post_lockup_accel_slope_m_s3 = swing.slope_per_s;
  }
  m.shuffle = LogDecrementDamping(jerk_f, lock_i, IndexAt(rows, *lock + kShuffleWindow_s), dt,
                                  kShuffleHysteresis_m_s3, kShuffleFloorFraction);
  return m;
}

namespace {
nlohmann::json Opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json ToJson(const ComfortMetrics& m) {
  nlohmann::json j;
  j["jerk_filter"] = {{"kind", "butterworth_2nd_order_lowpass_bilinear_prewarped"},
                      {"cutoff_Hz", m.filter_cutoff_Hz},
                      {"zero_phase", false},
                      {"b", {m.filter.b0, m.filter.b1, m.filter.b2}},
                      {"a", {1.0, m.filter.a1, m.filter.a2}}};
  j["peak_jerk_filtered_m_s3"] = m.peak_jerk_filtered_m_s3;
  j["peak_jerk_unfiltered_m_s3"] = m.peak_jerk_unfiltered_m_s3;
  j["rms_jerk_filtered_m_s3"] = m.rms_jerk_filtered_m_s3;
  j["vdv_m_s1_75"] = Opt(m.vdv_m_s1_75);
  j["post_lockup_accel_p2p_m_s2"] = Opt(m.post_lockup_accel_p2p_m_s2);
  j["post_lockup_window_s"] = Opt(m.post_lockup_window_s);
  j["post_lockup_accel_p2p_detrended_m_s2"] = Opt(m.post_lockup_accel_p2p_detrended_m_s2);
  j["post_lockup_accel_slope_m_s3"] = Opt(m.post_lockup_accel_slope_m_s3);
  if (m.shuffle) {
    j["shuffle_damping_ratio"] = m.shuffle->damping_ratio;
    j["shuffle_log_decrement"] = m.shuffle->log_decrement;
    j["shuffle_frequency_Hz"] = m.shuffle->frequency_Hz;
    j["shuffle_swings"] = m.shuffle->swings;
  } else {
    j["shuffle_damping_ratio"] = nullptr;
    j["shuffle_log_decrement"] = nullptr;
    j["shuffle_frequency_Hz"] = nullptr;
    j["shuffle_swings"] = 0;
  }
  j["friction_work_J"] = m.friction_work_J;
  j["kinetic_energy_at_lockup_J"] = Opt(m.kinetic_energy_at_lockup_J);
  j["friction_work_per_kinetic_energy"] = Opt(m.friction_work_per_kinetic_energy);
  j["response_delay_s"] = Opt(m.response_delay_s);
  j["time_to_lockup_s"] = Opt(m.time_to_lockup_s);
  j["clutch1_slip_to_lock_transitions"] = m.slip_to_lock_transitions[0];
  j["clutch2_slip_to_lock_transitions"] = m.slip_to_lock_transitions[1];
  j["vehicle_mass_kg"] = m.vehicle.mass_kg;
  j["engine_idle_speed_rad_s"] = m.vehicle.engine_idle_speed_rad_s;
  j["min_engine_speed_rad_s"] = m.min_engine_speed_rad_s;
  return j;
}

}  // namespace dct::sil
