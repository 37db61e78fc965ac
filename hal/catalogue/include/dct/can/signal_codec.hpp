#pragma once
// Packing and unpacking catalogue signals: explicit shifts and masks over the payload read as
// one little-endian 64-bit word. No unions, no bitfields: the layout is the catalogue's, not
// the compiler's. Freestanding C++17, no floating point in the raw functions.

#include <cstddef>
#include <cstdint>

#include "dct/can/spec.hpp"
#include "dct/hal/can_frame.hpp"

namespace dct::can {

// Payload buffers are any byte array of at least the classic 8 bytes (a frame's data is
// hal::kCanFdMaxLength long); the catalogue's signals all lie in the first 8.
template <std::size_t N>
constexpr std::uint64_t LoadPayload(const std::uint8_t (&data)[N]) {
  static_assert(N >= hal::kCanMaxDlc, "a payload buffer holds at least 8 bytes");
  // Two 32-bit halves: a loop over 64-bit shifts costs ~12 instructions a byte on a 32-bit core.
  const std::uint32_t low = std::uint32_t{data[0]} | (std::uint32_t{data[1]} << 8U) |
                            (std::uint32_t{data[2]} << 16U) | (std::uint32_t{data[3]} << 24U);
  const std::uint32_t high = std::uint32_t{data[4]} | (std::uint32_t{data[5]} << 8U) |
                             (std::uint32_t{data[6]} << 16U) | (std::uint32_t{data[7]} << 24U);
  return (std::uint64_t{high} << 32U) | low;
}

template <std::size_t N>
constexpr void StorePayload(std::uint64_t word, std::uint8_t (&data)[N]) {
  static_assert(N >= hal::kCanMaxDlc, "a payload buffer holds at least 8 bytes");
  const auto low = static_cast<std::uint32_t>(word);
  const auto high = static_cast<std::uint32_t>(word >> 32U);
  for (unsigned i = 0; i < 4U; ++i) {
    data[i] = static_cast<std::uint8_t>(low >> (8U * i));
    data[4U + i] = static_cast<std::uint8_t>(high >> (8U * i));
  }
}

constexpr std::uint64_t SignalMask(const SignalSpec& s) {
  return (s.length_bits >= 64U) ? ~std::uint64_t{0} : ((std::uint64_t{1} << s.length_bits) - 1U);
}

namespace detail {
// The bytes a field spans. Fields are at most 32 bits, so every byte's bit 0 lands at a raw
// bit position below 32 and all arithmetic stays in 32 bits (cheap on a 32-bit core).
constexpr unsigned FirstByte(const SignalSpec& s) {
  return s.start_bit / 8U;
}
constexpr unsigned LastByte(const SignalSpec& s) {
  return (static_cast<unsigned>(s.start_bit) + s.length_bits - 1U) / 8U;
}
constexpr std::uint32_t FieldMask32(const SignalSpec& s) {
  return s.length_bits >= 32U ? ~std::uint32_t{0} : ((std::uint32_t{1} << s.length_bits) - 1U);
}
}  // namespace detail

// The raw (unscaled) field, zero-extended. Touches only the bytes the field spans.
template <std::size_t N>
[[nodiscard]] constexpr std::uint32_t ExtractRaw(const std::uint8_t (&data)[N],
                                                 const SignalSpec& s) {
  const unsigned shift = s.start_bit % 8U;
  const unsigned first = detail::FirstByte(s);
  std::uint32_t raw = static_cast<std::uint32_t>(data[first]) >> shift;
  for (unsigned i = first + 1U; i <= detail::LastByte(s); ++i) {
    raw |= static_cast<std::uint32_t>(data[i]) << (8U * (i - first) - shift);
  }
  return raw & detail::FieldMask32(s);
}

// The raw field, sign-extended when the signal is signed.
template <std::size_t N>
[[nodiscard]] constexpr std::int32_t ExtractRawSigned(const std::uint8_t (&data)[N],
                                                      const SignalSpec& s) {
  const std::uint32_t raw = ExtractRaw(data, s);
  if (!s.is_signed || s.length_bits >= 32U) return static_cast<std::int32_t>(raw);
  const std::uint32_t sign_bit = std::uint32_t{1} << (s.length_bits - 1U);
  // (raw ^ sign) - sign sign-extends without implementation-defined shifts.
  return static_cast<std::int32_t>(raw ^ sign_bit) - static_cast<std::int32_t>(sign_bit);
}

// Writes the low length_bits of raw into the field; other bits are untouched.
template <std::size_t N>
constexpr void InsertRaw(std::uint8_t (&data)[N], const SignalSpec& s, std::uint32_t raw) {
  const std::uint32_t mask = detail::FieldMask32(s);
  const unsigned shift = s.start_bit % 8U;
  const unsigned first = detail::FirstByte(s);
  raw &= mask;
  // First byte: the field starts `shift` bits into it.
  const std::uint32_t first_mask = (mask << shift) & 0xFFU;
  data[first] =
      static_cast<std::uint8_t>((data[first] & ~first_mask) | ((raw << shift) & first_mask));
  for (unsigned i = first + 1U; i <= detail::LastByte(s); ++i) {
    const unsigned pos = 8U * (i - first) - shift;  // raw bit that lands on bit 0 of byte i
    const std::uint32_t byte_mask = (mask >> pos) & 0xFFU;
    data[i] = static_cast<std::uint8_t>((data[i] & ~byte_mask) | ((raw >> pos) & byte_mask));
  }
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
template <std::size_t N>
[[nodiscard]] constexpr bool SignalInRange(const std::uint8_t (&data)[N], const SignalSpec& s) {
  const std::int64_t raw = ExtractRawSigned(data, s);
  return raw >= RawMinimum(s) && raw <= RawMaximum(s);
}

// True when every signal of the message lies within its declared range. Receivers call this
// after the E2E check: a frame with any field out of range is rejected whole.
template <std::size_t N>
[[nodiscard]] constexpr bool AllSignalsInRange(const MessageSpec& m,
                                               const std::uint8_t (&data)[N]) {
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    if (!SignalInRange(data, *m.signals[i])) return false;
  }
  return true;
}

}  // namespace dct::can
