// Fuzz target: the calibration block as the firmware reads it from NV storage at Init
// (tcu::ParseCalibration) and as dct-tcu --calibration reads an image file
// (calibration::ParseImage). The first input byte is a mode: bit 0 re-seals the CRC-32 of the
// image that follows, so the value and table checks behind the CRC are reached as often as
// the CRC check itself.
// Properties: a rejected block leaves the defaults; an accepted one passes ValidateCalibration
// and serialises back to the same bytes; the host reader agrees with the firmware and names
// every fault it refuses.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"
#include "dct/calibration/image.hpp"
#include "dct/tcu/calibration.hpp"
#include "fuzz_check.hpp"

namespace {
// Field by field: the block has padding after `version`, which memcmp would compare too.
bool SameBlock(const dct::tcu::CalibrationBlock& a, const dct::tcu::CalibrationBlock& b) {
  return a.version == b.version && std::memcmp(a.values, b.values, sizeof(a.values)) == 0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace tcu = dct::tcu;
  if (size == 0) return 0;
  const bool reseal = (data[0] & 1U) != 0;
  std::vector<std::uint8_t> image(data + 1, data + size);
  if (reseal && image.size() >= tcu::kCalibrationBlockBytes) {
    constexpr std::size_t kCrcAt = tcu::kCalibrationBlockBytes - 4;
    dct::bytes::PutU32(&image[kCrcAt], dct::bytes::Crc32Of(image.data(), kCrcAt));
  }
  tcu::CalibrationBlock block;
  const tcu::Diagnostic d = tcu::ParseCalibration(image.data(), image.size(), block);
  const tcu::CalibrationBlock defaults = tcu::DefaultCalibration();
  if (d == tcu::Diagnostic::kNone) {
    DCT_FUZZ_CHECK(tcu::ValidateCalibration(block) == tcu::Diagnostic::kNone);
    std::uint8_t again[tcu::kCalibrationBlockBytes] = {};
    tcu::SerialiseCalibration(block, again);
    DCT_FUZZ_CHECK(std::memcmp(again, image.data(), sizeof(again)) == 0);
  } else {
    DCT_FUZZ_CHECK(SameBlock(block, defaults));
  }
  const dct::calibration::Loaded host = dct::calibration::ParseImage(image, "fuzz.bin");
  const bool firmware_ok =
      d == tcu::Diagnostic::kNone && image.size() == tcu::kCalibrationBlockBytes;
  DCT_FUZZ_CHECK(host.ok == firmware_ok);
  if (host.ok) {
    DCT_FUZZ_CHECK(SameBlock(host.block, block));
  } else {
    DCT_FUZZ_CHECK(host.error.size() > sizeof("fuzz.bin: "));
  }
  return 0;
}
