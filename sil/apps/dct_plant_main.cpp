// dct-plant: the vehicle (plant model, engine ECU, sensors, driver) on a CAN bus. It drives
// simulated time: lockstep by default, or 1 kHz real time with --realtime. Writes
// trace.csv, bus.log and metrics.json into --out. SIGINT/SIGTERM end the run after the
// current tick with complete records (exit 5).
#include <cstdio>

#include "app_common.hpp"
#include "dct/hal_host/address.hpp"
#include "dct/sil/keys.hpp"
#include "dct/sil/plant_node/plant_runner.hpp"
#include "exit_codes.hpp"
#include "node_options.hpp"

namespace dct::sil {
namespace {

constexpr const char* kProgram = "dct-plant";

int Run(int argc, char** argv) {
  CLI::App cli{
      "dct-plant: the DCT vehicle model as the CAN peer of dct-tcu.\n"
      "Example: dct-plant --bus udp --scenario sil/scenarios/launch_50_flat_two.toml "
      "--out results/run\n"
      "Exit codes: 0 ok, 1 run failed, 2 bad option or input file, 3 cannot open bus or "
      "output, 4 cannot write results, 5 interrupted.",
      kProgram};
  app::PlantOptions o;
  app::AddPlantOptions(cli, o);
  if (const auto code = app::ParseCommandLine(cli, kProgram, argc, argv)) return *code;
  if (!app::RequireOption(kProgram, "--scenario", o.scenario_path) ||
      !app::RequireOption(kProgram, "--out", o.out_dir)) {
    return app::kExitUsage;
  }

  auto scenario = app::LoadScenarioOrReport(kProgram, o.scenario_path);
  if (!scenario) return app::kExitUsage;
  auto faults = app::ParseFaultsOrReport(kProgram, o.faults);
  if (!faults || !app::CheckFaultTimesOrReport(kProgram, *faults, *scenario)) {
    return app::kExitUsage;
  }
  for (const FaultSpec& f : *faults) {
    if (IsTcuProcessFault(f)) {
      std::fprintf(stderr, "%s: --fault %s: dct-tcu's own fault; give it to dct-tcu\n", kProgram,
                   f.text.c_str());
      return app::kExitUsage;
    }
  }
  std::string error;
  auto params = PlantParamsFor(*scenario, error);
  if (!params) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return app::kExitUsage;
  }
  if (!app::RequireOption(kProgram, "--key-file", o.key_file)) return app::kExitUsage;
  const auto keys = app::LoadKeysOrReport(kProgram, o.key_file);
  if (!keys) return app::kExitUsage;
  const auto address = app::ResolveBusOrReport(kProgram, o.bus);
  if (!address) return app::kExitUsage;
  hal_host::OpenedTransport t = hal_host::OpenTransport(*address, "plant");
  if (!t.transport) {
    std::fprintf(stderr, "%s: --bus %s: %s\n", kProgram, address->c_str(), t.error.c_str());
    return app::kExitCannotOpen;
  }
  PlantProcessConfig config{*scenario,   *params,    *faults,
                            *keys,       o.out_dir,  app::BusLogChannel(*address),
                            o.realtime,  o.progress, o.lockstep.ToLockstepOptions(),
                            &app::g_stop};
  app::InstallStopHandlers();
  const RunOutcome r = RunPlantProcess(config, *t.transport);
  if (!r.notice.empty()) {
    std::fprintf(stderr, "%s: %s (all in bus.log; counted in metrics.json run.lockstep)\n",
                 kProgram, r.notice.c_str());
  }
  if (r.code != app::kExitOk) {
    std::fprintf(stderr, "%s: %s\n", kProgram, r.message.c_str());
    return r.code;
  }
  return app::kExitOk;
}

}  // namespace
}  // namespace dct::sil

int main(int argc, char** argv) {
  return dct::sil::Run(argc, argv);
}
