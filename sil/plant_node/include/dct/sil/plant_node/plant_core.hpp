#pragma once
// The plant side of a run, independent of the transport and of any file: the scenario's
// driver and road, the plant model, its CAN side (PlantBridge) and fault injection. Loops
// (plant_runner.hpp) drive it tick by tick and hand its trace rows and the frames of both
// directions to observers (dct/sil/observer.hpp), which write the result files.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dct/hal/can_frame.hpp"
#include "dct/plant/plant.hpp"
#include "dct/sil/bridge/plant_bridge.hpp"
#include "dct/sil/comfort_metrics.hpp"
#include "dct/sil/faults.hpp"
#include "dct/sil/scenario.hpp"
#include "dct/sil/trace.hpp"

namespace dct::sil {

class PlantCore {
 public:
  // Null + error when the plant parameters are invalid or `keys` lacks the TCU's, the ECM's,
  // the ESP's or DCT_IO's SecOC key (PlantBridge).
  static std::unique_ptr<PlantCore> Create(Scenario scenario, const plant::PlantParams& params,
                                           std::vector<FaultSpec> faults,
                                           const secoc::KeyFile& keys, std::string& error);

  // The frames the plant sends for tick `tick` (state at tick * 1 ms), after fault
  // injection. lose_once: ids the fault injection wants kept off the wire once (lockstep).
  void BeginTick(std::uint64_t tick, std::vector<hal::CanFrame>& out,
                 std::vector<std::uint32_t>& lose_once);
  // SIGKILL or SIGSTOP when a process fault (kill, stop) is due at `tick`, else 0. The
  // dct-plant process loops raise it; in-process runs refuse such faults.
  [[nodiscard]] int ProcessSignalDue(std::uint64_t tick) { return faults_.ProcessSignalDue(tick); }
  // A TCU frame received during the tick.
  void OnTcuFrame(const hal::CanFrame& frame, std::uint64_t tick);
  // Applies the commands, returns the trace row for the tick and integrates 1 ms.
  TraceRow EndTick(std::uint64_t tick);

  // metrics.json's plant-side blocks: scenario, bridge, faults, plant (energy accounts).
  [[nodiscard]] nlohmann::json Summary() const;

  [[nodiscard]] std::uint64_t duration_ticks() const { return scenario_.duration_ticks(); }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] plant::EnergyAccounts energy() const { return plant_.energy(); }
  [[nodiscard]] const BridgeCounters& bridge_counters() const { return bridge_.counters(); }
  [[nodiscard]] const VehicleFacts& vehicle() const { return vehicle_; }

 private:
  PlantCore(Scenario scenario, const plant::PlantParams& params, plant::Plant plant,
            std::vector<FaultSpec> faults, const secoc::KeyFile& keys);
  [[nodiscard]] TraceRow MakeRow() const;

  Scenario scenario_;
  VehicleFacts vehicle_;
  plant::Plant plant_;
  PlantBridge bridge_;
  FaultInjector faults_;
  DriverSwitches switches_;
  plant::PlantInputs inputs_;
  std::uint64_t unsendable_ = 0;           // secured frames that could not be secured (not sent)
  std::vector<hal::CanFrame> tcu_frames_;  // the TCU's frames of the tick (forge, replay)
};

// metrics.json "tcu_last_state" from the plant's side: the TCU_STATUS phase, fault and
// diagnostic and the solenoid currents of the last trace row (null without rows).
[[nodiscard]] nlohmann::json TcuLastStateJson(const std::vector<TraceRow>& rows);

// metrics.json of a run: the core's Summary(), the launch and comfort figures of its trace
// rows, how many frames went to bus.log, `run` (mode, link counters, timing), its "outcome"
// (from run["outcome"]) and "tcu_last_state".

[[nodiscard]] nlohmann::json RunMetricsJson(const PlantCore& core,
                                            const std::vector<TraceRow>& rows,
                                            std::uint64_t frames_logged, const nlohmann::json& run);

// The plant's parameters for a scenario: DefaultParams() with the scenario's [plant]
// overrides (plant::ParamsFromToml names the bad field). Empty + error on failure.
[[nodiscard]] std::optional<plant::PlantParams> PlantParamsFor(const Scenario& scenario,
                                                               std::string& error);

}  // namespace dct::sil
