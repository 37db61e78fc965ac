// dct-calibration: makes the TCU's calibration image (the NV block a target is flashed with,
// read by dct-tcu --calibration) from a TOML calibration or a scenario's [tcu] table, and checks
// images. Bad input: a message naming the file and the fault, exit status 2.
// Exit codes: 0 ok, 2 bad option or input file (nothing written), 3 cannot write --output.
//   dct-calibration --toml cal.toml --output cal.bin
//   dct-calibration --scenario sil/scenarios/launch_50_flat_two.toml --output cal.bin
//   dct-calibration --check cal.bin
#include <CLI/CLI.hpp>

#include <cstdio>

#include "dct/calibration/image.hpp"
#include "dct/hal_host/input_file.hpp"
#include "dct/sil/scenario.hpp"

namespace {

constexpr const char* kProgram = "dct-calibration";
constexpr int kExitUsage = 2;
constexpr int kExitCannotWrite = 3;

int Fail(const std::string& error, int code = kExitUsage) {
  std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "dct-calibration: the TCU calibration image (NV block, docs/sil.md) from a TOML "
      "calibration or a scenario's [tcu] table; --check verifies an image.\n"
      "Exit codes: 0 ok, 2 bad option or input file (nothing written), 3 cannot write "
      "--output."};
  std::string toml_path;
  std::string scenario_path;
  std::string check_path;
  std::string output;
  auto* toml_opt = cli.add_option("--toml", toml_path, "TOML calibration (base, [parameters])");
  auto* scenario_opt =
      cli.add_option("--scenario", scenario_path, "scenario whose [tcu] table is the calibration")
          ->excludes(toml_opt);
  cli.add_option("--check", check_path, "check this image as the firmware would, print it")
      ->excludes(toml_opt)
      ->excludes(scenario_opt);
  cli.add_option("-o,--output", output, "image file to write");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(std::string(e.what()) + "\nRun with --help for the options.");
  }

  dct::calibration::Loaded cal;
  if (!check_path.empty()) {
    cal = dct::calibration::ReadImageFile(check_path);
  } else if (!toml_path.empty()) {
    cal = dct::calibration::ReadTomlFile(toml_path);
  } else if (!scenario_path.empty()) {
    if (const std::string why = dct::hal_host::InputFileProblem(scenario_path); !why.empty()) {
      return Fail(scenario_path + ": " + why);
    }
    const dct::sil::ScenarioResult s = dct::sil::LoadScenarioFile(scenario_path);
    if (!s.scenario) return Fail(s.error);
    cal = dct::calibration::FromOverrides(s.scenario->calibration,
                                          s.scenario->calibration_overrides, scenario_path);
  } else {
    return Fail("give --toml FILE, --scenario FILE or --check FILE (see --help)");
  }
  if (!cal.ok) return Fail(cal.error);
  if (!check_path.empty()) {
    for (std::size_t i = 0; i < dct::tcu::kParamCount; ++i) {
      const dct::tcu::ParamSpec& p = dct::tcu::kParamSpecs[i];
      std::printf("%s = %.9g  # %s\n", p.name, static_cast<double>(cal.block.values[i]), p.unit);
    }
    return 0;
  }
  if (output.empty()) return Fail("--output FILE is required to write the image");
  const std::string error = dct::calibration::WriteImageFile(output, cal.block);
  if (!error.empty()) return Fail(error, kExitCannotWrite);
  return 0;
}
