// dct-mcu-record: records a closed-loop SIL scenario (a bench run: plant and firmware in one
// process) as a replay record for the target images (docs/porting.md).
//
//   dct-mcu-record --scenario sil/scenarios/launch_50_flat_two.toml --arithmetic float
//                  --out launch_float.rec
//
// Options are checked as the SIL programs check theirs (node_options.hpp), with their exit
// codes: 2 for a bad option or scenario, 3 when --out cannot be created, 1 when the run fails,
// 4 when the record cannot be written.
#include <cstdio>
#include <limits>
#include <string>

#include "app_common.hpp"
#include "dct/replay_host/record_file.hpp"
#include "dct/sil/record/record_launch.hpp"
#include "exit_codes.hpp"
#include "node_options.hpp"

namespace {

constexpr const char* kProgram = "dct-mcu-record";

int Run(int argc, char** argv) {
  namespace app = dct::sil::app;
  CLI::App cli{
      "dct-mcu-record: records a closed-loop launch for the Cortex-M replay (hal/replay "
      "format).\n"
      "Example: dct-mcu-record --scenario sil/scenarios/launch_50_flat_two.toml "
      "--arithmetic fixed --out launch_fixed.rec\n"
      "Exit codes: 0 ok, 1 run failed, 2 bad option or scenario, 3 cannot create --out, "
      "4 cannot write the record.",
      kProgram};
  dct::sil::RecordOptions options;
  std::string arithmetic = "float";
  cli.add_option("--scenario", options.scenario_path, "SIL scenario file (TOML)")
      ->check(app::NonEmpty());
  app::AddArithmeticOption(cli, arithmetic);
  cli.add_option("--out", options.out_path, "record file to write")->check(app::NonEmpty());
  cli.add_option("--duration", options.duration_s,
                 "simulated seconds to record (default 0: the scenario's duration)")
      ->check(app::FiniteRange(0.0, 600.0))
      ->capture_default_str();
  if (const auto code = app::ParseCommandLine(cli, kProgram, argc, argv)) return *code;
  if (!app::RequireOption(kProgram, "--scenario", options.scenario_path) ||
      !app::RequireOption(kProgram, "--out", options.out_path)) {
    return app::kExitUsage;
  }
  if (!app::LoadScenarioOrReport(kProgram, options.scenario_path)) return app::kExitUsage;
  if (!app::CheckOutputFile(kProgram, "--out", options.out_path)) return app::kExitCannotOpen;
  options.arithmetic = dct::replay::ArithmeticFromName(arithmetic);

  const dct::sil::RecordResult r = dct::sil::RecordLaunch(options);
  if (!r.ok) {
    std::fprintf(stderr, "%s: %s\n", kProgram, r.error.c_str());
    return r.write_failed ? app::kExitWriteFailed : app::kExitRunFailed;
  }
  std::printf(
      "%s: %u steps (%s), %llu frames on the bus, final phase %u%s, clutch 1 locked at %.3f s\n",
      options.out_path.c_str(), r.steps, arithmetic.c_str(),
      static_cast<unsigned long long>(r.frames_logged), r.final_phase,
      r.fault_latched ? " (fault latched)" : "", r.clutch1_lock_time_s);
  return app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return Run(argc, argv);
}
