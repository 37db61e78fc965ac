#pragma once
// The one bench: a launch of the real firmware against the real plant in one process. The
// plant core (file-free) and the TCU stepper (the firmware on the SIL board, float or fixed
// point) meet only in catalogue CAN frames, one 1 ms tick at a time, over a link that is
// direct (the stepper called in the plant's thread) or the lockstep protocol over the
// in-process bus (as two processes would run it); real time runs them in two threads.
// Observers (dct/sil/observer.hpp) watch it: result files, progress, anything a test wants.
// The I/O recorder (Launch::record_path) records the firmware's HAL calls for the replay.
//
//   std::string error;
//   auto launch = LoadLaunch("sil/scenarios/launch_50_flat_two.toml", error);
//   LaunchResult r = RunLaunch(*launch);              // r.rows, r.tcu, r.metrics

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dct/plant/plant.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/sil/faults.hpp"
#include "dct/sil/keys.hpp"
#include "dct/sil/lockstep.hpp"
#include "dct/sil/observer.hpp"
#include "dct/sil/plant_node/plant_runner.hpp"
#include "dct/sil/scenario.hpp"
#include "dct/sil/tcu/firmware_stepper.hpp"
#include "dct/sil/tcu_runner.hpp"
#include "dct/sil/trace.hpp"
#include "dct/tcu/calibration.hpp"

namespace dct::sil {

enum class Link : std::uint8_t {
  kDirect,          // the TCU stepped in the plant's thread, no bus
  kInprocLockstep,  // the lockstep protocol over the in-process bus
  kInprocRealtime,  // 1 kHz wall time, plant and TCU in two threads on the in-process bus
};

// A frame a diagnostic tester puts on the bus for the TCU at the start of tick `tick` (before
// that tick's Poll, after the plant's frames): a scripted UDS session during a launch.
struct TesterFrame {
  std::uint64_t tick = 0;
  hal::CanFrame frame;
};

struct Launch {
  Scenario scenario;
  plant::PlantParams params = plant::DefaultParams();
  tcu::CalibrationBlock calibration = tcu::DefaultCalibration();
  Arithmetic arithmetic = Arithmetic::kFloat;
  std::vector<FaultSpec> faults;
  bool corrupt_calibration = false;      // flips a byte of the stored block (the CRC check)
  std::string record_path;               // non-empty: the I/O recorder writes this file
  std::vector<std::uint8_t> adaptation;  // the TCU's adaptation NV record (empty: blank)
  std::vector<TesterFrame> tester;       // diagnostic requests to the TCU, in tick order
  secoc::KeyFile keys = GenerateKeys();  // SecOC keys of every node (random per Launch)
  Link link = Link::kDirect;
  LockstepOptions lockstep;      // kInprocLockstep (pacing: max_speed)
  nlohmann::json metrics_extra;  // blocks merged into metrics.json (dct-sil's "sil" block)
  const std::atomic<bool>* stop = nullptr;  // set: the run ends after the current tick
};

struct LaunchResult {
  bool ok = false;              // the run completed (the firmware may still be in safe state)
  bool started = false;         // false: the plant core could not be made (error says why)
  bool stopped = false;         // Launch::stop ended the run early
  std::string error;            // why not
  std::string write_error;      // an observer could not write its file
  std::string record_error;     // the I/O recorder could not write Launch::record_path
  bool calibration_ok = false;  // Init() accepted the calibration block
  std::vector<TraceRow> rows;   // one per tick
  std::vector<TcuProbe> tcu;    // the firmware's own view after each step
  nlohmann::json metrics;       // metrics.json: plant, launch, comfort, run, tcu
};

// A scenario file with its plant parameters ([plant]) and calibration ([tcu]); empty +
// error naming the file and field when something is wrong.
[[nodiscard]] std::optional<Launch> LoadLaunch(const std::string& scenario_path,
                                               std::string& error);

[[nodiscard]] LaunchResult RunLaunch(const Launch& launch, const Observers& observers = {});

}  // namespace dct::sil
