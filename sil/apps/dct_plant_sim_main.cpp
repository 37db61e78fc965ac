// dct-plant-sim: the plant alone, driven by a scenario's [open_loop] actuator profiles (the
// SIL's scenario format, docs/sil.md); writes DIR/trace.csv.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>

#include "dct/hal_host/input_file.hpp"
#include "dct/plant/hydraulic_circuit.hpp"
#include "dct/plant/linear_model.hpp"
#include "dct/plant/param_table.hpp"
#include "dct/plant/plant.hpp"
#include "dct/sil/plant_node/plant_core.hpp"
#include "dct/sil/scenario.hpp"

namespace {

using dct::plant::PlantOutputs;

// The SIL trace's vocabulary (docs/sil.md): unit in the name, _1 dimensionless, _enum codes;
// solenoidN_current_A is the commanded current (as in the SIL), _coil_ the coil's own.
constexpr const char* kHeader =
    "time_s,engine_speed_rad_s,drum_speed_rad_s,hub1_speed_rad_s,hub2_speed_rad_s,"
    "output_shaft_speed_rad_s,wheel_speed_rad_s,vehicle_speed_m_s,vehicle_accel_m_s2,jerk_m_s3,"
    "clutch1_pressure_Pa,clutch2_pressure_Pa,clutch1_torque_Nm,clutch2_torque_Nm,"
    "clutch1_slip_rad_s,clutch2_slip_rad_s,clutch1_state_enum,clutch2_state_enum,throttle_1,"
    "pedal_1,engine_torque_Nm,solenoid1_current_A,solenoid2_current_A,"
    "solenoid1_coil_current_A,solenoid2_coil_current_A,line_pressure_Pa,brake_torque_Nm,"
    "clutch1_temperature_C,clutch2_temperature_C\n";

void WriteRow(std::FILE* f, const PlantOutputs& o, const dct::plant::PlantInputs& in) {
  std::fprintf(f,
               "%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
               "%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
               o.time_s, o.engine_speed_rad_s, o.drum_speed_rad_s, o.input_shaft1_speed_rad_s,
               o.input_shaft2_speed_rad_s, o.output_shaft_speed_rad_s, o.wheel_speed_rad_s,
               o.vehicle_speed_m_s, o.vehicle_accel_m_s2, o.jerk_m_s3, o.clutch1_pressure_Pa,
               o.clutch2_pressure_Pa, o.clutch1_torque_Nm, o.clutch2_torque_Nm,
               o.clutch1_slip_rad_s, o.clutch2_slip_rad_s, static_cast<int>(o.clutch1_state),
               static_cast<int>(o.clutch2_state), o.throttle_position, in.pedal_position,
               o.engine_torque_Nm, in.solenoid1_current_A, in.solenoid2_current_A,
               o.solenoid1_coil_current_A, o.solenoid2_coil_current_A, o.line_pressure_Pa,
               o.brake_torque_Nm, o.clutch1_temperature_C, o.clutch2_temperature_C);
}

// The plant's inputs at time t: the driver and the road of the scenario, the actuators of its
// [open_loop] table.
dct::plant::PlantInputs InputsAt(const dct::sil::Scenario& s, const dct::sil::OpenLoop& o,
                                 double t) {
  dct::plant::PlantInputs in;
  in.pedal_position = s.pedal.At(t);
  in.brake_torque_Nm = s.brake_torque_Nm.At(t);
  in.road_grade = s.road_grade;
  in.throttle_request = o.throttle_request.At(t);
  in.throttle_request_active = o.throttle_request_active;
  in.solenoid1_current_A = o.clutch1_current_A.At(t);
  in.solenoid2_current_A = o.clutch2_current_A.At(t);
  return in;
}

// base with the overrides of --params applied (none when the option is empty).
std::optional<dct::plant::PlantParams> WithOverrides(const dct::plant::PlantParams& base,
                                                     const std::string& params_file) {
  if (params_file.empty()) return base;
  auto r = dct::plant::ParamsFromTomlFile(params_file, base);
  if (!r) {
    std::fprintf(stderr, "dct-plant-sim: --params: %s\n", r.error().c_str());
    return std::nullopt;
  }
  return r.value();
}

int PrintVfsCurve(const dct::plant::PlantParams& p) {
  std::printf("| current (A) | steady clutch pressure (Pa) |\n|---|---|\n");
  constexpr int kPoints = 24;  // 0 .. 1.15 A in 0.05 A steps
  constexpr double kStep_A = 0.05;
  for (int i = 0; i < kPoints; ++i) {
    const double current = i * kStep_A;
    std::printf("| %.2f | %.0f |\n", current, dct::plant::SteadyStatePressure_Pa(p, current));
  }
  return 0;
}

// Damped modes with tyre slip, clutch 1 locked in 1st, at a few vehicle speeds (Markdown).
int PrintModes(const dct::plant::PlantParams& p) {
  constexpr double kSpeeds_m_s[] = {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0};
  std::printf("| speed (m/s) | modes: natural frequency (Hz) / damping ratio |\n|---|---|\n");
  for (double v : kSpeeds_m_s) {
    std::printf("| %.1f |", v);
    for (const auto& m : dct::plant::DampedModes(p, true, false, v)) {
      std::printf(" %.3f / %.3f", m.natural_Hz, m.damping_ratio);
    }
    std::printf(" |\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dct-plant-sim: the 13-body DCT plant alone, driven by a scenario's [open_loop] actuator\n"
      "profiles (the SIL's scenario format, docs/sil.md).\n"
      "Writes OUT/trace.csv (units in the column names). See docs/plant-model.md.\n"
      "Exit codes: 0 ok, 2 bad option or input file (nothing written), 3 cannot create "
      "OUT/trace.csv, 4 writing it failed."};
  std::string scenario_path, out_dir, params_file;
  bool print_params = false, vfs_curve = false, modes = false, force = false;
  app.add_option("--scenario", scenario_path, "scenario TOML file with an [open_loop] table")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir,
                 "output directory (created); one that holds a trace.csv is refused without "
                 "--force");
  app.add_flag("--force", force, "overwrite the trace.csv of an earlier run in --out");
  app.add_flag("--print-params", print_params, "print the parameter table (Markdown) and exit");
  app.add_flag("--vfs-curve", vfs_curve,
               "print the steady-state pressure vs current table (Markdown) and exit");
  app.add_flag("--modes", modes,
               "print the damped driveline modes with tyre slip vs vehicle speed and exit");
  app.add_option("--params", params_file,
                 "parameter overrides TOML (tables as in docs/plant-model.md, no 'plant.' prefix)"
                 " for a --scenario run (applied after the scenario's [plant] tables),"
                 " --vfs-curve and --modes")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dct-plant-sim: %s\nRun with --help for the options.\n", e.what());
    return 2;
  }
  for (const auto& [option, path] :
       {std::pair{"--scenario", scenario_path}, std::pair{"--params", params_file}}) {
    if (path.empty()) continue;
    if (const std::string why = dct::hal_host::InputFileProblem(path); !why.empty()) {
      std::fprintf(stderr, "dct-plant-sim: %s %s: %s\n", option, path.c_str(), why.c_str());
      return 2;
    }
  }

