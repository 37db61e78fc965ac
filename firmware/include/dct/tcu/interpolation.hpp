#pragma once
// Piecewise-linear interpolation over a calibration table, clamped at both ends.
//
//   y = y[i] + (x - x[i]) / (x[i+1] - x[i]) * (y[i+1] - y[i])
//
// Axis points must be strictly increasing (the calibration check guarantees it); a flat
// segment returns y[i]. The segment search is a bounded linear scan over N <= 16 points.
// Fixed point: the fraction is a Ratio (Q28, exact to 3.7e-9), the product is exact in a
// Wide and rounded once into Y: error <= 1 LSB of Y plus the fraction's rounding.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "dct/tcu/arithmetic.hpp"

namespace dct::tcu {

template <class Arith, class X, class Y, std::size_t N>
[[nodiscard]] constexpr Y Interpolate(const X (&xs)[N], const Y (&ys)[N], X x) {
  static_assert(N >= 2 && N <= 16, "tables have 2..16 points");
  using Ratio = typename Arith::Ratio;
  if (x <= xs[0]) return ys[0];
  if (x >= xs[N - 1]) return ys[N - 1];
  std::size_t i = 0;
  while (i + 2 < N && x >= xs[i + 1]) ++i;
  const Ratio fraction = Div<Ratio>(x - xs[i], xs[i + 1] - xs[i]);
  return ys[i] + Cast<Y>(fraction * (ys[i + 1] - ys[i]));
}

}  // namespace dct::tcu

namespace dct::tcu {

// A table with its segment slopes prepared once (Init), so that a lookup multiplies instead
// of dividing: no 64-bit division on the 1 ms path of a Cortex-M.
//   float: slope = dy/dx;  y = y[i] + (x - x[i]) * slope[i]
//   fixed: dy_raw/dx_raw = mantissa / 2^shift with |mantissa| < 2^30 (relative error < 2^-29);
//          y_raw = y_raw[i] + round((x_raw - x_raw[i]) * mantissa / 2^shift), saturated.
struct FixedSlope {
  std::int32_t mantissa = 0;
  std::int32_t shift = 0;
};

template <class A, class X, class Y, std::size_t N>
struct PreparedTable {
  static_assert(N >= 2 && N <= 16, "tables have 2..16 points");
  using Slope = std::conditional_t<std::is_same_v<Y, float>, float, FixedSlope>;
  static constexpr std::size_t kPoints = N;
  X x[N]{};
  Y y[N]{};
  Slope slope[N - 1]{};

  // Call after filling x and y (strictly increasing x).
  constexpr void Prepare() {
    for (std::size_t i = 0; i + 1 < N; ++i) {
      if constexpr (std::is_same_v<Y, float>) {
        const float dx = x[i + 1] - x[i];
        slope[i] = dx > 0.0F ? (y[i + 1] - y[i]) / dx : 0.0F;
      } else {
        const std::int64_t dx = std::int64_t{x[i + 1].raw()} - x[i].raw();
        const std::int64_t dy = std::int64_t{y[i + 1].raw()} - y[i].raw();
        const std::int64_t ady = dy < 0 ? -dy : dy;
        FixedSlope s;
        if (dx > 0 && ady > 0) {
          int k = 0;  // the largest shift keeping |mantissa| under 2^30 (bounded loop)
          while (k < 62 && ady < (std::int64_t{1} << (61 - k)) &&
                 (ady << (k + 1)) / dx < (std::int64_t{1} << 30)) {
            ++k;
          }
          const std::int64_t m = (ady << k) / dx;
          s.mantissa = static_cast<std::int32_t>(dy < 0 ? -m : m);
          s.shift = k;
        }
        slope[i] = s;
      }
    }
  }

  [[nodiscard]] constexpr Y Lookup(X at) const {
    if (at <= x[0]) return y[0];
    if (at >= x[N - 1]) return y[N - 1];
    std::size_t i = 0;
    while (i + 2 < N && at >= x[i + 1]) ++i;
    if constexpr (std::is_same_v<Y, float>) {
      return y[i] + (at - x[i]) * slope[i];
    } else {
      const std::int64_t dx = std::int64_t{at.raw()} - x[i].raw();  // 0 <= dx < 2^32
      const std::int64_t dy = fx::ShiftRightRound(dx * slope[i].mantissa, slope[i].shift);
      return Y::FromRaw(fx::Saturate32(std::int64_t{y[i].raw()} + dy));
    }
  }
};

}  // namespace dct::tcu
