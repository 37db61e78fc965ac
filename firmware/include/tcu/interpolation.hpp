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

#include "tcu/arithmetic.hpp"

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
