#pragma once
// The two arithmetics the firmware is built in, from one source: every algorithm is a
// template over an Arith traits class that names one type per kind of signal.
//
//   FloatArith  every signal a float (IEEE-754 binary32). Bit-reproducible across host and
//               Cortex-M4F only with -ffp-contract=off (no fused multiply-add), which the
//               firmware targets set.
//   FixedArith  every signal a saturating fx::Q<F>, F chosen per signal below.
//
// Generic operations used by the algorithms (identical call sites for both):
//   Lit<T>(double)        a constant (constexpr locals only); outside Q<F>: no compile
//   Cast<T>(x)            rescale to T (identity in float), saturating in fixed point
//   Div<T>(a, b)          a / b in T; b == 0 returns 0
//   Abs, Min, Max, Clamp  ordinary meaning
//   FromFloat<T>(float)   calibration values (stored as IEEE binary32) into T; the conversion
//                         itself is integer-only in fixed point (DeriveParams still does its
//                         few products and quotients in float, at Init only)
//   FromScaled<T, S>(raw) / ToScaled<S>(x)   integer field <-> physical via S::kScale,
//                         S::kOffset (CAN signals, microamps); rounding half away from zero,
//                         saturating at S::kRawMin..S::kRawMax.
//   ToDouble(x)           host-side observers and tests only.

#include <cstdint>
#include <limits>
#include <type_traits>

#include "dct/hal/assert.hpp"
#include "dct/tcu/fixed_point.hpp"

