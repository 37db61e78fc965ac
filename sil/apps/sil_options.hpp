#pragma once
// dct-sil's options (one typed structure), the checks that run before anything starts, and
// the two processes' options derived from them: every option means the same in-process
// (--inproc) and over a bus.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli11.hpp"
#include "dct/plant/params.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/sil/faults.hpp"
#include "dct/sil/scenario.hpp"
#include "dct/tcu/calibration.hpp"
#include "node_options.hpp"

namespace dct::sil::app {

struct SilOptions {
  std::string scenario_path;
  std::string out_dir;  // empty: results/<scenario name>-<local time>, a new folder
  bool force = false;   // allow an --out that holds an earlier run
  bool quiet = false;   // no summary, no progress (errors still go to stderr)
  bool progress = false;
  bool inproc = false;
  std::string bus = "default";
  std::string arithmetic = "float";
  std::vector<std::string> faults;
  bool realtime = false;
  bool corrupt_calibration = false;
  double timeout_s = 300.0;
  LockstepSettings lockstep;
  std::string record_path;
  std::string adaptation_in;   // the TCU's adaptation NV record to start from (--inproc)
  std::string adaptation_out;  // where to write it at the end of the run (--inproc)
  std::string key_file;        // SecOC keys; empty: generated, written to OUT/keys.txt
};

void AddSilOptions(CLI::App& cli, SilOptions& o);

// A run that passed every check: validated inputs, resolved bus and output folder.
struct SilPlan {
  SilOptions options;
  Scenario scenario;
  plant::PlantParams params;
  std::vector<FaultSpec> faults;
  tcu::CalibrationBlock calibration;
  std::string address;  // the resolved bus address; "inproc" with --inproc
  bool show_progress = false;
  std::vector<std::uint8_t> adaptation;  // --adaptation-in's record (empty: blank NV)
  secoc::KeyFile keys;                   // --key-file's keys, or this run's generated ones
  std::string key_file;                  // the file holding them (passed to dct-plant/-tcu)
};

// Checks everything a run needs before anything starts, in this order: options and input
// files (exit 2), the bus (opened once and closed; exit 3), --record-io's folder (exit 3),
// the output folder (refused when it holds an earlier run and --force is not given, exit 2;
// created, exit 3). On failure prints the reason naming the option and returns the code.
struct PlanOrExit {
  std::optional<SilPlan> plan;
  int exit_code = 0;
};
[[nodiscard]] PlanOrExit MakePlan(SilOptions o, bool bus_given);

[[nodiscard]] PlantOptions PlantOptionsFor(const SilPlan& plan);
[[nodiscard]] TcuOptions TcuOptionsFor(const SilPlan& plan, const std::string& metrics_path,
                                       const std::string& calibration_image);

}  // namespace dct::sil::app

namespace dct::sil::app {
// metrics.json "sil": how the run was made (bus, processes, arithmetic, options).
[[nodiscard]] nlohmann::json DescribeRun(const SilPlan& plan);
}  // namespace dct::sil::app
