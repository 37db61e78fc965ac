#pragma once
// Records a closed-loop launch for the target replay (docs/porting.md): a bench run
// (dct/sil/bench) with the I/O recorder on, so the record holds every input the firmware
// received and every output it produced (hal/replay format), step 0 being Init().

#include <cstdint>
#include <string>
#include <vector>

#include "dct/replay/format.hpp"
#include "dct/sil/bench/bench.hpp"

namespace dct::sil {

struct RecordOptions {
  std::string scenario_path;  // a SIL scenario (sil/scenarios/*.toml)
  replay::Arithmetic arithmetic = replay::Arithmetic::kFloat;
  std::string out_path;             // the record file
  double duration_s = 0.0;          // 0: the scenario's duration
  std::vector<TesterFrame> tester;  // diagnostic requests during the launch (dct/sil/bench)
};

struct RecordResult {
  bool ok = false;
  std::string error;             // what went wrong, naming the file or the field
  bool write_failed = false;     // the run completed but the record could not be written
  std::uint32_t steps = 0;       // Poll() steps recorded (plus the Init step)
  std::uint8_t final_phase = 0;  // can::LaunchPhase at the end
  bool fault_latched = false;
  double clutch1_lock_time_s = -1.0;  // plant truth: first time clutch 1 locked, -1 never
  std::uint64_t frames_logged = 0;    // frames of both directions (bus.log lines)
};

[[nodiscard]] RecordResult RecordLaunch(const RecordOptions& options);

}  // namespace dct::sil
