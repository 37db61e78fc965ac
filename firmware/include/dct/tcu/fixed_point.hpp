#pragma once
// Saturating binary fixed point with the Q format in the type (CNL's scaled_integer with a
// saturating overflow tag, CMSIS-DSP's "scaling and overflow behaviour" per operation).
//
//   Q<F>     value = raw / 2^F, raw an int32_t in [-(2^31 - 1), 2^31 - 1] (symmetric, so
//            negation and Abs never overflow).
//   Wide<F>  value = raw / 2^F, raw an int64_t: the exact product of two Q values.
//
// Operations and their scaling / overflow behaviour:
//   Q<F> + Q<F>, Q<F> - Q<F>, -Q<F>   exact in int64, then saturated to the Q<F> range.
//   Q<A> * Q<B> -> Wide<A+B>          exact (|raw| < 2^62), never overflows.
//   Cast<Q<G>>(Q<F> or Wide<F>)       rescales by 2^(G-F), rounding half away from zero when
//                                     bits are dropped, saturating to the Q<G> range.
//   Div<Q<G>>(Q<A>, Q<B>)             raw = round-toward-zero(a * 2^(G+B-A) / b), saturated;
//                                     b == 0 returns 0 (callers validate divisors first).
//   Lit<Q<F>>(double)                 round to nearest; out of range does not compile; use only in
//   constant
//                                     expressions (constexpr locals), so no double math runs.
// Mixing formats without a Cast does not compile: that is the point of the type.
// Freestanding C++17: no UB on any input (no signed overflow, no shift of negative values).

#include <cstdint>
#include <limits>
#include <type_traits>

namespace dct::tcu::fx {

inline constexpr std::int32_t kRawMax = std::numeric_limits<std::int32_t>::max();
inline constexpr std::int32_t kRawMin = -kRawMax;  // symmetric range

// The helpers below are tiny and on every path: always inlined, so that shift amounts are
// constants and nothing calls a 64-bit division routine (__aeabi_ldivmod on a Cortex-M).
#define DCT_TCU_INLINE inline __attribute__((always_inline))

[[nodiscard]] constexpr DCT_TCU_INLINE std::int32_t Saturate32(std::int64_t v) {
  if (v > kRawMax) return kRawMax;
  if (v < kRawMin) return kRawMin;
  return static_cast<std::int32_t>(v);
}

// v / 2^n rounded half away from zero, for |v| < 2^62: shifts of non-negative values only
// (no division, no implementation-defined shift of a negative value).
[[nodiscard]] constexpr DCT_TCU_INLINE std::int64_t ShiftRightRound(std::int64_t v, int n) {
  if (n <= 0) return v;
  if (n >= 63) return 0;
  const std::uint64_t half = std::uint64_t{1} << (n - 1);
  if (v >= 0) return static_cast<std::int64_t>((static_cast<std::uint64_t>(v) + half) >> n);
  return -static_cast<std::int64_t>((static_cast<std::uint64_t>(-v) + half) >> n);
}

// v * 2^n saturated to the int32 range, for 0 <= n <= 62 (no shift of negative values).
[[nodiscard]] constexpr DCT_TCU_INLINE std::int32_t ShiftLeftSaturate32(std::int64_t v, int n) {
  if (v == 0 || n <= 0) return Saturate32(v);
  const std::int64_t limit = std::int64_t{kRawMax} >> (n > 31 ? 31 : n);
  if (v > limit) return kRawMax;
  if (v < -limit) return kRawMin;
  return Saturate32(v * (std::int64_t{1} << n));
}

// Rescale a raw value from 2^-kFrom to 2^-kTo fractional bits, saturating to int32.
template <int kFrom, int kTo>
[[nodiscard]] constexpr DCT_TCU_INLINE std::int32_t Rescale32(std::int64_t raw) {
  if constexpr (kFrom >= kTo) {
    return Saturate32(ShiftRightRound(raw, kFrom - kTo));
  } else {
    return ShiftLeftSaturate32(raw, kTo - kFrom);
  }
}

template <int kFrac>
class Q {
 public:
  static_assert(kFrac >= 0 && kFrac <= 30, "Q<F>: 0..30 fractional bits in an int32");
  static constexpr int kFracBits = kFrac;

  constexpr Q() = default;
  [[nodiscard]] static constexpr DCT_TCU_INLINE Q FromRaw(std::int32_t raw) {
    Q q;
    q.raw_ = raw < kRawMin ? kRawMin : raw;
    return q;
  }
  [[nodiscard]] static constexpr Q Max() { return FromRaw(kRawMax); }
  [[nodiscard]] static constexpr Q Lowest() { return FromRaw(kRawMin); }
  [[nodiscard]] constexpr std::int32_t raw() const { return raw_; }

  // The int32 operation with its overflow flag (the core's V flag: a few instructions, where
  // the int64 sum and its two 64-bit comparisons took about ten): the same results as
  // Saturate32 of the exact sum, since a sum or difference overflows only past the side of
  // a's sign, and FromRaw takes INT32_MIN to kRawMin.
  friend constexpr DCT_TCU_INLINE Q operator+(Q a, Q b) {
    std::int32_t r = 0;
    if (__builtin_add_overflow(a.raw_, b.raw_, &r)) return FromRaw(a.raw_ >= 0 ? kRawMax : kRawMin);
    return FromRaw(r);
  }
  friend constexpr DCT_TCU_INLINE Q operator-(Q a, Q b) {
    std::int32_t r = 0;
    if (__builtin_sub_overflow(a.raw_, b.raw_, &r)) return FromRaw(a.raw_ >= 0 ? kRawMax : kRawMin);
    return FromRaw(r);
  }
  friend constexpr DCT_TCU_INLINE Q operator-(Q a) { return FromRaw(-a.raw_); }
  constexpr Q& operator+=(Q b) { return *this = *this + b; }
  constexpr Q& operator-=(Q b) { return *this = *this - b; }
  friend constexpr bool operator==(Q a, Q b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Q a, Q b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Q a, Q b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Q a, Q b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Q a, Q b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Q a, Q b) { return a.raw_ >= b.raw_; }

 private:
  std::int32_t raw_ = 0;
};

// The exact product of two Q values; only Cast turns it back into a Q.
template <int kFrac>
struct Wide {
  static_assert(kFrac >= 0 && kFrac <= 60, "Wide<F>: 0..60 fractional bits");
  static constexpr int kFracBits = kFrac;
  std::int64_t raw = 0;
  friend constexpr Wide operator+(Wide a, Wide b) {  // |raw| < 2^62 each: the sum fits
    return Wide{a.raw + b.raw};
  }
};

template <int kA, int kB>
[[nodiscard]] constexpr DCT_TCU_INLINE Wide<kA + kB> operator*(Q<kA> a, Q<kB> b) {
  return Wide<kA + kB>{std::int64_t{a.raw()} * std::int64_t{b.raw()}};
}

template <typename T>
struct IsQ : std::false_type {};
template <int F>
struct IsQ<Q<F>> : std::true_type {};

}  // namespace dct::tcu::fx
