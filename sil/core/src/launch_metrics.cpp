#include "dct/sil/launch_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

constexpr double kLaunchPedalThreshold = 0.02;  // pedal above 2 % starts the launch
constexpr double kEngagementTorque_Nm = 5.0;    // sum of clutch torques: clutches bite
constexpr double kLockupHold_s = 0.2;           // a lock-up must last this long to count
constexpr double k20Kmh_m_s = 20.0 / 3.6;
constexpr double k50Kmh_m_s = 50.0 / 3.6;
constexpr double kRmsJerkAfterLockup_s = 0.5;
constexpr double kJerkBeforeLockup_s = 0.05;
constexpr double kJerkAfterLockup_s = 0.2;
constexpr double kVibrationWindow_s = 1.0;
constexpr double kVibrationMeanWindow_s = 0.1;  // slower than this is launch, not vibration
constexpr double kRippleMeanWindow_s = 0.05;    // pressure ripple: faster than 20 Hz
constexpr int kLocked = 2;                      // plant::ClutchState::kLocked
constexpr int kSlipping = 1;

// Index of the first row with time >= t (rows are in time order).
std::size_t IndexAt(const std::vector<TraceRow>& rows, double t) {
  const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                   [](const TraceRow& r, double v) { return r.time_s < v; });
  return static_cast<std::size_t>(it - rows.begin());
}

double StepOf(const std::vector<TraceRow>& rows) {
  return rows.size() > 1 ? rows[1].time_s - rows[0].time_s : kTickPeriod_s;
}

// RMS of x minus its centred moving mean over `window` rows, for rows [begin, end).
template <typename Get>
double RmsAboutMovingMean(const std::vector<TraceRow>& rows, std::size_t begin, std::size_t end,
                          std::size_t window, Get get) {
  if (end <= begin) return 0.0;
  const std::size_t half = window / 2;
  double sum_sq = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(rows.size(), i + half + 1);
    double mean = 0.0;
    for (std::size_t k = lo; k < hi; ++k) mean += get(rows[k]);
    mean /= static_cast<double>(hi - lo);
    const double d = get(rows[i]) - mean;
    sum_sq += d * d;
  }
  return std::sqrt(sum_sq / static_cast<double>(end - begin));
}

std::optional<double> FirstLockup(const std::vector<TraceRow>& rows, std::size_t from, double dt) {
  const std::size_t hold = static_cast<std::size_t>(std::lround(kLockupHold_s / dt));
  std::size_t run = 0;
  for (std::size_t i = from; i < rows.size(); ++i) {
    run = rows[i].clutch1_state == kLocked ? run + 1 : 0;
    // Counts a lock that lasts to the end of the run, even if shorter than the hold.
    if (run >= hold || (run > 0 && i + 1 == rows.size())) return rows[i + 1 - run].time_s;
  }
  return std::nullopt;
}

void ClutchFiguresFor(const std::vector<TraceRow>& rows, int c, const LaunchMetrics& m, double dt,
                      ClutchFigures& f) {
  const auto torque = [c](const TraceRow& r) {
    return c == 0 ? r.clutch1_torque_Nm : r.clutch2_torque_Nm;
  };
  const auto slip = [c](const TraceRow& r) {
    return c == 0 ? r.clutch1_slip_rad_s : r.clutch2_slip_rad_s;
  };
  const auto state = [c](const TraceRow& r) { return c == 0 ? r.clutch1_state : r.clutch2_state; };
  const auto pressure = [c](const TraceRow& r) {
    return c == 0 ? r.clutch1_pressure_Pa : r.clutch2_pressure_Pa;
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    f.friction_work_J += std::abs(torque(rows[i]) * slip(rows[i])) * dt;
    f.peak_pressure_Pa = std::max(f.peak_pressure_Pa, pressure(rows[i]));
    f.min_torque_Nm = std::min(f.min_torque_Nm, torque(rows[i]));
    if (i == 0) continue;
    const int a = state(rows[i - 1]);
    const int b = state(rows[i]);
    const bool transition = (a == kSlipping && b == kLocked) || (a == kLocked && b == kSlipping);
    if (transition) ++f.stick_slip_transitions;
    if (m.lockup_s && rows[i].time_s > *m.lockup_s && a == kLocked && b == kSlipping) {
      ++f.breakaways_after_lockup;
    }
  }
  if (m.engagement_start_s) {
    // Skip the first averaging window: the pressure's rise at the bite is not ripple.
    const std::size_t b = IndexAt(rows, *m.engagement_start_s + kRippleMeanWindow_s);
    const std::size_t e = m.lockup_s ? IndexAt(rows, *m.lockup_s) : rows.size();
    const std::size_t w = static_cast<std::size_t>(std::lround(kRippleMeanWindow_s / dt));
    f.pressure_ripple_rms_Pa = RmsAboutMovingMean(rows, b, e, w, pressure);
  }
}

}  // namespace

