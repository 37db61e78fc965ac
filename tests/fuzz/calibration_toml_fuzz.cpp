// Fuzz target: a TOML calibration file as dct-calibration reads it (calibration::ParseToml).
// Properties: an error names the file; an accepted calibration passes the firmware's checks
// and its image reads back to the same block.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "dct/calibration/image.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string name = "fuzz.toml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const dct::calibration::Loaded r = dct::calibration::ParseToml(text, name);
  if (!r.ok) {
    DCT_FUZZ_CHECK(r.error.compare(0, name.size(), name) == 0);
    return 0;
  }
  DCT_FUZZ_CHECK(dct::tcu::ValidateCalibration(r.block) == dct::tcu::Diagnostic::kNone);
  const dct::calibration::Loaded back =
      dct::calibration::ParseImage(dct::calibration::ImageOf(r.block), name);
  DCT_FUZZ_CHECK(back.ok);
  DCT_FUZZ_CHECK(back.block.version == r.block.version);
  DCT_FUZZ_CHECK(std::memcmp(back.block.values, r.block.values, sizeof(r.block.values)) == 0);
  return 0;
}
