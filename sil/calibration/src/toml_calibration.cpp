// A calibration written as TOML (format in image.hpp and docs/sil.md).
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "dct/calibration/image.hpp"
#include "dct/hal_host/input_file.hpp"

namespace dct::calibration {
namespace {

// ChooseCalibration names overrides as a scenario's "tcu.overrides.X"; here they are
// "parameters.X".
std::string AsParameters(std::string message) {
  const std::string from = "tcu.overrides";
  if (message.compare(0, from.size(), from) == 0) message.replace(0, from.size(), "parameters");
  return message;
}

}  // namespace

Loaded ReadTomlFile(const std::string& path) {
  Loaded r;
  if (const std::string why = hal_host::InputFileProblem(path); !why.empty()) {
    r.error = path + ": cannot read: " + why;
    return r;
  }
  std::ifstream in(path);
  if (!in) {
    r.error = path + ": cannot read";
    return r;
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseToml(text.str(), path);
}

Loaded ParseToml(std::string_view text, const std::string& name) {
  Loaded r;
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << name << ":" << e.source().begin.line << ": " << e.description();
    r.error = m.str();
    return r;
  }
  std::string set = "default";
  std::vector<std::pair<std::string, double>> overrides;
  for (const auto& [key, node] : root) {
    const std::string key_name(key.str());
    if (key_name == "base") {
      const auto* s = node.as_string();
      if (s == nullptr) {
        r.error = name + ": base: must be a string (a calibration set, e.g. \"default\")";
        return r;
      }
      set = s->get();
    } else if (key_name == "parameters" && node.is_table()) {
      for (const auto& [pkey, pnode] : *node.as_table()) {
        const std::optional<double> v = pnode.value<double>();
        if (!v || pnode.is_boolean()) {
          r.error = name + ": parameters." + std::string(pkey.str()) + ": must be a number";
          return r;
        }
        overrides.emplace_back(std::string(pkey.str()), *v);
      }
    } else {
      r.error =
          name + ": '" + key_name + "' is not a key of a calibration file (base, [parameters])";
      return r;
    }
  }
  r = FromOverrides(set, overrides, name);
  r.error = r.ok ? "" : name + ": " + AsParameters(r.error.substr(name.size() + 2));
  return r;
}

}  // namespace dct::calibration
