#include "dct/sil/scenario.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "dct/plant/profile_toml.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

constexpr double kMaxDuration_s = 600.0;      // a launch is seconds; this bounds trace size
constexpr double kMaxGrade_percent = 40.0;    // steeper than any public road
constexpr double kMaxBrakeTorque_Nm = 2.0e4;  // well above a car's locked-wheel torque

// Thrown inside this file only; converted to ScenarioResult::error at the boundary.
struct FieldError {
  std::string message;  // "<field>: <what is wrong>"
};

[[noreturn]] void Fail(const std::string& field, const std::string& what) {
  throw FieldError{field + ": " + what};
}

std::string Num(double v) {
  return plant::NumberText(v);
}

void RejectUnknownKeys(const toml::table& table, const std::string& prefix,
                       const std::set<std::string>& known) {
  for (const auto& [key, node] : table) {
    const std::string k{key.str()};
    if (known.count(k) == 0) {
      Fail(
          prefix + k, "unknown field (known: " + [&] {
            std::string list;
            for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
            return list;
          }() + ")");
    }
  }
}

const toml::table* SubTable(const toml::table& root, const std::string& name, bool required) {
  const toml::node* node = root.get(name);
  if (node == nullptr) {
    if (required) Fail(name, "missing table [" + name + "]");
    return nullptr;
  }
  const toml::table* t = node->as_table();
  if (t == nullptr) Fail(name, "must be a table [" + name + "]");
  return t;
}

double Number(const toml::node& node, const std::string& field) {
  const std::optional<double> v = plant::TomlNumber(node);
  if (!v) Fail(field, "must be a number");
  if (!std::isfinite(*v)) Fail(field, "must be finite, got " + Num(*v));
  return *v;
}

double RequiredNumber(const toml::table& t, const std::string& prefix, const std::string& key,
                      double lo, double hi) {
  const toml::node* node = t.get(key);
  if (node == nullptr) Fail(prefix + key, "missing");
  const double v = Number(*node, prefix + key);
  if (v < lo || v > hi) Fail(prefix + key, Num(v) + " is outside " + Num(lo) + " .. " + Num(hi));
  return v;
}

double OptionalNumber(const toml::table& t, const std::string& prefix, const std::string& key,
                      double fallback, double lo, double hi) {
  return t.get(key) == nullptr ? fallback : RequiredNumber(t, prefix, key, lo, hi);
}

std::string OptionalString(const toml::table& t, const std::string& prefix, const std::string& key,
                           const std::string& fallback) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) Fail(prefix + key, "must be a string");
  return node->as_string()->get();
}

// A profile (dct/plant/profile_toml.hpp): a constant or { time_s = [...], value = [...] }.
Profile ReadProfile(const toml::table& t, const std::string& prefix, const std::string& key,
                    double lo, double hi, bool required) {
  const std::string field = prefix + key;
  const toml::node* node = t.get(key);
  if (node == nullptr) {
    if (required) Fail(field, "missing (a number or { time_s = [...], value = [...] })");
    return Profile({{0.0, 0.0}});
  }
  plant::Result<Profile> profile = plant::ProfileFromToml(*node, field, {lo, hi});
  if (!profile) throw FieldError{profile.error()};
  return std::move(profile).value();
}

LaunchMode ReadLaunchMode(const toml::table& t, const std::string& prefix) {
  const std::string text = OptionalString(t, prefix, "launch_mode", "calibration");
  if (text == "one_clutch") return LaunchMode::kOneClutch;
  if (text == "two_clutch") return LaunchMode::kTwoClutch;
  if (text == "calibration") return LaunchMode::kCalibrationDefault;
  Fail(prefix + "launch_mode", "'" + text + "' is not one of one_clutch, two_clutch, calibration");
}

constexpr double kMaxSolenoidCurrent_A = 3.27;  // the VFS driver's range (TCU_SOLENOID_CMD)
constexpr std::int64_t kMaxOutputEvery_ms = 1000;