namespace dct::tcu {

struct FloatArith {
  static constexpr const char* kName = "float";
  using Speed = float;               // rad/s
  using Accel = float;               // rad/s^2
  using Torque = float;              // Nm
  using TorqueRate = float;          // Nm/s
  using Pressure = float;            // Pa
  using Current = float;             // A
  using Ratio = float;               // 1 (pedal, throttle, shares, gains without unit)
  using RatioRate = float;           // 1/s
  using RatioPerSpeed = float;       // 1/(rad/s)
  using Time = float;                // s
  using Inertia = float;             // kg m^2
  using InverseInertia = float;      // 1/(kg m^2)
  using InverseTime = float;         // 1/s
  using SpeedGain = float;           // Nm/(rad/s)
  using PressurePerTorque = float;   // Pa/Nm
  using CurrentPerPressure = float;  // A/Pa
  using AccelSquared = float;        // rad^2/s^4 (target braking distance test)
};

// Q formats: range = +-2^(31-F) in the unit, resolution 2^-F.
struct FixedArith {
  static constexpr const char* kName = "fixed";
  using Speed = fx::Q<20>;               // +-2048 rad/s, 9.5e-7 rad/s
  using Accel = fx::Q<16>;               // +-32768 rad/s^2
  using Torque = fx::Q<19>;              // +-4096 Nm, 1.9e-6 Nm
  using TorqueRate = fx::Q<14>;          // +-131072 Nm/s
  using Pressure = fx::Q<7>;             // +-16.7 MPa, 7.8e-3 Pa
  using Current = fx::Q<26>;             // +-32 A, 1.5e-8 A
  using Ratio = fx::Q<28>;               // +-8, 3.7e-9
  using RatioRate = fx::Q<24>;           // +-128 1/s
  using RatioPerSpeed = fx::Q<28>;       // +-8 1/(rad/s)
  using Time = fx::Q<24>;                // +-128 s, 6e-8 s
  using Inertia = fx::Q<26>;             // +-32 kg m^2
  using InverseInertia = fx::Q<26>;      // +-32 1/(kg m^2)
  using InverseTime = fx::Q<26>;         // +-32 1/s
  using SpeedGain = fx::Q<20>;           // +-2048 Nm/(rad/s)
  using PressurePerTorque = fx::Q<12>;   // +-524288 Pa/Nm
  using CurrentPerPressure = fx::Q<30>;  // +-2 A/Pa (slopes ~1e-7 A/Pa: 107 counts; tables
                                         // interpolate by ratio instead, see interpolation.hpp)
  using AccelSquared = fx::Q<8>;         // +-8.4e6 rad^2/s^4, 3.9e-3
};

// ---------------------------------------------------------------------------------------
namespace detail {
constexpr std::int64_t RoundToInt64(double v) {
  return static_cast<std::int64_t>(v >= 0 ? v + 0.5 : v - 0.5);
}
// Not constexpr on purpose: Lit<Q<F>> of a value outside Q<F> fails to compile.
[[noreturn]] inline void LiteralOutOfRange() {
  dct_assert_failed(__FILE__, __LINE__, "Lit<Q<F>>: the literal is outside the format's range");
}
constexpr double Pow2(int n) {
  double p = 1.0;
  for (int i = 0; i < n; ++i) p *= 2.0;
  return p;
}
}  // namespace detail

template <class T>
[[nodiscard]] constexpr T Lit(double v) {
  if constexpr (std::is_same_v<T, float>) {
    return static_cast<float>(v);
  } else {
    static_assert(fx::IsQ<T>::value, "Lit<T>: float or fx::Q<F>");
    const double r = v * detail::Pow2(T::kFracBits);
    // Out of the format's range: in a constant expression the call below does not compile
    // (it is not constexpr); evaluated at run time it is a DCT_ASSERT.
    if (r >= static_cast<double>(fx::kRawMax) || r <= static_cast<double>(fx::kRawMin)) {
      detail::LiteralOutOfRange();
    }
    return T::FromRaw(static_cast<std::int32_t>(detail::RoundToInt64(r)));
  }
}

template <class To, class From>
[[nodiscard]] constexpr DCT_TCU_INLINE To Cast(From x) {
  if constexpr (std::is_same_v<To, float>) {
    static_assert(std::is_same_v<From, float>, "Cast<float>: from float only");
    return x;
  } else {
    static_assert(fx::IsQ<To>::value, "Cast<T>: float or fx::Q<F>");
    if constexpr (fx::IsQ<From>::value) {
      return To::FromRaw(fx::Rescale32<From::kFracBits, To::kFracBits>(x.raw()));
    } else {
      static_assert(std::is_same_v<From, fx::Wide<From::kFracBits>>, "Cast: Q or Wide");
      return To::FromRaw(fx::Rescale32<From::kFracBits, To::kFracBits>(x.raw));
    }
  }
}

template <class To, class A, class B>
[[nodiscard]] constexpr To Div(A a, B b) {
  if constexpr (std::is_same_v<To, float>) {
    return b == 0.0F ? 0.0F : a / b;
  } else {
    constexpr int kShift = To::kFracBits + B::kFracBits - A::kFracBits;
    static_assert(kShift >= -30 && kShift <= 31, "Div: formats too far apart");
    if (b.raw() == 0) return To{};
    std::int64_t num = a.raw();
    if constexpr (kShift >= 0) {
      num *= std::int64_t{1} << kShift;
    } else {
      num = fx::ShiftRightRound(num, -kShift);
    }
    return To::FromRaw(fx::Saturate32(num / b.raw()));
  }
}

template <class T>
[[nodiscard]] constexpr T Abs(T x) {
  return x < T{} ? -x : x;
}
template <class T>
[[nodiscard]] constexpr T Min(T a, T b) {
  return b < a ? b : a;
}
template <class T>
[[nodiscard]] constexpr T Max(T a, T b) {
  return a < b ? b : a;
}
template <class T>
[[nodiscard]] constexpr T Clamp(T x, T lo, T hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}

// IEEE binary32 into T. Fixed point decodes the bits with integer operations only:
// NaN -> 0, +-Inf and out-of-range -> saturated, subnormals -> 0.
template <class T>
[[nodiscard]] constexpr T FromFloat(float v) {
  if constexpr (std::is_same_v<T, float>) {
    return v;
  } else {
    const std::uint32_t bits = __builtin_bit_cast(std::uint32_t, v);
    const bool negative = (bits >> 31) != 0U;
    const int exponent = static_cast<int>((bits >> 23) & 0xFFU);
    const std::int64_t mantissa = static_cast<std::int64_t>((bits & 0x7FFFFFU) | 0x800000U);
    if (exponent == 0xFF && (bits & 0x7FFFFFU) != 0U) return T{};  // NaN
    if (exponent == 0) return T{};                                 // zero, subnormal
    // value = mantissa * 2^(exponent - 150); raw = value * 2^F
    const int shift = exponent - 150 + T::kFracBits;
    std::int32_t magnitude = 0;
    if (shift >= 0) {
      magnitude = shift > 31 ? fx::kRawMax : fx::ShiftLeftSaturate32(mantissa, shift);
    } else {
      magnitude = shift < -40 ? 0 : fx::Saturate32(fx::ShiftRightRound(mantissa, -shift));
    }
    return T::FromRaw(negative ? -magnitude : magnitude);
  }
}

// A linear integer encoding: physical = raw * S::kScale + S::kOffset,
// raw in [S::kRawMin, S::kRawMax].
template <class T, class S>
[[nodiscard]] constexpr T FromScaled(std::int32_t raw) {
  if constexpr (std::is_same_v<T, float>) {
    constexpr float kScale = static_cast<float>(S::kScale);
    constexpr float kOffset = static_cast<float>(S::kOffset);
    return static_cast<float>(raw) * kScale + kOffset;
  } else {
    constexpr std::int64_t kScaleQ32 = detail::RoundToInt64(S::kScale * detail::Pow2(32));
    constexpr std::int64_t kOffsetQ32 = detail::RoundToInt64(S::kOffset * detail::Pow2(32));
    static_assert(kScaleQ32 > 0 && kScaleQ32 < (std::int64_t{1} << 42), "scale range");
    return T::FromRaw(fx::Rescale32<32, T::kFracBits>(std::int64_t{raw} * kScaleQ32 + kOffsetQ32));
  }
}

namespace detail {
// Fractional bits for 1/scale such that (1/scale) * 2^k < 2^28.
constexpr int InverseFracBits(double inverse) {
  int k = 0;
  while (k < 40 && inverse * Pow2(k + 1) < Pow2(28)) ++k;
  return k;
}
}  // namespace detail

template <class S, class T>
[[nodiscard]] constexpr std::int32_t ToScaled(T x) {
  constexpr double kInverse = 1.0 / S::kScale;
  std::int64_t raw = 0;
  if constexpr (std::is_same_v<T, float>) {
    constexpr float kInv = static_cast<float>(kInverse);
    constexpr float kOffset = static_cast<float>(S::kOffset);
    if (!(x == x)) return static_cast<std::int32_t>(S::kRawMin);  // NaN
    const float r = (x - kOffset) * kInv;
    if (r <= static_cast<float>(S::kRawMin)) return static_cast<std::int32_t>(S::kRawMin);
    if (r >= static_cast<float>(S::kRawMax)) return static_cast<std::int32_t>(S::kRawMax);
    // Clamped above, so the rounded value fits an int32: one vcvt, no soft-double f2lz.
    raw = static_cast<std::int32_t>(r >= 0.0F ? r + 0.5F : r - 0.5F);
  } else {
    constexpr int kK = detail::InverseFracBits(kInverse);
    constexpr std::int64_t kInvQ = detail::RoundToInt64(kInverse * detail::Pow2(kK));
    constexpr std::int64_t kOffsetRaw =
        detail::RoundToInt64(S::kOffset * detail::Pow2(T::kFracBits));
    static_assert(kInvQ > 0 && kInvQ < (std::int64_t{1} << 28), "inverse scale range");
    static_assert(kOffsetRaw > -(std::int64_t{1} << 32) && kOffsetRaw < (std::int64_t{1} << 32),
                  "offset range");
    const std::int64_t d = std::int64_t{x.raw()} - kOffsetRaw;  // |d| < 2^33: d*kInvQ < 2^61
    raw = fx::ShiftRightRound(d * kInvQ, T::kFracBits + kK);
  }
  if (raw < S::kRawMin) return static_cast<std::int32_t>(S::kRawMin);
  if (raw > S::kRawMax) return static_cast<std::int32_t>(S::kRawMax);
  return static_cast<std::int32_t>(raw);
}

// Host-side observers and tests only (pulls in double arithmetic).
template <class T>
[[nodiscard]] constexpr double ToDouble(T x) {
  if constexpr (std::is_same_v<T, float>) {
    return static_cast<double>(x);
  } else {
    return static_cast<double>(x.raw()) / detail::Pow2(T::kFracBits);
  }
}

}  // namespace dct::tcu
