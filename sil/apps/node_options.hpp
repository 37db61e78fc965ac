#pragma once
// The typed options of the two SIL processes. Each option is declared once here: Add*Options
// gives the program's command line, ToArgs writes the command line that parses back to the
// same values (dct-sil starts the processes with it; tests/sil checks the round trip).

#include <string>
#include <vector>

#include "cli11.hpp"
#include "dct/sil/lockstep.hpp"

namespace dct::sil::app {

// --speed: slower than one 1 ms tick per wall second is a mistake, not a pace (1e-9 waits 11.6
// days a tick, and a tick's wait ends before SIGINT/SIGTERM is looked at); 0 means unpaced.
inline constexpr double kMinSpeed = 0.001;
inline constexpr double kMaxSpeed = 1e6;

// Lockstep link settings, the same in-process and over a bus.
struct LockstepSettings {
  double ack_timeout_ms = 50.0;     // wall time before a tick is resent
  int max_resends = 40;             // resends of one tick before the run fails
  double startup_timeout_s = 15.0;  // wait for the TCU's first answer
  double speed = 0.0;               // > 0: no faster than this many times real time

  [[nodiscard]] LockstepOptions ToLockstepOptions() const;
};

struct PlantOptions {
  std::string bus = "default";
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> faults;
  bool realtime = false;
  bool progress = false;
  std::string key_file;  // SecOC keys (required)
  LockstepSettings lockstep;
};

struct TcuOptions {
  std::string bus = "default";
  std::string arithmetic = "float";
  std::string calibration_image;  // empty: the firmware's default calibration
  std::string metrics_path;
  std::string record_path;
  bool realtime = false;
  bool corrupt_calibration = false;
  double idle_exit_s = 0.0;
  std::string key_file;             // SecOC keys; empty: none (the firmware latches KEY_STORE)
  std::vector<std::string> faults;  // kill:dct-tcu@T, stop:dct-tcu@T only
};

// Checks for option values, run on the text before it is converted. FiniteRange refuses NaN,
// infinities, trailing junk and values outside [lo, hi]; NonEmpty refuses "" (a path given
// as an empty string would silently mean the default or the current folder).
[[nodiscard]] CLI::Validator FiniteRange(double lo, double hi);
// The same, but 0 is allowed too, meaning zero_means (e.g. "as fast as possible").
[[nodiscard]] CLI::Validator ZeroOrFiniteRange(double lo, double hi, const std::string& zero_means);
[[nodiscard]] CLI::Validator NonEmpty();

// The options both dct-sil and the process share (same names, help and checks).
void AddBusOption(CLI::App& cli, std::string& bus);
void AddLockstepOptions(CLI::App& cli, LockstepSettings& s);
void AddArithmeticOption(CLI::App& cli, std::string& arithmetic);
void AddRecordIoOption(CLI::App& cli, std::string& path);
void AddCorruptCalibrationFlag(CLI::App& cli, bool& flag);
void AddFaultOption(CLI::App& cli, std::vector<std::string>& faults);
void AddKeyFileOption(CLI::App& cli, std::string& path, const std::string& help);

void AddPlantOptions(CLI::App& cli, PlantOptions& o);
void AddTcuOptions(CLI::App& cli, TcuOptions& o);

// The arguments (without the program name) that Add*Options parses back into `o`.
[[nodiscard]] std::vector<std::string> ToArgs(const PlantOptions& o);
[[nodiscard]] std::vector<std::string> ToArgs(const TcuOptions& o);

}  // namespace dct::sil::app
