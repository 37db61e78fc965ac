#pragma once
// The plant side's loops: lockstep over a transport (the plant drives simulated time, tick by
// tick, over the lockstep protocol), direct (the TCU stepper called in the same thread, no
// bus: the same ticks and frames in the same order) and real time (1 kHz on CLOCK_MONOTONIC).
// Every loop hands each frame (in bus order) and each trace row to the observers.

#include <atomic>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "dct/hal_host/transport.hpp"
#include "dct/sil/lockstep.hpp"
#include "dct/sil/observer.hpp"
#include "dct/sil/plant_node/plant_core.hpp"
#include "dct/sil/tcu_runner.hpp"

namespace dct::sil {

// metrics.json "outcome": how the run ended (docs/sil.md, "Outputs when a run ends early").
inline constexpr const char* kOutcomeCompleted = "completed";      // the scenario ran to its end
inline constexpr const char* kOutcomePeerLost = "peer lost";       // the other side went silent
inline constexpr const char* kOutcomeFault = "fault";              // the bench could not go on
inline constexpr const char* kOutcomeInterrupted = "interrupted";  // SIGINT/SIGTERM, --timeout

struct PlantRunResult {
  bool ok = true;
  bool stopped = false;     // the stop flag ended the run early
  bool peer_lost = false;   // lockstep: the TCU stopped answering (after its resends)
  nlohmann::json tcu_lost;  // lockstep: when it went silent and how long the plant ran on alone
  std::string error;
  nlohmann::json run;               // mode, link counters, wall time, real-time factor, pacing
  std::uint64_t frames_logged = 0;  // frames handed to the observers (bus.log lines)
};

// pump: in-process runs over a bus pass the TCU's service function (same thread).
// stop (optional, every loop): checked before every tick; when set the run ends there
// (ok = false, stopped, run["stopped"]) with every record complete up to that tick.
PlantRunResult RunPlantLockstep(PlantCore& core, hal_host::CanTransport& bus,
                                const LockstepOptions& options, const LockstepPlantLink::Pump& pump,
                                const Observers& observers,
                                const std::atomic<bool>* stop = nullptr);

// The TCU stepped directly once per tick. bus order and stamps are lockstep's (SIL_SYNC and
// SIL_ACK included), so bus.log and trace.csv are byte-identical to a lockstep run.
// lose:ID@T faults are a lockstep fault: without a wire there is nothing to lose.
PlantRunResult RunPlantDirect(PlantCore& core, TcuStepper& tcu, const Observers& observers,
                              const std::atomic<bool>* stop = nullptr);

PlantRunResult RunPlantRealtime(PlantCore& core, hal_host::CanTransport& bus,
                                const Observers& observers,
                                const std::atomic<bool>* stop = nullptr);

// The plant process of a two-process SIL (dct-plant): the core over `bus`, result files
// (trace.csv, bus.log, metrics.json) in out_dir, optional progress bar.
struct PlantProcessConfig {
  Scenario scenario;
  plant::PlantParams params;
  std::vector<FaultSpec> faults;
  secoc::KeyFile keys;  // SecOC keys (--key-file): TCU, ECM and ESP at least
  std::string out_dir;
  std::string bus_log_channel = "can0";
  bool realtime = false;
  bool progress = false;
  LockstepOptions lockstep;
  const std::atomic<bool>* stop = nullptr;  // SIGINT/SIGTERM: end after the current tick
};

// Exit status of a run: 0 ok, 1 the run failed, 3 it could not start, 4 a result file could
// not be written, 5 stopped; message says why (the codes of docs/sil.md, "Exit codes").
struct RunOutcome {
  int code = 0;
  std::string message;
  std::string notice;  // frames on the bus that were not the peer's (DescribeIntrusions)
};

[[nodiscard]] RunOutcome RunPlantProcess(const PlantProcessConfig& config,
                                         hal_host::CanTransport& bus);

}  // namespace dct::sil
