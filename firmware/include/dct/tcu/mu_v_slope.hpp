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
// per launch, spread over 1 ms runs after the lock-up (MomentsOf, SlopeSolver). (An all-integer
// solve cost 1.2 KiB more on the M3.)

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

// n times the covariances of one launch's sums, the fit's first half (adaptation.hpp runs the
// two halves in separate 1 ms runs). ok false with fewer than 3 samples.
struct SlopeMoments {
  bool ok = false;
  float inv_n = 0.0F;
  float cxx = 0.0F, czz = 0.0F, cxz = 0.0F, cxy = 0.0F, czy = 0.0F;
};

[[nodiscard]] constexpr SlopeMoments MomentsOf(const SlopeSums& s) {
  SlopeMoments m;
  const std::int64_t n = s.n;
  if (n < 3) return m;
  // n^2 times the covariances, exact: 0 <= x <= 10^4, |y| < 2^17, 0 <= z < 2^22, n <= 1000
  // keep each under 2^63. Then n times the covariances in binary32 (< 2^54: every product
  // below stays far inside float's range).
  m.inv_n = 1.0F / static_cast<float>(n);
  m.cxx = static_cast<float>(n * s.sxx - s.sx * s.sx) * m.inv_n;
  m.czz = static_cast<float>(n * s.szz - s.sz * s.sz) * m.inv_n;
  m.cxz = static_cast<float>(n * s.sxz - s.sx * s.sz) * m.inv_n;
  m.cxy = static_cast<float>(n * s.sxy - s.sx * s.sy) * m.inv_n;
  m.czy = static_cast<float>(n * s.szy - s.sz * s.sy) * m.inv_n;
  m.ok = true;
  return m;
}

// The fit's second half, the 2 x 2 solve and the factor, slope and kiss shift at slip s_ref
// (0.1 rad/s), in three parts of one or two binary32 divisions each (on a core without FPU about
// 600 instructions a part), so that a caller can spread it over 1 ms runs (adaptation.hpp). The
// fit is not ok when the regressors are too collinear or the factor comes out non-positive.
class SlopeSolver {
 public:
  constexpr void Start(const SlopeMoments& m) {
    m_ = m;
    fit_ = SlopeFit{};
    part_ = m.ok ? 1 : 0;
  }
  [[nodiscard]] constexpr bool done() const { return part_ == 0; }
  [[nodiscard]] constexpr const SlopeFit& fit() const { return fit_; }

  // One part (nothing when done); true when the solve is complete.
  constexpr bool Step(const SlopeSums& s, std::int64_t s_ref_dr) {
    using namespace slope_detail;
    if (part_ == 1) {
      det_ = m_.cxx * m_.czz - m_.cxz * m_.cxz;
      if (!(m_.cxx > 0.0F && m_.czz > 0.0F && det_ > 0.0F &&
            det_ * static_cast<float>(kMinConditionInverse) >= m_.cxx * m_.czz)) {
        part_ = 0;
        return true;
      }
      a_ = (m_.cxy * m_.czz - m_.cxz * m_.czy) / det_;
      part_ = 2;
      return false;
    }
    if (part_ == 2) {
      c_ = (m_.cxx * m_.czy - m_.cxz * m_.cxy) / det_;
      // The friction factor at s_ref, a + c s_ref / kZPerSlip; the slope c' / a per rad/s.
      factor_ = a_ + c_ * (static_cast<float>(s_ref_dr) / static_cast<float>(kZPerSlip));
      part_ = 0;
      if (!(a_ > 0.0F && factor_ > 0.01F && factor_ < 100.0F)) return true;
      slope_ = c_ * (static_cast<float>(kSlipScale_dr) / static_cast<float>(kZPerSlip)) / a_;
      if (!(slope_ > -1.0F && slope_ < 1.0F)) return true;
      part_ = 3;
      return false;
    }
    if (part_ == 3) {
      part_ = 0;
      // b = mean(y) - a mean(x) - c mean(z); the kiss shift -b / f(s_ref), 0.1 Nm.
      const float b = (static_cast<float>(s.sy) - a_ * static_cast<float>(s.sx) -
                       c_ * static_cast<float>(s.sz)) *
                      m_.inv_n;
      const float shift = -b / factor_;
      constexpr float kShiftLimit_dNm = 1.0e6F;  // keeps the conversion in range (NaN fails too)
      if (!(shift > -kShiftLimit_dNm && shift < kShiftLimit_dNm)) return true;
      fit_.shift_dNm = static_cast<std::int32_t>(shift);
      fit_.slope_e6 = static_cast<std::int32_t>(slope_ * 1.0e6F);
      fit_.factor_e4 = static_cast<std::int32_t>(factor_ * 1.0e4F);
      fit_.ok = true;
    }
    return true;
  }

 private:
  SlopeMoments m_{};
  SlopeFit fit_{};
  float det_ = 0.0F, a_ = 0.0F, c_ = 0.0F, factor_ = 0.0F, slope_ = 0.0F;
  std::uint8_t part_ = 0;  // the next part, 0: done
};

// The whole fit at slip s_ref (0.1 rad/s). Needs n >= 3.
[[nodiscard]] constexpr SlopeFit FitSlope(const SlopeSums& s, std::int64_t s_ref_dr) {
  SlopeSolver solver;
  solver.Start(MomentsOf(s));
  while (!solver.done()) (void)solver.Step(s, s_ref_dr);
  return solver.fit();
}

}  // namespace dct::tcu
