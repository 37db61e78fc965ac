#pragma once
// Packing and unpacking catalogue signals: explicit shifts and masks over the payload read as
// one little-endian 64-bit word. No unions, no bitfields: the layout is the catalogue's, not
// the compiler's. Freestanding C++17, no floating point in the raw functions.

#include <cstddef>
#include <cstdint>

#include "catalogue/spec.hpp"
#include "hal/can_frame.hpp"

namespace dct::can {

constexpr std::uint64_t LoadPayload(const std::uint8_t (&data)[hal::kCanMaxDlc]) {
  std::uint64_t word = 0;
  for (unsigned i = 0; i < hal::kCanMaxDlc; ++i) {
    word |= static_cast<std::uint64_t>(data[i]) << (8U * i);
  }
  return word;
}

constexpr void StorePayload(std::uint64_t word, std::uint8_t (&data)[hal::kCanMaxDlc]) {
  for (unsigned i = 0; i < hal::kCanMaxDlc; ++i) {
    data[i] = static_cast<std::uint8_t>(word >> (8U * i));
  }
}

constexpr std::uint64_t SignalMask(const SignalSpec& s) {
  return (s.length_bits >= 64U) ? ~std::uint64_t{0}
                                : ((std::uint64_t{1} << s.length_bits) - 1U);
}

// The raw (unscaled) field, zero-extended.
[[nodiscard]] constexpr std::uint32_t ExtractRaw(const std::uint8_t (&data)[hal::kCanMaxDlc],
                                                 const SignalSpec& s) {
  return static_cast<std::uint32_t>((LoadPayload(data) >> s.start_bit) & SignalMask(s));
}

// The raw field, sign-extended when the signal is signed.
[[nodiscard]] constexpr std::int32_t ExtractRawSigned(
    const std::uint8_t (&data)[hal::kCanMaxDlc], const SignalSpec& s) {
  const std::uint32_t raw = ExtractRaw(data, s);
  if (!s.is_signed || s.length_bits >= 32U) return static_cast<std::int32_t>(raw);
  const std::uint32_t sign_bit = std::uint32_t{1} << (s.length_bits - 1U);
  // (raw ^ sign) - sign sign-extends without implementation-defined shifts.
  return static_cast<std::int32_t>(raw ^ sign_bit) - static_cast<std::int32_t>(sign_bit);
}

// Writes the low length_bits of raw into the field; other bits are untouched.
constexpr void InsertRaw(std::uint8_t (&data)[hal::kCanMaxDlc], const SignalSpec& s,
                         std::uint32_t raw) {
  const std::uint64_t mask = SignalMask(s) << s.start_bit;
  std::uint64_t word = LoadPayload(data);
  word = (word & ~mask) | ((static_cast<std::uint64_t>(raw) << s.start_bit) & mask);
  StorePayload(word, data);
}

// The raw values at the ends of the signal's declared physical range.
constexpr std::int64_t RawMinimum(const SignalSpec& s) {
  const double r = (s.minimum - s.offset) / s.scale;
  return static_cast<std::int64_t>(r + (r >= 0 ? 0.5 : -0.5));
}
constexpr std::int64_t RawMaximum(const SignalSpec& s) {
  const double r = (s.maximum - s.offset) / s.scale;
  return static_cast<std::int64_t>(r + (r >= 0 ? 0.5 : -0.5));
}

// True when the field's raw value lies within the signal's declared physical range.
[[nodiscard]] constexpr bool SignalInRange(const std::uint8_t (&data)[hal::kCanMaxDlc],
                                           const SignalSpec& s) {
  const std::int64_t raw = ExtractRawSigned(data, s);
  return raw >= RawMinimum(s) && raw <= RawMaximum(s);
}

// True when every signal of the message lies within its declared range. Receivers call this
// after the E2E check: a frame with any field out of range is rejected whole.
[[nodiscard]] constexpr bool AllSignalsInRange(const MessageSpec& m,
                                               const std::uint8_t (&data)[hal::kCanMaxDlc]) {
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    if (!SignalInRange(data, *m.signals[i])) return false;
  }
  return true;
}

}  // namespace dct::can
