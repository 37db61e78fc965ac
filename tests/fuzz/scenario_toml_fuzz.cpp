// Fuzz target: a scenario file as dct-sil, dct-plant, dct-tcu and dct-plant-sim read it
// (sil::ParseScenario), then what each side does with an accepted one: the plant applies
// [plant] (ParamsFromToml), the TCU builds its calibration from [tcu] (ChooseCalibration).
// Properties: an error names the file; an accepted scenario has a duration of at least one
// tick and profiles with strictly increasing times and values inside their ranges; an
// accepted calibration passes the firmware's own checks.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "dct/plant/params.hpp"
#include "dct/plant/params_toml.hpp"
#include "dct/sil/scenario.hpp"
#include "dct/sil/tcu/calibration_choice.hpp"
#include "fuzz_check.hpp"

namespace {

void CheckProfile(const dct::sil::Profile& p, double lo, double hi) {
  DCT_FUZZ_CHECK(!p.points().empty());
  double last_s = -1.0;
  for (const dct::sil::Profile::Point& point : p.points()) {
    DCT_FUZZ_CHECK(std::isfinite(point.time_s) && point.time_s >= 0.0 && point.time_s > last_s);
    DCT_FUZZ_CHECK(point.value >= lo && point.value <= hi);
    last_s = point.time_s;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.toml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const dct::sil::ScenarioResult r = dct::sil::ParseScenario(text, source);
  if (!r.scenario) {
    DCT_FUZZ_CHECK(r.error.compare(0, source.size(), source) == 0);
    return 0;
  }
  const dct::sil::Scenario& s = *r.scenario;
  DCT_FUZZ_CHECK(!s.name.empty());
  DCT_FUZZ_CHECK(s.duration_ticks() >= 1);
  DCT_FUZZ_CHECK(std::isfinite(s.road_grade));
  CheckProfile(s.pedal, 0.0, 1.0);
  CheckProfile(s.brake_torque_Nm, 0.0, 2.0e4);
  if (s.open_loop) {  // dct-plant-sim's actuators
    CheckProfile(s.open_loop->clutch1_current_A, 0.0, 3.27);
    CheckProfile(s.open_loop->clutch2_current_A, 0.0, 3.27);
    CheckProfile(s.open_loop->throttle_request, 0.0, 1.0);
    DCT_FUZZ_CHECK(s.open_loop->output_every_ms >= 1 && s.open_loop->output_every_ms <= 1000);
  }
  const auto params = dct::plant::ParamsFromToml(s.plant_overrides, dct::plant::DefaultParams());
  if (!params.ok()) DCT_FUZZ_CHECK(!params.error().empty());
  const dct::sil::CalibrationChoice c =
      dct::sil::ChooseCalibration(s.calibration, s.calibration_overrides);
  if (c.ok) {
    DCT_FUZZ_CHECK(dct::tcu::ValidateCalibration(c.block) == dct::tcu::Diagnostic::kNone);
  } else {
    DCT_FUZZ_CHECK(!c.error.empty());
  }
  return 0;
}