LaunchMetrics ComputeLaunchMetrics(const std::vector<TraceRow>& rows) {
  LaunchMetrics m;
  if (rows.empty()) return m;
  const double dt = StepOf(rows);
  std::size_t start = rows.size();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].pedal > kLaunchPedalThreshold) {
      start = i;
      break;
    }
  }
  m.final_vehicle_speed_m_s = rows.back().vehicle_speed_m_s;
  for (const TraceRow& r : rows) {
    m.max_tcu_phase = std::max(m.max_tcu_phase, r.tcu_phase);
    if (r.tcu_fault != 0 && !m.tcu_fault_seen) {
      m.tcu_fault_seen = true;
      m.first_fault_s = r.time_s;
    }
  }
  if (start == rows.size()) return m;
  const double t0 = rows[start].time_s;
  m.launch_start_s = t0;
  m.min_engine_speed_rad_s = rows[start].engine_speed_rad_s;
  for (std::size_t i = start; i < rows.size(); ++i) {
    const TraceRow& r = rows[i];
    if (!m.engagement_start_s &&
        std::abs(r.clutch1_torque_Nm) + std::abs(r.clutch2_torque_Nm) > kEngagementTorque_Nm) {
      m.engagement_start_s = r.time_s;
    }
    if (!m.time_to_20_kmh_s && r.vehicle_speed_m_s >= k20Kmh_m_s)
      m.time_to_20_kmh_s = r.time_s - t0;
    if (!m.time_to_50_kmh_s && r.vehicle_speed_m_s >= k50Kmh_m_s)
      m.time_to_50_kmh_s = r.time_s - t0;
    m.min_engine_speed_rad_s = std::min(m.min_engine_speed_rad_s, r.engine_speed_rad_s);
    m.peak_jerk_m_s3 = std::max(m.peak_jerk_m_s3, std::abs(r.jerk_m_s3));
  }
  m.lockup_s =
      FirstLockup(rows, m.engagement_start_s ? IndexAt(rows, *m.engagement_start_s) : start, dt);
  if (m.lockup_s && m.engagement_start_s) m.slip_time_s = *m.lockup_s - *m.engagement_start_s;

  const std::size_t lock_i = m.lockup_s ? IndexAt(rows, *m.lockup_s) : rows.size();
  for (std::size_t i = start; i < lock_i && i < rows.size(); ++i) {
    m.peak_engine_speed_rad_s = std::max(m.peak_engine_speed_rad_s, rows[i].engine_speed_rad_s);
  }
  if (m.lockup_s) {
    const std::size_t bite_i = m.engagement_start_s ? IndexAt(rows, *m.engagement_start_s) : start;
    m.engine_flare_rad_s = m.peak_engine_speed_rad_s - rows[bite_i].engine_speed_rad_s;
    const std::size_t jb = IndexAt(rows, *m.lockup_s - kJerkBeforeLockup_s);
    const std::size_t je = IndexAt(rows, *m.lockup_s + kJerkAfterLockup_s);
    double jerk = 0.0;
    for (std::size_t i = jb; i < je && i < rows.size(); ++i) {
      jerk = std::max(jerk, std::abs(rows[i].jerk_m_s3));
    }
    m.jerk_at_lockup_m_s3 = jerk;
    const std::size_t ve = IndexAt(rows, *m.lockup_s + kVibrationWindow_s);
    const std::size_t w = static_cast<std::size_t>(std::lround(kVibrationMeanWindow_s / dt));
    m.vibration_torque_rms_Nm = RmsAboutMovingMean(
        rows, lock_i, ve, w, [](const TraceRow& r) { return r.clutch1_torque_Nm; });
    m.vibration_accel_rms_m_s2 = RmsAboutMovingMean(
        rows, lock_i, ve, w, [](const TraceRow& r) { return r.vehicle_accel_m_s2; });
  }
  const std::size_t rms_end =
      m.lockup_s ? IndexAt(rows, *m.lockup_s + kRmsJerkAfterLockup_s) : rows.size();
  double sum_sq = 0.0;
  for (std::size_t i = start; i < rms_end; ++i) sum_sq += rows[i].jerk_m_s3 * rows[i].jerk_m_s3;
  if (rms_end > start) m.rms_jerk_m_s3 = std::sqrt(sum_sq / static_cast<double>(rms_end - start));

  for (int c = 0; c < 2; ++c) ClutchFiguresFor(rows, c, m, dt, m.clutch[c]);
  return m;
}

