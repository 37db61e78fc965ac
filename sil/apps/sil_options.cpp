#include "sil_options.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "app_common.hpp"
#include "dct/hal_host/address.hpp"
#include "dct/sil/keys.hpp"
#include "dct/sil/plant_node/plant_core.hpp"
#include "dct/sil/tcu/calibration_choice.hpp"
#include "dct/tcu/adaptation_nv.hpp"
#include "exit_codes.hpp"
#include "output_folder.hpp"

namespace dct::sil::app {
namespace {

constexpr const char* kProgram = "dct-sil";

PlanOrExit Fail(int code) {
  return {std::nullopt, code};
}

// The bus for two processes: resolved, not in-process, and openable right now.
int CheckBus(SilPlan& plan, bool bus_given) {
  const SilOptions& o = plan.options;
  if (o.inproc) {
    if (bus_given) {
      std::fprintf(stderr, "%s: --bus %s and --inproc: choose one (--inproc has its own bus)\n",
                   kProgram, o.bus.c_str());
      return kExitUsage;
    }
    plan.address = "inproc";
    return kExitOk;
  }
  const auto address = ResolveBusOrReport(kProgram, o.bus);
  if (!address) return kExitUsage;
  const hal_host::ParsedAddress parsed = hal_host::ParseAddress(*address);
  if (parsed.ok && parsed.address.kind == hal_host::TransportKind::kInproc) {
    std::fprintf(stderr,
                 "%s: --bus %s: an in-process bus cannot join two processes; use --inproc\n",
                 kProgram, o.bus.c_str());
    return kExitUsage;
  }
  // Opened once and closed: a bus that cannot open fails here, before any process starts.
  const hal_host::OpenedTransport probe = hal_host::OpenTransport(*address, "dct-sil");
  if (!probe.transport) {
    std::fprintf(stderr, "%s: --bus %s: %s\n", kProgram, address->c_str(), probe.error.c_str());
    return kExitCannotOpen;
  }
  plan.address = *address;
  return kExitOk;
}

int PrepareOutDir(SilOptions& o, const std::string& scenario_name) {
  if (o.out_dir.empty()) {
    o.out_dir = NewDefaultOutDir(scenario_name);
  } else if (HoldsEarlierRun(o.out_dir) && !o.force) {
    std::fprintf(stderr,
                 "%s: --out %s holds an earlier run; choose another folder, or --force to "
                 "overwrite it\n",
                 kProgram, o.out_dir.c_str());
    return kExitUsage;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec || access(o.out_dir.c_str(), W_OK) != 0) {
    std::fprintf(stderr, "%s: --out %s: cannot create output folder: %s\n", kProgram,
                 o.out_dir.c_str(), ec ? ec.message().c_str() : "not writable");
    return kExitCannotOpen;
  }
  return kExitOk;
}

}  // namespace

void AddSilOptions(CLI::App& cli, SilOptions& o) {
  cli.add_option("--scenario", o.scenario_path, "scenario file (docs/sil.md); required")
      ->check(NonEmpty());
  cli.add_option("--out", o.out_dir,
                 "output folder (default: a new folder results/<scenario name>-<YYYYMMDD-HHMMSS>"
                 " under the current folder); a folder holding an earlier run is refused "
                 "without --force")
      ->check(NonEmpty());
  cli.add_flag("--force", o.force, "allow --out to overwrite an earlier run");
  cli.add_flag("--quiet,-q", o.quiet, "print nothing but errors (no progress, no summary)");
  cli.add_flag("--progress", o.progress,
               "show simulated time while running (default: when stdout is a terminal)");
  AddBusOption(cli, o.bus);
  cli.add_flag("--inproc", o.inproc, "plant and TCU in this process on an in-process bus");
  cli.add_flag("--realtime", o.realtime, "1 kHz real time instead of lockstep");
  AddArithmeticOption(cli, o.arithmetic);
  AddFaultOption(cli, o.faults);
  AddCorruptCalibrationFlag(cli, o.corrupt_calibration);
  cli.add_option("--timeout", o.timeout_s,
                 "overall wall-time limit in seconds (then the run stops, exit 5)")
      ->check(FiniteRange(1.0, 86400.0))
      ->capture_default_str();
  AddLockstepOptions(cli, o.lockstep);
  AddRecordIoOption(cli, o.record_path);
  cli.add_option("--adaptation-in", o.adaptation_in,
                 "the TCU's adaptation NV record to start from, as --adaptation-out wrote it "
                 "(successive launches of one vehicle; --inproc only)");
  cli.add_option("--adaptation-out", o.adaptation_out,
                 "write the TCU's adaptation NV record at the end of the run (--inproc only)");
  AddKeyFileOption(cli, o.key_file,
                   "SecOC keys of TCU, ECM and ESP (docs/secoc.md); default: new random keys "
                   "for this run, written to OUT/keys.txt (give that file to repeat the run "
                   "bit for bit)");
}

namespace {
// --adaptation-in's record: a regular file of exactly tcu::kAdaptationBlockBytes bytes (its
// content is the firmware's to judge: a bad one falls back to the calibration).
[[nodiscard]] bool ReadAdaptationOrReport(const std::string& path, std::vector<std::uint8_t>& out) {
  if (!CheckInputFile(kProgram, "--adaptation-in", path, 4096)) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    std::fprintf(stderr, "%s: --adaptation-in %s: cannot open\n", kProgram, path.c_str());
    return false;
  }
  std::uint8_t buf[4096];
  const std::size_t n = std::fread(buf, 1, sizeof buf, f);
  std::fclose(f);
  if (n != tcu::kAdaptationBlockBytes) {
    std::fprintf(stderr, "%s: --adaptation-in %s: %zu bytes, an adaptation record is %zu\n",
                 kProgram, path.c_str(), n, tcu::kAdaptationBlockBytes);
    return false;
  }
  out.assign(buf, buf + n);
  return true;
}
}  // namespace

