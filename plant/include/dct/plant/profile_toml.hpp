#pragma once
// Reads a Profile from a scenario file: a constant (`pedal = 0.3`) or
// `{ time_s = [t0, t1, ...], value = [v0, v1, ...] }` with strictly increasing t >= 0.
// Every value, finite and in [lo, hi]. Errors name the field, e.g.
//   "driver.pedal.time_s[2]: 0.4 s is not after the previous point (0.5 s)".

#include <optional>
#include <string>

#include <toml++/toml.h>

#include "dct/plant/profile.hpp"
#include "dct/plant/result.hpp"

namespace dct::plant {

struct ProfileRange {
  double lo;
  double hi;
};

// `field` is the dotted name used in messages ("driver.pedal").
Result<Profile> ProfileFromToml(const toml::node& node, const std::string& field,
                                ProfileRange range);

// The value of a TOML integer or float as a double; empty for any other node type.
std::optional<double> TomlNumber(const toml::node& node);

// Shortest text of a number for messages (0.4, 1e+06).
std::string NumberText(double value);

}  // namespace dct::plant
