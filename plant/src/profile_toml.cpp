#include "dct/plant/profile_toml.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

namespace dct::plant {
namespace {

// "[i]" built in steps: GCC 12's -Wrestrict misfires on "[" + std::string.
std::string Index(std::size_t i) {
  std::string index = "[";
  index += std::to_string(i);
  index += ']';
  return index;
}

// The finite number at `node`, or the reason it is not one.
Result<double> FiniteNumber(const toml::node& node) {
  const std::optional<double> v = TomlNumber(node);
  if (!v) return Result<double>::Error("must be a number");
  if (!std::isfinite(*v)) return Result<double>::Error("must be finite, got " + NumberText(*v));
  return *v;
}

std::string OutsideRange(double value, ProfileRange range) {
  return NumberText(value) + " is outside " + NumberText(range.lo) + " .. " + NumberText(range.hi);
}

}  // namespace

std::optional<double> TomlNumber(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

std::string NumberText(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

Result<Profile> ProfileFromToml(const toml::node& node, const std::string& field,
                                ProfileRange range) {
  using R = Result<Profile>;
  if (node.is_number()) {
    const Result<double> value = FiniteNumber(node);
    if (!value) return R::Error(field + ": " + value.error());
    if (value.value() < range.lo || value.value() > range.hi) {
      return R::Error(field + ": value " + OutsideRange(value.value(), range));
    }
    return Profile({{0.0, value.value()}});
  }
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    return R::Error(field + ": must be a number or { time_s = [...], value = [...] }");
  }
  for (const auto& [key, unused] : *table) {
    if (key.str() != "time_s" && key.str() != "value") {
      return R::Error(field + "." + std::string(key.str()) +
                      ": unknown field (known: time_s, value)");
    }
  }
  const toml::array* times = table->get_as<toml::array>("time_s");
  const toml::array* values = table->get_as<toml::array>("value");
  if (times == nullptr || times->empty()) {
    return R::Error(field + ".time_s: missing or not a non-empty array");
  }
  if (values == nullptr) return R::Error(field + ".value: missing or not an array");
  if (values->size() != times->size()) {
    return R::Error(field + ".value: has " + std::to_string(values->size()) +
                    " entries, time_s has " + std::to_string(times->size()));
  }
  std::vector<Profile::Point> points;
  points.reserve(times->size());
  for (std::size_t i = 0; i < times->size(); ++i) {
    const std::string time_field = field + ".time_s" + Index(i);
    const std::string value_field = field + ".value" + Index(i);
    const Result<double> time_s = FiniteNumber(*times->get(i));
    if (!time_s) return R::Error(time_field + ": " + time_s.error());
    const Result<double> value = FiniteNumber(*values->get(i));
    if (!value) return R::Error(value_field + ": " + value.error());
    if (time_s.value() < 0.0) {
      return R::Error(time_field + ": " + NumberText(time_s.value()) + " s is negative");
    }
    if (!points.empty() && time_s.value() <= points.back().time_s) {
      return R::Error(time_field + ": " + NumberText(time_s.value()) +
                      " s is not after the previous point (" + NumberText(points.back().time_s) +
                      " s)");
    }
    if (value.value() < range.lo || value.value() > range.hi) {
      return R::Error(value_field + ": " + OutsideRange(value.value(), range));
    }
    points.push_back({time_s.value(), value.value()});
  }
  return Profile(std::move(points));
}

}  // namespace dct::plant
