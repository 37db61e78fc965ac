#pragma once
// Where the SecOC key store record (dct/secoc/key_store.hpp) lives in the TCU's NV: behind the
// adaptation's record, on a 32-byte boundary. NV layout: calibration block at 0, adaptation
// record at kAdaptationNvOffset, key store at kKeyStoreNvOffset (docs/secoc.md, "Keys").

#include <cstddef>

#include "dct/secoc/key_store.hpp"
#include "dct/tcu/adaptation_nv.hpp"

namespace dct::tcu {

inline constexpr std::size_t kKeyStoreNvOffset =
    (kAdaptationNvOffset + kAdaptationBlockBytes + 31U) / 32U * 32U;
inline constexpr std::size_t kNvImageBytes = kKeyStoreNvOffset + secoc::kKeyStoreRecordBytes;

}  // namespace dct::tcu
