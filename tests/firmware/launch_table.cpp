// Prints issue 11's targets against what one strategy measures on the 12 standard launches,
// a 70 % launch on 5 % and the two judder launches (sil/scenarios on the bench, float build,
// sil/core metrics):
//   launch_table [0|1] [Name=value ...] [--torque-estimate-bias=B] [--hill-hold=0|1]
//     0 paper baseline, 1 comfort (default); calibration overrides; B: the plant ECU's torque
//     estimate off by this fraction (docs/plant-model.md section 4), e.g. -0.1; --hill-hold:
//     the ESP's hill-hold off or on (docs/plant-model.md section 17; default: the scenario's);
//     overrides
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "launch_targets.hpp"

namespace {

constexpr const char* kUsage =
    "launch_table: issue 11's targets against one strategy on the 12 standard launches, a 70 %\n"
    "launch on a 5 % grade and the two judder launches (float build, the SIL's metrics).\n"
    "usage: launch_table [0|1] [Name=value ...] [--torque-estimate-bias=B] [--hill-hold=0|1]\n"
    "  0 paper baseline, 1 comfort (default)\n"
    "  Name=value              a calibration override (docs/controller.md names them)\n"
    "  --torque-estimate-bias=B  the plant ECU's torque estimate off by the fraction B\n"
    "                          (-0.5 < B < 0.5, e.g. -0.1)\n"
    "  --hill-hold=0|1         the plant ESP's hill-hold off / on (default: as the scenario)\n"
    "Exit codes: 0 table printed, 2 bad argument or rejected calibration.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace dct::tcu;
  using namespace dct::tcu::test;
  if (argc > 1 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc > 1 && std::strcmp(argv[1], "0") != 0 && std::strcmp(argv[1], "1") != 0) {
    std::fprintf(stderr, "launch_table: the strategy is 0 or 1, got '%s'\n%s", argv[1], kUsage);
    return 2;
  }
  const auto strategy = static_cast<Strategy>(argc > 1 ? std::atoi(argv[1]) : 1);
  CalibrationBlock calibration = WithStrategy(strategy);
  double bias = 0.0;
  int hill_hold = -1;  // -1: as the scenario
  constexpr const char* kBias = "--torque-estimate-bias=";
  constexpr const char* kHillHold = "--hill-hold=";
  for (int a = 2; a < argc; ++a) {  // NAME=VALUE calibration overrides (tuning)
    if (std::strncmp(argv[a], kHillHold, std::strlen(kHillHold)) == 0) {
      const char* v = argv[a] + std::strlen(kHillHold);
      if (std::strcmp(v, "0") != 0 && std::strcmp(v, "1") != 0) {
        std::fprintf(stderr, "bad %s (0 or 1)\n", argv[a]);
        return 2;
      }
      hill_hold = *v - '0';
      continue;
    }
    if (std::strncmp(argv[a], kBias, std::strlen(kBias)) == 0) {
      char* end = nullptr;
      bias = std::strtod(argv[a] + std::strlen(kBias), &end);
      if (end == argv[a] + std::strlen(kBias) || *end != '\0' || !(bias > -0.5 && bias < 0.5)) {
        std::fprintf(stderr, "bad %s (a fraction in -0.5 .. 0.5)\n", argv[a]);
        return 2;
      }
      continue;
    }
    const char* eq = std::strchr(argv[a], '=');
    const auto length = eq == nullptr ? 0U : static_cast<std::size_t>(eq - argv[a]);
    bool found = false;
    for (std::size_t i = 0; eq != nullptr && i < kParamCount; ++i) {
      if (std::strlen(kParamSpecs[i].name) == length &&
          std::strncmp(kParamSpecs[i].name, argv[a], length) == 0) {
        calibration.values[i] = static_cast<float>(std::atof(eq + 1));
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "unknown parameter %s\n", argv[a]);
      return 2;
    }
  }
  if (ValidateCalibration(calibration) != Diagnostic::kNone) {
    std::fprintf(stderr, "calibration rejected (diagnostic 0x%02x)\n",
                 static_cast<unsigned>(ValidateCalibration(calibration)));
    return 2;
  }
  std::printf(
      "| case | peak jerk m/s^3 | RMS jerk | p2p m/s^2 | zeta | W/KE | delay s | lock s | "
      "min engine rad/s | slip->lock c1/c2 | p RMS err kPa "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Row {
    const char* scenario;  // sil/scenarios/<scenario>.toml
    const char* name;
    double pedal = -1.0;  // >= 0: the scenario's final pedal replaced
    double grade = -1.0;  // >= 0: the scenario's road grade replaced
  };
  const Row rows[] = {
      {"launch_30_flat_one", "30_flat_one"},
      {"launch_30_flat_two", "30_flat_two"},
      {"launch_30_grade10_one", "30_grade10_one"},
      {"launch_30_grade10_two", "30_grade10_two"},
      {"launch_50_flat_one", "50_flat_one"},
      {"launch_50_flat_two", "50_flat_two"},
      {"launch_50_grade10_one", "50_grade10_one"},
      {"launch_50_grade10_two", "50_grade10_two"},
      {"launch_100_flat_one", "100_flat_one"},
      {"launch_100_flat_two", "100_flat_two"},
      {"launch_100_grade10_one", "100_grade10_one"},
      {"launch_100_grade10_two", "100_grade10_two"},
      {"launch_50_grade10_one", "70_grade5_one", 0.7, 0.05},
      {"judder_50_flat_one", "judder_50_flat_one"},
      {"judder_50_flat_two", "judder_50_flat_two"},
  };
  for (const Row& row : rows) {
    dct::sil::Launch launch = StandardLaunch(row.scenario, calibration);
    if (row.pedal >= 0.0) {
      std::vector<dct::sil::Profile::Point> points = launch.scenario.pedal.points();
      points.back().value = row.pedal;
      launch.scenario.pedal = dct::sil::Profile(points);
    }
    if (row.grade >= 0.0) launch.scenario.road_grade = row.grade;
    launch.params.engine.torque_estimate_bias_fraction = bias;
    if (hill_hold >= 0) launch.params.hill_hold.enabled = hill_hold == 1;
    const LaunchFigures f = MeasureLaunch(launch);
    const auto& c = f.comfort;
    std::printf("| %s | %.1f | %.2f | %.3f | %.3f | %.2f | %.3f | %.3f | %.1f | %d/%d | %.1f |\n",
                row.name, c.peak_jerk_filtered_m_s3, c.rms_jerk_filtered_m_s3,
                c.post_lockup_accel_p2p_m_s2.value_or(-1),
                c.shuffle ? c.shuffle->damping_ratio : -1,
                c.friction_work_per_kinetic_energy.value_or(-1), c.response_delay_s.value_or(-1),
                c.time_to_lockup_s.value_or(-1), f.min_engine_rad_s, c.slip_to_lock_transitions[0],
                c.slip_to_lock_transitions[1], f.pressure_rms_error_Pa / 1000.0);
  }
  return 0;
}
