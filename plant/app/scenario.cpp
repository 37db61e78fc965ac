// Scenario file parsing: every error names the file and the field.
#include "scenario.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include <toml++/toml.h>

#include "dct/plant/params_toml.hpp"
#include "dct/plant/profile_toml.hpp"

namespace dct::plant::app {
namespace {

constexpr double kMaxDuration_s = 3600.0;  // an hour of simulated time is plenty
constexpr int kMaxOutputEvery_ms = 1000;

std::optional<double> Number(const toml::node* n) {
  return n == nullptr ? std::nullopt : TomlNumber(*n);
}

// The profile `key` of [profile] (dct/plant/profile_toml.hpp), its values in [lo, hi]; an
// optional one that is absent is 0.
std::optional<std::string> ReadProfile(const toml::table& prof, const char* key, bool required,
                                       ProfileRange range, Profile& out) {
  const std::string field = std::string("profile.") + key;
  const toml::node* n = prof.get(key);
  if (n == nullptr) {
    if (required) return field + ": missing (a number or { time_s = [...], value = [...] })";
    out = Profile({{0.0, 0.0}});
    return std::nullopt;
  }
  Result<Profile> p = ProfileFromToml(*n, field, range);
  if (!p) return p.error();
  out = std::move(p).value();
  return std::nullopt;
}

std::optional<std::string> Parse(const toml::table& root, Scenario& s) {
  for (auto&& [k, unused] : root) {
    if (k.str() != "scenario" && k.str() != "profile" && k.str() != "plant") {
      return "unknown table '" + std::string(k.str()) + "' (expected scenario, profile, plant)";
    }
  }
  const toml::table* sc = root["scenario"].as_table();
  if (sc == nullptr) return "[scenario] table is missing";
  for (auto&& [k, unused] : *sc) {
    if (k.str() != "duration_s" && k.str() != "output_every_ms" &&
        k.str() != "throttle_request_active" && k.str() != "description") {
      return "unknown key 'scenario." + std::string(k.str()) + "'";
    }
  }
  auto d = Number(sc->get("duration_s"));
  if (!d) return "scenario.duration_s is missing (a number of seconds)";
  if (!std::isfinite(*d) || *d <= 0.0 || *d > kMaxDuration_s) {
    return "scenario.duration_s must be > 0 and <= 3600 (got " + std::to_string(*d) + ")";
  }
  s.duration_s = *d;
  if (const toml::node* n = sc->get("output_every_ms")) {
    auto v = n->value_exact<int64_t>();
    if (!v || *v < 1 || *v > kMaxOutputEvery_ms) {
      return "scenario.output_every_ms must be an integer 1..1000";
    }
    s.output_every_ms = static_cast<int>(*v);
  }
  if (const toml::node* n = sc->get("throttle_request_active")) {
    auto v = n->value_exact<bool>();
    if (!v) return "scenario.throttle_request_active must be true or false";
    s.throttle_request_active = *v;
  }
  const toml::table* prof = root["profile"].as_table();
  if (prof == nullptr) return "[profile] table is missing";
  for (auto&& [k, unused] : *prof) {
    const auto key = k.str();
    if (key != "pedal" && key != "throttle_request" && key != "clutch1_current_A" &&
        key != "clutch2_current_A" && key != "brake_torque_Nm" && key != "grade_percent") {
      if (key == "road_grade") {
        return "profile.road_grade is now profile.grade_percent (percent, as in the SIL's"
               " road.grade_percent)";
      }
      return "unknown key 'profile." + std::string(key) + "'";
    }
  }
  if (auto e = ReadProfile(*prof, "pedal", true, {0.0, 1.0}, s.pedal)) return e;
  if (auto e = ReadProfile(*prof, "throttle_request", false, {0.0, 1.0}, s.throttle_request)) {
    return e;
  }
  if (auto e = ReadProfile(*prof, "clutch1_current_A", true, {0.0, 3.27}, s.clutch1_current_A)) {
    return e;
  }
  if (auto e = ReadProfile(*prof, "clutch2_current_A", false, {0.0, 3.27}, s.clutch2_current_A)) {
    return e;
  }
  if (auto e = ReadProfile(*prof, "brake_torque_Nm", false, {0.0, 2.0e4}, s.brake_torque_Nm)) {
    return e;
  }
  if (auto e = ReadProfile(*prof, "grade_percent", false, {-60.0, 60.0}, s.grade_percent)) {
    return e;
  }
  s.params = DefaultParams();
  if (const toml::node* n = root.get("plant")) {
    const toml::table* pt = n->as_table();
    if (pt == nullptr) return "plant must be a table of parameter sections";
    auto p = ParamsFromToml(*pt, s.params);
    if (!p) return "plant." + p.error();
    s.params = p.value();
  }
  return std::nullopt;
}

}  // namespace

PlantInputs Scenario::InputsAt(double t) const {
  PlantInputs in;
  in.pedal_position = pedal.At(t);
  in.throttle_request = throttle_request.At(t);
  in.throttle_request_active = throttle_request_active;
  in.solenoid1_current_A = clutch1_current_A.At(t);
  in.solenoid2_current_A = clutch2_current_A.At(t);
  in.brake_torque_Nm = brake_torque_Nm.At(t);
  in.road_grade = grade_percent.At(t) / 100.0;  // the plant takes rise over run
  return in;
}

Result<Scenario> LoadScenario(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return Result<Scenario>::Error(path + ": " + std::string(e.description()));
  }
  Scenario s;
  if (auto e = Parse(root, s)) return Result<Scenario>::Error(path + ": " + *e);
  return s;
}

}  // namespace dct::plant::app