OpenLoop ReadOpenLoop(const toml::table& t) {
  RejectUnknownKeys(t, "open_loop.",
                    {"clutch1_current_A", "clutch2_current_A", "throttle_request",
                     "throttle_request_active", "output_every_ms"});
  OpenLoop o;
  o.clutch1_current_A =
      ReadProfile(t, "open_loop.", "clutch1_current_A", 0.0, kMaxSolenoidCurrent_A, true);
  o.clutch2_current_A =
      ReadProfile(t, "open_loop.", "clutch2_current_A", 0.0, kMaxSolenoidCurrent_A, false);
  o.throttle_request = ReadProfile(t, "open_loop.", "throttle_request", 0.0, 1.0, false);
  if (const toml::node* n = t.get("throttle_request_active")) {
    const std::optional<bool> v = n->value_exact<bool>();
    if (!v) Fail("open_loop.throttle_request_active", "must be true or false");
    o.throttle_request_active = *v;
  }
  if (const toml::node* n = t.get("output_every_ms")) {
    const std::optional<std::int64_t> v = n->value_exact<std::int64_t>();
    if (!v || *v < 1 || *v > kMaxOutputEvery_ms) {
      Fail("open_loop.output_every_ms", "must be an integer 1 .. 1000");
    }
    o.output_every_ms = static_cast<int>(*v);
  }
  return o;
}

Scenario Build(const toml::table& root) {
  RejectUnknownKeys(root, "", {"scenario", "driver", "road", "tcu", "plant", "open_loop"});
  Scenario s;
  const toml::table& sc = *SubTable(root, "scenario", true);
  RejectUnknownKeys(sc, "scenario.", {"name", "description", "duration_s", "launch_mode"});
  s.name = OptionalString(sc, "scenario.", "name", "");
  if (s.name.empty()) Fail("scenario.name", "missing or empty");
  if (s.name.find_first_of("/\\ ") != std::string::npos) {
    Fail("scenario.name", "'" + s.name + "' must not contain '/', '\\' or spaces");
  }
  s.description = OptionalString(sc, "scenario.", "description", "");
  s.duration_s = RequiredNumber(sc, "scenario.", "duration_s", kTickPeriod_s, kMaxDuration_s);
  s.launch_mode = ReadLaunchMode(sc, "scenario.");

  const toml::table& driver = *SubTable(root, "driver", true);
  RejectUnknownKeys(driver, "driver.", {"pedal", "brake_torque_Nm"});
  s.pedal = ReadProfile(driver, "driver.", "pedal", 0.0, 1.0, true);
  s.brake_torque_Nm =
      ReadProfile(driver, "driver.", "brake_torque_Nm", 0.0, kMaxBrakeTorque_Nm, false);

  if (const toml::table* road = SubTable(root, "road", false)) {
    RejectUnknownKeys(*road, "road.", {"grade_percent"});
    s.road_grade = OptionalNumber(*road, "road.", "grade_percent", 0.0, -kMaxGrade_percent,
                                  kMaxGrade_percent) /
                   100.0;
  }
  if (const toml::table* tcu = SubTable(root, "tcu", false)) {
    RejectUnknownKeys(*tcu, "tcu.", {"calibration", "overrides"});
    s.calibration = OptionalString(*tcu, "tcu.", "calibration", "default");
    if (s.calibration.empty()) Fail("tcu.calibration", "must not be empty");
    if (const toml::table* overrides = SubTable(*tcu, "overrides", false)) {
      for (const auto& [key, node] : *overrides) {
        const std::string name{key.str()};
        s.calibration_overrides.emplace_back(name, Number(node, "tcu.overrides." + name));
      }
    }
  }
  if (const toml::table* plant = SubTable(root, "plant", false)) s.plant_overrides = *plant;
  if (const toml::table* open_loop = SubTable(root, "open_loop", false)) {
    s.open_loop = ReadOpenLoop(*open_loop);
  }
  return s;
}

}  // namespace

const char* ToString(LaunchMode mode) {
  switch (mode) {
    case LaunchMode::kOneClutch:
      return "one_clutch";
    case LaunchMode::kTwoClutch:
      return "two_clutch";
    case LaunchMode::kCalibrationDefault:
      break;
  }
  return "calibration";
}

std::uint64_t Scenario::duration_ticks() const {
  return static_cast<std::uint64_t>(std::llround(duration_s / kTickPeriod_s));
}

ScenarioResult ParseScenario(std::string_view text, const std::string& source) {
  ScenarioResult result;
  try {
    const toml::table root = toml::parse(text, source);
    Scenario s = Build(root);
    s.source = source;
    result.scenario = std::move(s);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": TOML syntax: " << e.description();
    result.error = msg.str();
  } catch (const FieldError& e) {
    result.error = source + ": " + e.message;
  }
  return result;
}

ScenarioResult LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {std::nullopt, path + ": cannot open scenario file"};
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ParseScenario(buffer.str(), path);
}

}  // namespace dct::sil