PlanOrExit MakePlan(SilOptions o, bool bus_given) {
  if (!RequireOption(kProgram, "--scenario", o.scenario_path)) return Fail(kExitUsage);
  auto scenario = LoadScenarioOrReport(kProgram, o.scenario_path);
  if (!scenario) return Fail(kExitUsage);
  auto faults = ParseFaultsOrReport(kProgram, o.faults);
  if (!faults || !CheckFaultTimesOrReport(kProgram, *faults, *scenario)) return Fail(kExitUsage);
  for (const FaultSpec& f : *faults) {
    if (o.inproc && IsProcessFault(f)) {
      std::fprintf(stderr,
                   "%s: --fault %s: kill and stop act on the dct-plant or dct-tcu process; they "
                   "need the two-process run over a bus (not --inproc)\n",
                   kProgram, f.text.c_str());
      return Fail(kExitUsage);
    }
  }
  std::string error;
  auto params = PlantParamsFor(*scenario, error);
  if (!params) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return Fail(kExitUsage);
  }
  const CalibrationChoice cal =
      ChooseCalibration(scenario->calibration, scenario->calibration_overrides);
  if (!cal.ok) {
    std::fprintf(stderr, "%s: %s: %s\n", kProgram, o.scenario_path.c_str(), cal.error.c_str());
    return Fail(kExitUsage);
  }
  SilPlan plan{o, *scenario, *params, *faults, cal.block, "", false, {}, {}, o.key_file};
  if (!o.key_file.empty()) {
    const auto keys = ReadKeyFile(o.key_file, error);
    if (!keys ||
        !HasKeysFor(*keys, {can::Node::kTcu, can::Node::kEcm, can::Node::kEsp, can::Node::kDctIo},
                    error)) {
      std::fprintf(stderr, "%s: --key-file %s\n", kProgram,
                   keys ? (o.key_file + ": no key for " + error).c_str() : error.c_str());
      return Fail(kExitUsage);
    }
    plan.keys = *keys;
  } else {
    plan.keys = GenerateKeys();
  }
  if ((!o.adaptation_in.empty() || !o.adaptation_out.empty()) && !o.inproc) {
    std::fprintf(stderr, "%s: --adaptation-in/--adaptation-out need --inproc\n", kProgram);
    return Fail(kExitUsage);
  }
  if (!o.adaptation_in.empty() && !ReadAdaptationOrReport(o.adaptation_in, plan.adaptation)) {
    return Fail(kExitUsage);
  }
  if (!o.adaptation_out.empty() &&
      !CheckOutputFile(kProgram, "--adaptation-out", o.adaptation_out)) {
    return Fail(kExitCannotOpen);
  }
  if (const int code = CheckBus(plan, bus_given); code != kExitOk) return Fail(code);
  if (!o.record_path.empty() && !CheckOutputFile(kProgram, "--record-io", o.record_path)) {
    return Fail(kExitCannotOpen);
  }
  if (const int code = PrepareOutDir(plan.options, scenario->name); code != kExitOk) {
    return Fail(code);
  }
  if (plan.key_file.empty()) {  // this run's keys, kept with its results
    plan.key_file = plan.options.out_dir + "/keys.txt";
    if (!WriteKeyFile(plan.key_file, plan.keys, error)) {
      std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
      return Fail(kExitCannotOpen);
    }
  }
  plan.show_progress = !o.quiet && (o.progress || isatty(STDOUT_FILENO) == 1);
  return {std::move(plan), kExitOk};
}

