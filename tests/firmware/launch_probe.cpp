// Development tool (not a test): runs one closed-loop launch on the bench and prints a trace
// every EVERY_MS. The driver is sil/scenarios/launch_50_flat_one.toml's with the pedal's final
// value, the grade and the mode replaced. Units and names are the SIL trace's (docs/sil.md):
// the pedal is a fraction (pedal_1), the grade in percent (road.grade_percent).
//   launch_probe PEDAL_1 GRADE_PERCENT MODE(1|2) ARITH(float|fixed) [EVERY_MS] [NAME=VALUE ...]
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dct/sil/bench/bench.hpp"
#include "dct/sil/launch_figures.hpp"
#include "dct/sil/tcu/calibration_choice.hpp"

namespace {

constexpr const char* kUsage =
    "usage: launch_probe PEDAL_1 GRADE_PERCENT MODE ARITH [EVERY_MS] [NAME=VALUE ...]\n"
    "  PEDAL_1        final pedal position, 0..1 (the scenario's driver.pedal)\n"
    "  GRADE_PERCENT  road grade in percent, -40..40 (the scenario's road.grade_percent)\n"
    "  MODE           1 (one_clutch) or 2 (two_clutch)\n"
    "  ARITH          float or fixed (the firmware build)\n"
    "  EVERY_MS       print every this many 1 ms ticks, 1..10000 (default 20)\n"
    "  NAME=VALUE     calibration overrides (docs/controller.md's parameter names)\n"
    "Columns: the SIL trace's names and units (docs/sil.md), space-separated; the TCU's\n"
    "throttle_request_1 is marked * when throttle_request_active_bool is set.\n"
    "Exit 0 ok, 1 the run failed, 2 bad argument.\n";

int Usage(const std::string& why) {
  std::fprintf(stderr, "launch_probe: %s\n%s", why.c_str(), kUsage);
  return 2;
}

// The whole text as a finite number in [lo, hi], or empty.
std::optional<double> Number(const char* text, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < lo || v > hi) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dct::sil;
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc < 5) return Usage("needs at least 4 arguments");
  const auto pedal_1 = Number(argv[1], 0.0, 1.0);
  if (!pedal_1) return Usage(std::string("PEDAL_1 '") + argv[1] + "' is not a number in 0..1");
  const auto grade_percent = Number(argv[2], -40.0, 40.0);
  if (!grade_percent) {
    return Usage(std::string("GRADE_PERCENT '") + argv[2] + "' is not a number in -40..40");
  }
  if (std::strcmp(argv[3], "1") != 0 && std::strcmp(argv[3], "2") != 0) {
    return Usage(std::string("MODE '") + argv[3] + "' is not 1 or 2");
  }
  if (std::strcmp(argv[4], "float") != 0 && std::strcmp(argv[4], "fixed") != 0) {
    return Usage(std::string("ARITH '") + argv[4] + "' is not float or fixed");
  }
  const auto every_ms = argc > 5 ? Number(argv[5], 1.0, 10000.0) : std::optional<double>(20.0);
  if (!every_ms || *every_ms != std::floor(*every_ms)) {
    return Usage(std::string("EVERY_MS '") + argv[5] + "' is not a whole number in 1..10000");
  }
  std::vector<std::pair<std::string, double>> overrides;
  for (int a = 6; a < argc; ++a) {  // NAME=VALUE calibration overrides
    const char* eq = std::strchr(argv[a], '=');
    const auto value = eq == nullptr ? std::nullopt : Number(eq + 1, -HUGE_VAL, HUGE_VAL);
    if (!value) return Usage(std::string("expected NAME=VALUE (a finite number): ") + argv[a]);
    overrides.emplace_back(std::string(argv[a], static_cast<std::size_t>(eq - argv[a])), *value);
  }
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/launch_50_flat_one.toml", error);
  if (!launch) {
    std::fprintf(stderr, "launch_probe: %s\n", error.c_str());
    return 2;
  }
  Scenario& s = launch->scenario;
  std::vector<Profile::Point> pedal = s.pedal.points();
  pedal.back().value = *pedal_1;
  s.pedal = Profile(pedal);
  s.road_grade = *grade_percent / 100.0;  // the scenario holds rise over run
  s.launch_mode = std::strcmp(argv[3], "2") == 0 ? LaunchMode::kTwoClutch : LaunchMode::kOneClutch;
  launch->arithmetic = std::strcmp(argv[4], "fixed") == 0 ? Arithmetic::kFixed : Arithmetic::kFloat;
  const auto every = static_cast<std::size_t>(*every_ms);
  const CalibrationChoice cal = ChooseCalibration("default", overrides);
  if (!cal.ok) {
    std::fprintf(stderr, "launch_probe: calibration rejected: %s\n", cal.error.c_str());
    return 2;
  }
  launch->calibration = cal.block;
  const LaunchResult r = RunLaunch(*launch);
  if (!r.ok) {
    std::fprintf(stderr, "launch_probe: %s\n", r.error.c_str());
    return 1;
  }
  std::printf(
      "time_s tcu_phase_enum engine_speed_rad_s drum_speed_rad_s hub1_speed_rad_s "
      "hub2_speed_rad_s vehicle_speed_m_s vehicle_accel_m_s2 jerk_m_s3 clutch1_pressure_Pa "
      "clutch2_pressure_Pa clutch1_torque_Nm clutch2_torque_Nm tcu_clutch1_torque_target_Nm "
      "tcu_clutch2_torque_target_Nm throttle_request_1 throttle_1 solenoid1_current_A "
      "solenoid2_current_A engine_torque_Nm\n");
  for (std::size_t i = 0; i < r.rows.size(); i += every) {
    const TraceRow& p = r.rows[i];
    const TcuProbe& q = r.tcu[i];
    std::printf(
        "%.3f %d %5.1f %5.1f %5.1f %5.1f %5.2f %5.2f %6.1f %6.0f %6.0f %5.1f %5.1f %5.1f %5.1f "
        "%4.2f%c %4.2f %5.3f %5.3f %5.1f\n",
        p.time_s, q.phase, p.engine_speed_rad_s, p.drum_speed_rad_s, p.hub1_speed_rad_s,
        p.hub2_speed_rad_s, p.vehicle_speed_m_s, p.vehicle_accel_m_s2, p.jerk_m_s3,
        p.clutch1_pressure_Pa, p.clutch2_pressure_Pa, p.clutch1_torque_Nm, p.clutch2_torque_Nm,
        q.clutch_torque_target_Nm[0], q.clutch_torque_target_Nm[1], q.throttle_request,
        q.throttle_request_active ? '*' : ' ', p.throttle, p.solenoid1_current_A,
        p.solenoid2_current_A, p.engine_torque_Nm);
  }
  const LaunchFigures f = ComputeLaunchFigures(s, r.rows, r.tcu);
  std::printf(
      "locked=%d lock_time=%.3f min_engine=%.1f peak_jerk=%.2f raw_jerk=%.1f W1=%.0f W2=%.0f "
      "min_T2=%.2f thr_step=%.4f v_end=%.2f fault=%d diag=0x%02x phase=%d\n",
      f.locked, f.lock_time_s, f.min_engine_rad_s, f.peak_jerk_m_s3, f.peak_raw_jerk_m_s3,
      r.metrics["plant"]["clutch1_friction_J"].get<double>(),
      r.metrics["plant"]["clutch2_friction_J"].get<double>(), f.min_clutch2_torque_Nm,
      f.max_throttle_step, f.final_speed_m_s, f.fault, f.diagnostic, f.final_phase);
  return 0;
}