  if (print_params) {
    if (!params_file.empty()) {
      std::fprintf(stderr,
                   "dct-plant-sim: --params does not apply to --print-params (the table"
                   " lists the defaults and ranges)\n");
      return 2;
    }
    std::fputs(dct::plant::ParameterTableMarkdown().c_str(), stdout);
    return 0;
  }
  if (vfs_curve || modes) {
    const auto p = WithOverrides(dct::plant::DefaultParams(), params_file);
    if (!p) return 2;
    return vfs_curve ? PrintVfsCurve(*p) : PrintModes(*p);
  }
  if (scenario_path.empty() || out_dir.empty()) {
    std::fprintf(stderr, "dct-plant-sim: --scenario FILE and --out DIR are required\n%s",
                 app.help().c_str());
    return 2;
  }
  const dct::sil::ScenarioResult loaded = dct::sil::LoadScenarioFile(scenario_path);
  if (!loaded.scenario) {
    std::fprintf(stderr, "dct-plant-sim: %s\n", loaded.error.c_str());
    return 2;
  }
  const dct::sil::Scenario& s = *loaded.scenario;
  if (!s.open_loop) {
    std::fprintf(stderr,
                 "dct-plant-sim: %s: open_loop: missing table [open_loop] (the actuator profiles"
                 " that stand in for the TCU, at least open_loop.clutch1_current_A); a scenario"
                 " without one runs closed loop with dct-sil\n",
                 scenario_path.c_str());
    return 2;
  }
  const dct::sil::OpenLoop& open_loop = *s.open_loop;
  std::string params_error;
  const std::optional<dct::plant::PlantParams> scenario_params =
      dct::sil::PlantParamsFor(s, params_error);
  if (!scenario_params) {
    std::fprintf(stderr, "dct-plant-sim: %s\n", params_error.c_str());
    return 2;
  }
  const auto params = WithOverrides(*scenario_params, params_file);
  if (!params) return 2;
  const std::string trace_path = (std::filesystem::path(out_dir) / "trace.csv").string();
  std::error_code ec;
  if (std::filesystem::exists(trace_path, ec) && !force) {
    std::fprintf(stderr,
                 "dct-plant-sim: --out %s holds an earlier run (trace.csv); choose another "
                 "folder, or --force to overwrite it\n",
                 out_dir.c_str());
    return 2;
  }
  std::filesystem::create_directories(out_dir, ec);
  std::FILE* f = std::fopen(trace_path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "dct-plant-sim: cannot write %s\n", trace_path.c_str());
    return 3;
  }
  std::fputs(kHeader, f);
  dct::plant::Plant plant(*params);
  const long periods = std::lround(s.duration_s / dct::plant::kExchangePeriod_s);
  for (long n = 0; n < periods; ++n) {
    const dct::plant::PlantInputs in =
        InputsAt(s, open_loop, static_cast<double>(n) * dct::plant::kExchangePeriod_s);
    const PlantOutputs& o = plant.Advance(in);
    if ((n + 1) % open_loop.output_every_ms == 0) WriteRow(f, o, in);
  }
  const bool ok = std::fclose(f) == 0;
  const auto e = plant.energy();
  const auto& o = plant.outputs();
  std::printf(
      "dct-plant-sim: %.3f s simulated -> %s\n  vehicle %.2f m/s, engine %.1f rad/s, clutch1 "
      "locks %u, breakaways %u\n  energy: engine %.1f J, clutch1 friction %.1f J, clutch2 "
      "friction %.1f J, residual %.3g J\n",
      o.time_s, trace_path.c_str(), o.vehicle_speed_m_s, o.engine_speed_rad_s,
      o.clutch1_lock_events, o.clutch1_breakaway_events, e.engine_work_J, e.clutch1_friction_J,
      e.clutch2_friction_J, e.Residual_J());
  if (!ok) {
    std::fprintf(stderr, "dct-plant-sim: error writing %s\n", trace_path.c_str());
    return 4;
  }
  return 0;
}