PlantOptions PlantOptionsFor(const SilPlan& plan) {
  const SilOptions& o = plan.options;
  PlantOptions p;
  p.bus = plan.address;
  p.scenario_path = o.scenario_path;
  p.out_dir = o.out_dir;
  for (const FaultSpec& f : plan.faults) {  // dct-tcu's own kill and stop are dct-tcu's
    if (!IsTcuProcessFault(f)) p.faults.push_back(f.text);
  }
  p.realtime = o.realtime;
  p.progress = plan.show_progress;
  p.lockstep = o.lockstep;
  p.key_file = plan.key_file;
  return p;
}

TcuOptions TcuOptionsFor(const SilPlan& plan, const std::string& metrics_path,
                         const std::string& calibration_image) {
  const SilOptions& o = plan.options;
  TcuOptions t;
  t.bus = plan.address;
  t.arithmetic = o.arithmetic;
  t.calibration_image = calibration_image;
  t.metrics_path = metrics_path;
  t.record_path = o.record_path;
  t.realtime = o.realtime;
  t.corrupt_calibration = o.corrupt_calibration;
  t.key_file = plan.key_file;
  for (const FaultSpec& f : plan.faults) {
    if (IsTcuProcessFault(f)) t.faults.push_back(f.text);
  }
  return t;
}

}  // namespace dct::sil::app

namespace dct::sil::app {

nlohmann::json DescribeRun(const SilPlan& plan) {
  const SilOptions& o = plan.options;
  return {{"inproc", o.inproc},
          {"processes", o.inproc ? 1 : 2},
          {"bus", plan.address},
          {"mode", o.realtime ? "realtime" : "lockstep"},
          {"arithmetic", o.arithmetic},
          {"faults", o.faults},
          {"corrupt_calibration", o.corrupt_calibration},
          {"ack_timeout_ms", o.lockstep.ack_timeout_ms},
          {"max_resends", o.lockstep.max_resends},
          {"startup_timeout_s", o.lockstep.startup_timeout_s},
          {"speed", o.lockstep.speed},
          {"timeout_s", o.timeout_s},
          {"record_io", o.record_path},
          {"key_file", plan.key_file}};
}

}  // namespace dct::sil::app
