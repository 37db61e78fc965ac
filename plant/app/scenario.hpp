#pragma once
// Open-loop scenario for dct-plant-sim (format in docs/plant-model.md, "Offline tool").
#include <string>

#include "dct/plant/params.hpp"
#include "dct/plant/plant_io.hpp"
#include "dct/plant/profile.hpp"
#include "dct/plant/result.hpp"

namespace dct::plant::app {

struct Scenario {
  double duration_s = 0.0;
  int output_every_ms = 1;
  PlantParams params;
  Profile pedal, throttle_request, clutch1_current_A, clutch2_current_A, brake_torque_Nm,
      grade_percent;
  bool throttle_request_active = false;
  PlantInputs InputsAt(double t) const;
};

Result<Scenario> LoadScenario(const std::string& path);

}  // namespace dct::plant::app
