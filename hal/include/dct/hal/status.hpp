#pragma once
// Status codes for everything the firmware and the HAL return. Errors are values, never
// exceptions; dropping one must be spelled out: `IgnoreError(status)`.

#include <cstdint>

namespace dct::hal {

// clang-format 14 mistakes the attribute for an initialiser ("std::uint8_t{"), so not here:
// clang-format off
enum class [[nodiscard]] Status : std::uint8_t {
  kOk = 0,
  kInvalidArgument,    // caller passed something out of range
  kOutOfRange,         // a value read or computed left its declared range
  kResourceExhausted,  // a queue or buffer is full
  kUnavailable,        // the device or peer is not there (yet)
  kDataLoss,           // stored or received data failed its integrity check
  kNotFound,           // nothing to return (empty queue, unknown id)
  kFailedPrecondition, // called in a state that does not allow it
};
// clang-format on

[[nodiscard]] constexpr bool IsOk(Status s) {
  return s == Status::kOk;
}

// Explicitly discards a status where ignoring it is the intended behaviour.
constexpr void IgnoreError(Status) {}

}  // namespace dct::hal