namespace {
nlohmann::json Opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json ToJson(const LaunchMetrics& m) {
  nlohmann::json j;
  j["launch_start_s"] = Opt(m.launch_start_s);
  j["engagement_start_s"] = Opt(m.engagement_start_s);
  j["lockup_s"] = Opt(m.lockup_s);
  j["time_to_20_kmh_s"] = Opt(m.time_to_20_kmh_s);
  j["time_to_50_kmh_s"] = Opt(m.time_to_50_kmh_s);
  j["slip_time_s"] = Opt(m.slip_time_s);
  j["peak_engine_speed_rad_s"] = m.peak_engine_speed_rad_s;
  j["min_engine_speed_rad_s"] = m.min_engine_speed_rad_s;
  j["engine_flare_rad_s"] = Opt(m.engine_flare_rad_s);
  j["peak_jerk_m_s3"] = m.peak_jerk_m_s3;
  j["rms_jerk_m_s3"] = m.rms_jerk_m_s3;
  j["jerk_at_lockup_m_s3"] = Opt(m.jerk_at_lockup_m_s3);
  j["vibration_torque_rms_Nm"] = Opt(m.vibration_torque_rms_Nm);
  j["vibration_accel_rms_m_s2"] = Opt(m.vibration_accel_rms_m_s2);
  j["final_vehicle_speed_m_s"] = m.final_vehicle_speed_m_s;
  j["max_tcu_phase"] = m.max_tcu_phase;
  j["tcu_fault_seen"] = m.tcu_fault_seen;
  j["first_fault_s"] = Opt(m.first_fault_s);
  for (int c = 0; c < 2; ++c) {
    const ClutchFigures& f = m.clutch[c];
    nlohmann::json cj;
    cj["friction_work_J"] = f.friction_work_J;
    cj["stick_slip_transitions"] = f.stick_slip_transitions;
    cj["breakaways_after_lockup"] = f.breakaways_after_lockup;
    cj["pressure_ripple_rms_Pa"] = f.pressure_ripple_rms_Pa;
    cj["peak_pressure_Pa"] = f.peak_pressure_Pa;
    cj["min_torque_Nm"] = f.min_torque_Nm;
    j[c == 0 ? "clutch1" : "clutch2"] = cj;
  }
  return j;
}

}  // namespace dct::sil
