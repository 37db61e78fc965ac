// Fault memory status bits; see dct/uds/dtc_memory.hpp.

#include "dct/uds/dtc_memory.hpp"

namespace dct::uds {

void DtcMemory::ClearAll() {
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    status_[i] = kStatusAfterClear;
    occurrences_[i] = 0;
  }
}

void DtcMemory::Record(std::size_t index, bool failed) {
  if (index >= kDtcCount) return;
  std::uint8_t s = status_[index];
  s = static_cast<std::uint8_t>(
      s & ~(kTestNotCompletedSinceLastClear | kTestNotCompletedThisOperationCycle));
  if (failed) {
    if ((s & kTestFailed) == 0 && occurrences_[index] != 0xFFU) ++occurrences_[index];
    s = static_cast<std::uint8_t>(s | kTestFailed | kTestFailedThisOperationCycle | kPendingDtc |
                                  kConfirmedDtc | kTestFailedSinceLastClear);
  } else {
    s = static_cast<std::uint8_t>(s & ~kTestFailed);
  }
  status_[index] = s;
}

void DtcMemory::StartOperationCycle() {
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    std::uint8_t s = status_[i];
    const bool tested = (s & kTestNotCompletedThisOperationCycle) == 0;
    const bool failed = (s & kTestFailedThisOperationCycle) != 0;
    if (tested && !failed) s = static_cast<std::uint8_t>(s & ~kPendingDtc);
    s = static_cast<std::uint8_t>((s & ~kTestFailedThisOperationCycle) |
                                  kTestNotCompletedThisOperationCycle);
    status_[i] = s;
  }
}

bool DtcMemory::Clear(std::uint32_t group) {
  if (group == kAllDtcGroups) {
    ClearAll();
    return true;
  }
  const std::size_t i = DtcIndexOfNumber(group);
  if (i == kNoDtc) return false;
  status_[i] = kStatusAfterClear;
  occurrences_[i] = 0;
  return true;
}

std::size_t DtcMemory::CountMatching(std::uint8_t mask) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    if ((status_[i] & mask & kStatusAvailabilityMask) != 0) ++n;
  }
  return n;
}

}  // namespace dct::uds
