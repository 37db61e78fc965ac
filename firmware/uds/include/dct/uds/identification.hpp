#pragma once
// The TCU's identification DIDs (ISO 14229-1 Table C.1), ASCII, fixed at build time.
// The VIN is the SIL bench's (a vehicle writes its own at end of line; 0x2E is not served yet).
// Freestanding C++17.

#include <cstdint>

namespace dct::uds {

inline constexpr char kVin[] = "DCTBENCH000000001";                   // F190, 17 characters
inline constexpr char kSparePartNumber[] = "DCT-TCU-0001";            // F187
inline constexpr char kSoftwareVersion[] = "0.1.0";                   // F189 (project version)
inline constexpr char kSerialNumber[] = "SIL0000001";                 // F18C
inline constexpr char kSystemName[] = "DCT LAUNCH TCU";               // F197
inline constexpr std::uint8_t kSoftwareVersionNumber[3] = {0, 1, 0};  // F1A0: major minor patch

static_assert(sizeof(kVin) == 18, "a VIN has 17 characters");

}  // namespace dct::uds
