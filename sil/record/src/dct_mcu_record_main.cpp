// dct-mcu-record: records a closed-loop SIL scenario (a bench run: plant and firmware in one
// process) as a replay record for the target images (docs/porting.md).
//
//   dct-mcu-record --scenario sil/scenarios/launch_50_flat_two.toml --arithmetic float
//                  --out launch_float.rec

#include <CLI/CLI.hpp>
#include <cstdio>

#include "dct/replay_host/record_file.hpp"
#include "dct/sil/record/record_launch.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"Record a closed-loop launch for the Cortex-M replay (hal/replay format)"};
  dct::sil::RecordOptions options;
  std::string arithmetic = "float";
  cli.add_option("--scenario", options.scenario_path, "SIL scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cli.add_option("--arithmetic", arithmetic, "firmware build to record: float or fixed")
      ->check(CLI::IsMember({"float", "fixed"}));
  cli.add_option("--out", options.out_path, "record file to write")->required();
  cli.add_option("--duration", options.duration_s, "simulated seconds (default: scenario's)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(cli, argc, argv);
  options.arithmetic = dct::replay::ArithmeticFromName(arithmetic);

  const dct::sil::RecordResult r = dct::sil::RecordLaunch(options);
  if (!r.ok) {
    std::fprintf(stderr, "dct-mcu-record: %s\n", r.error.c_str());
    return 1;
  }
  std::printf(
      "%s: %u steps (%s), %llu frames on the bus, final phase %u%s, clutch 1 locked at %.3f s\n",
      options.out_path.c_str(), r.steps, arithmetic.c_str(),
      static_cast<unsigned long long>(r.frames_logged), r.final_phase,
      r.fault_latched ? " (fault latched)" : "", r.clutch1_lock_time_s);
  return 0;
}
