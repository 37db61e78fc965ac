#pragma once
// A scenario: what the driver does, the road, the launch mode, how long to run, plant
// parameter overrides and which calibration the TCU uses; for a run of the plant alone
// (dct-plant-sim) also the actuator profiles that stand in for the TCU. The one scenario
// model of the project. Loaded from TOML (format in
// docs/sil.md); every error names the offending field, e.g.
//   "scenario.toml: driver.pedal[2]: time 0.4 s is not after the previous point (0.5 s)".

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "dct/can/values.hpp"
#include "dct/plant/profile.hpp"

namespace dct::sil {

// The driver's launch-mode switch (VEHICLE_STATUS.LaunchModeRequest), defined in the catalogue.
using LaunchMode = can::LaunchMode;

[[nodiscard]] const char* ToString(LaunchMode mode);

// The driver's pedal and brake over time: the plant's one profile type.
using Profile = plant::Profile;

// [open_loop]: what drives the actuators when no TCU does (dct-plant-sim, the plant alone).
// dct-sil and the bench run the TCU, which drives them, and do not read this table.
struct OpenLoop {
  Profile clutch1_current_A;             // open_loop.clutch1_current_A, 0 .. 3.27 A (required)
  Profile clutch2_current_A;             // open_loop.clutch2_current_A, 0 .. 3.27 A (default 0)
  Profile throttle_request;              // open_loop.throttle_request, 0 .. 1 (default 0)
  bool throttle_request_active = false;  // open_loop.throttle_request_active: the ECU follows
                                         // throttle_request instead of the pedal
  int output_every_ms = 1;               // open_loop.output_every_ms, 1 .. 1000: trace row spacing
};

struct Scenario {
  std::string name;         // scenario.name, also the default output folder name
  std::string description;  // scenario.description, free text
  double duration_s = 0.0;  // scenario.duration_s, simulated time to run
  LaunchMode launch_mode = LaunchMode::kCalibrationDefault;
  double road_grade = 0.0;              // road.grade_percent / 100 (rise over run)
  std::string calibration = "default";  // tcu.calibration: name of a built-in set
  // [tcu.overrides] Name = value: calibration parameters by their table name (without the
  // leading 'k', e.g. SpeedKp_Nm_per_rad_s); names and ranges are checked by the TCU side.
  std::vector<std::pair<std::string, double>> calibration_overrides;
  Profile pedal;                      // driver.pedal, 0..1
  Profile brake_torque_Nm;            // driver.brake_torque_Nm, >= 0 (total at the wheels)
  toml::table plant_overrides;        // [plant]: passed unchanged to plant::ParamsFromToml
  std::optional<OpenLoop> open_loop;  // [open_loop], when the file has one
  std::string source;                 // file the scenario came from (for messages)

  [[nodiscard]] std::uint64_t duration_ticks() const;  // whole 1 ms ticks
};

struct ScenarioResult {
  std::optional<Scenario> scenario;  // empty on error
  std::string error;                 // "<file>: <field>: <what is wrong>"
};

[[nodiscard]] ScenarioResult LoadScenarioFile(const std::string& path);
// `source` names the text in messages (a file name, or "<string>").
[[nodiscard]] ScenarioResult ParseScenario(std::string_view text, const std::string& source);

}  // namespace dct::sil
