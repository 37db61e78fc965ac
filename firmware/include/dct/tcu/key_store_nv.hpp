#pragma once
// The TCU's NV layout (docs/secoc.md, "Keys") and its image: kNvLayoutBytes bytes, the smallest NV
// a board must give the TCU (hal/memory's 1 KiB, the replay image's limit; the SIL's sector is 4
// KiB).
//   0                   calibration block (kCalibrationBlockBytes, grows with the parameters)
//   kAdaptationNvOffset adaptation record, behind the calibration on a 32-byte boundary
//   kKeyStoreNvOffset   SecOC key store (dct/secoc/key_store.hpp), a fixed region at the end
// The key store does not move when the calibration grows: keys written at the end of line
// stay where a later firmware reads them. The growing records must end before it (checked).

#include <cstddef>
#include <cstdint>

#include "dct/secoc/key_store.hpp"
#include "dct/tcu/adaptation_nv.hpp"

namespace dct::tcu {

inline constexpr std::size_t kNvLayoutBytes = 1024;
// The last 128 B: the 80 B record with room for a longer one (more nodes) in the same place.
inline constexpr std::size_t kKeyStoreRegionBytes = 128;
inline constexpr std::size_t kKeyStoreNvOffset = kNvLayoutBytes - kKeyStoreRegionBytes;
inline constexpr std::size_t kNvImageBytes = kNvLayoutBytes;

static_assert(secoc::kKeyStoreRecordBytes <= kKeyStoreRegionBytes,
              "the key store record fits its region");
static_assert(kCalibrationBlockBytes <= kAdaptationNvOffset,
              "the calibration block ends before the adaptation record");
static_assert(kAdaptationNvOffset + kAdaptationBlockBytes <= kKeyStoreNvOffset,
              "calibration and adaptation must end before the key store's fixed region: "
              "the calibration outgrew the NV layout");

// The whole image a TCU is flashed with, in this layout: the calibration block, then the
// adaptation record and the key store record where given (null: left blank, zero, as an
// erased and never-learnt NV reads to the firmware). The one writer of the layout for the
// SIL's NV and a flashing tool; the firmware itself reads and writes the parts in place.
constexpr void ComposeNvImage(const CalibrationBlock& calibration,
                              const std::uint8_t* adaptation_record,  // kAdaptationBlockBytes
                              const std::uint8_t* key_store_record,   // secoc::kKeyStoreRecordBytes
                              std::uint8_t (&out)[kNvImageBytes]) {
  for (std::uint8_t& b : out) b = 0;
  std::uint8_t block[kCalibrationBlockBytes] = {};
  SerialiseCalibration(calibration, block);
  for (std::size_t i = 0; i < kCalibrationBlockBytes; ++i) out[i] = block[i];
  if (adaptation_record != nullptr) {
    for (std::size_t i = 0; i < kAdaptationBlockBytes; ++i) {
      out[kAdaptationNvOffset + i] = adaptation_record[i];
    }
  }
  if (key_store_record != nullptr) {
    for (std::size_t i = 0; i < secoc::kKeyStoreRecordBytes; ++i) {
      out[kKeyStoreNvOffset + i] = key_store_record[i];
    }
  }
}

}  // namespace dct::tcu
