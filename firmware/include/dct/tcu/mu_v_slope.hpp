#pragma once
// The mu-v slope monitor's fit (issue 12 part 2; docs/controller.md, "Mu-v slope monitor"). The
// adaptation's samples of a launch (adaptation.hpp: measured clutch torque y, model torque x
// from the pressure, both 0.1 Nm, and the clutch's slip s) are also fitted as
//   y = a x + c z + b,   z = x s / kZPerSlip     (s in 0.1 rad/s)
// i.e. the friction the clutch shows at slip s, relative to the model's, is a + c' s: a
// friction coefficient that rises or falls with slip speed. Its relative slope
//   m = c' / a,  c' = c kSlipScale_dr / kZPerSlip    (1/(rad/s); negative: judder-prone)
// and the friction factor and intercept at a chosen slip follow. Exact integer sums (int64),
// then the 2 x 2 solve in binary32 (IEEE, no fused multiply-add: -ffp-contract=off), the same
// operations in the fixed and the float build, so both compute the same numbers; run once
// per launch, never in a 1 ms step. (An all-integer solve cost 1.2 KiB more on the M3.)

#include <cstdint>

namespace dct::tcu {

namespace slope_detail {
inline constexpr std::int64_t kZPerSlip = 16;      // z = x s / 16, s in 0.1 rad/s
inline constexpr std::int64_t kSlipScale_dr = 10;  // 0.1 rad/s per rad/s
// The fit is refused when x and z are nearly collinear: det < Cxx Czz / 10 (a squared
// correlation above 0.9 cannot separate the factor from the slope). Assumed, because the
// bench's launches reach 0.04..0.73 and a correlation of 0.95 (0.9 squared) leaves the slope
// to a few samples.
inline constexpr std::int64_t kMinConditionInverse = 10;
}  // namespace slope_detail

// The integer sums of one launch and clutch (0.1 Nm, z as above).
struct SlopeSums {
  std::int32_t n = 0;
  std::int64_t sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, szz = 0, szy = 0;
};

struct SlopeFit {
  bool ok = false;             // enough spread to separate factor, slope and intercept
  std::int32_t slope_e6 = 0;   // m x 1e6 (1/(rad/s)); relative to the friction at s = 0
  std::int32_t factor_e4 = 0;  // a + c' s_ref: the friction factor at s_ref, x 1e4
  std::int64_t shift_dNm = 0;  // the kiss point's shift in model torque, -b / f(s_ref), 0.1 Nm
};

// The fit at slip s_ref (0.1 rad/s). Needs n >= 3; ok false when the regressors are too
// collinear or the factor comes out non-positive.
[[nodiscard]] constexpr SlopeFit FitSlope(const SlopeSums& s, std::int64_t s_ref_dr) {
  using namespace slope_detail;
  SlopeFit f;
  const std::int64_t n = s.n;
  if (n < 3) return f;
  // n^2 times the covariances, exact: 0 <= x <= 10^4, |y| < 2^17, 0 <= z < 2^22, n <= 1000
  // keep each under 2^63. Then n times the covariances in binary32 (< 2^54: every product
  // below stays far inside float's range).
  const float inv_n = 1.0F / static_cast<float>(n);
  const float cxx = static_cast<float>(n * s.sxx - s.sx * s.sx) * inv_n;
  const float czz = static_cast<float>(n * s.szz - s.sz * s.sz) * inv_n;
  const float cxz = static_cast<float>(n * s.sxz - s.sx * s.sz) * inv_n;
  const float cxy = static_cast<float>(n * s.sxy - s.sx * s.sy) * inv_n;
  const float czy = static_cast<float>(n * s.szy - s.sz * s.sy) * inv_n;
  const float det = cxx * czz - cxz * cxz;
  if (!(cxx > 0.0F && czz > 0.0F && det > 0.0F &&
        det * static_cast<float>(kMinConditionInverse) >= cxx * czz)) {
    return f;
  }
  const float a = (cxy * czz - cxz * czy) / det;
  const float c = (cxx * czy - cxz * cxy) / det;
  // The friction factor at s_ref, a + c s_ref / kZPerSlip; the slope c' / a per rad/s.
  const float factor = a + c * (static_cast<float>(s_ref_dr) / static_cast<float>(kZPerSlip));
  if (!(a > 0.0F && factor > 0.01F && factor < 100.0F)) return f;
  const float slope = c * (static_cast<float>(kSlipScale_dr) / static_cast<float>(kZPerSlip)) / a;
  if (!(slope > -1.0F && slope < 1.0F)) return f;
  // b = mean(y) - a mean(x) - c mean(z); the kiss shift -b / f(s_ref), 0.1 Nm.
  const float b =
      (static_cast<float>(s.sy) - a * static_cast<float>(s.sx) - c * static_cast<float>(s.sz)) *
      inv_n;
  const float shift = -b / factor;
  constexpr float kShiftLimit_dNm = 1.0e6F;  // keeps the conversion in range (NaN fails too)
  if (!(shift > -kShiftLimit_dNm && shift < kShiftLimit_dNm)) return f;
  f.shift_dNm = static_cast<std::int32_t>(shift);
  f.slope_e6 = static_cast<std::int32_t>(slope * 1.0e6F);
  f.factor_e4 = static_cast<std::int32_t>(factor * 1.0e4F);
  f.ok = true;
  return f;
}

}  // namespace dct::tcu
