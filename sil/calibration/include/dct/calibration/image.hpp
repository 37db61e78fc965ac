#pragma once
// The TCU calibration as a file: the NV image a target is flashed with (the serialised block
// of dct/tcu/calibration.hpp, kCalibrationBlockBytes bytes, little-endian, CRC-32 last), and
// the TOML text a calibration engineer writes it from. dct-calibration makes the image;
// dct-tcu --calibration reads it; dct-sil makes one from the scenario's [tcu] table and
// hands it over. Every bad file is refused with a message naming the file and what is wrong.
//
// TOML calibration (docs/sil.md "Calibration files"):
//   base = "default"            # optional: the set the parameters start from
//   [parameters]                # optional: parameter = value, names as in docs/controller.md
//   PedalLaunchThreshold = 0.12

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dct/tcu/calibration.hpp"

namespace dct::calibration {

struct Loaded {
  bool ok = false;
  tcu::CalibrationBlock block;
  std::string error;  // "FILE: what is wrong" when !ok
};

// The image bytes of a block (header, values, CRC-32).
[[nodiscard]] std::vector<std::uint8_t> ImageOf(const tcu::CalibrationBlock& block);

// Checks an image as the firmware would at Init (size, header, version, CRC, every range and
// cross rule) and names the first fault; `name` prefixes the message.
[[nodiscard]] Loaded ParseImage(const std::vector<std::uint8_t>& bytes, const std::string& name);

[[nodiscard]] Loaded ReadImageFile(const std::string& path);
// Empty on success, else the reason.
[[nodiscard]] std::string WriteImageFile(const std::string& path,
                                         const tcu::CalibrationBlock& block);

// A named set plus parameter = value overrides, each checked by name and range, then the
// cross rules (the scenario's [tcu] table or a TOML calibration).
[[nodiscard]] Loaded FromOverrides(const std::string& set,
                                   const std::vector<std::pair<std::string, double>>& overrides,
                                   const std::string& where);

[[nodiscard]] Loaded ReadTomlFile(const std::string& path);
// The same from text already read; `name` prefixes the messages.
[[nodiscard]] Loaded ParseToml(std::string_view text, const std::string& name);

}  // namespace dct::calibration
