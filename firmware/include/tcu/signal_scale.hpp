#pragma once
// Compile-time views of catalogue signals, so that scale, offset and raw limits are integer or
// float constants in the generated code (no double arithmetic reaches a Cortex-M3).

#include <cstdint>

#include "catalogue/signal_codec.hpp"
#include "catalogue/spec.hpp"
#include "hal/can_frame.hpp"

namespace dct::tcu {

template <const can::SignalSpec& kSpec>
struct SignalScale {
  static constexpr double kScale = kSpec.scale;
  static constexpr double kOffset = kSpec.offset;
  static constexpr std::int64_t kRawMin = can::RawMinimum(kSpec);
  static constexpr std::int64_t kRawMax = can::RawMaximum(kSpec);
  static_assert(kRawMin >= 0 || kSpec.is_signed, "unsigned field with a negative raw minimum");
  static_assert(kRawMin >= -2147483647 && kRawMax <= 2147483647, "raw range fits an int32");
};

// The raw field of a received payload, and whether it lies in the declared range.
template <const can::SignalSpec& kSpec>
[[nodiscard]] constexpr bool ReadRaw(const std::uint8_t (&data)[hal::kCanMaxDlc],
                                     std::int32_t& raw) {
  raw = can::ExtractRawSigned(data, kSpec);
  return raw >= SignalScale<kSpec>::kRawMin && raw <= SignalScale<kSpec>::kRawMax;
}

// Microamps for the solenoid driver: physical A = uA * 1e-6.
struct MicroampScale {
  static constexpr double kScale = 1e-6;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = 0;
  static constexpr std::int64_t kRawMax = 2'000'000;  // hal::kSolenoidCurrentMax_uA
};

}  // namespace dct::tcu
