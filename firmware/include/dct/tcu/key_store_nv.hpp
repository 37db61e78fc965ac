#pragma once
// The TCU's NV layout (docs/secoc.md, "Keys"): kNvLayoutBytes bytes, the smallest NV a board
// must give the TCU (hal/memory's 1 KiB, the replay image's limit; the SIL's sector is 4 KiB).
//   0                   calibration block (kCalibrationBlockBytes, grows with the parameters)
//   kAdaptationNvOffset adaptation record, behind the calibration on a 32-byte boundary
//   kKeyStoreNvOffset   SecOC key store (dct/secoc/key_store.hpp), a fixed region at the end
// The key store does not move when the calibration grows: keys written at the end of line
// stay where a later firmware reads them. The growing records must end before it (checked).

#include <cstddef>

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

}  // namespace dct::tcu
