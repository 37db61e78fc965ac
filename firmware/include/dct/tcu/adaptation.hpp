#pragma once
// Kiss-point and friction adaptation per clutch (issue 12 part 2; docs/controller.md,
// "Adaptation"). During the slip of a launch the clutch torque is measured from the engine,
//   y = T_c = T_e - J_e dw_d/dt                    (ECU torque estimate, drum acceleration)
// and the controller's own model predicts it from the measured clutch pressure p,
//   x = (p - p_kiss^) / c^,   c^ = 1 / (N_s R_m mu^ A)   (actuation.hpp, adapted values)
// A least-squares line y = f x + b over the launch (exact integer sums, 10 ms samples) gives
// the friction factor f (true / model torque per pressure) and, from its intercept, the kiss
// point's shift  dp = c^ (mean(x) - mean(y) / f). At the end of the launch (lock-up) both
// move towards the launch's value by a gain 1, 1/2, 1/3 then 1/4 (the first launches count
// most, later ones average out noise), within bounds around the calibration. Only a clutch
// that carries the torque alone is sampled (in TWO_CLUTCH: clutch 1 after clutch 2's release).
//
// The same samples give the mu-v slope monitor (mu_v_slope.hpp): the friction's relative
// slope against slip speed per clutch, with its own confidence (launches fitted). A launch
// whose slope is judder-prone (falling friction) takes its kiss and friction update from that
// three-parameter fit at the lowest sampled slip, where the clutch locks, instead of the
// launch-mean line (docs/controller.md, "Mu-v slope monitor").
//
// Allocation-free, fixed size (about 290 bytes), the same integer fit in both arithmetics;
// the 64-bit divisions and the binary32 solve run once per launch. The lock-up fit is spread
// over five 1 ms runs per clutch fitted (FitStep: the line and the slope's moments, the slope's
// solve in three parts, the update; docs/porting.md "The adapting launch"), so no single run
// carries it whole; Observe runs it in one call (tests, host tools) with the same operations,
// so the same numbers.

#include <cstddef>
#include <cstdint>

#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/launch_controller.hpp"
#include "dct/tcu/mu_v_slope.hpp"
#include "dct/tcu/sensor_inputs.hpp"

namespace dct::tcu {

// Integer encodings of the fit and of the NV record.
struct DeciNewtonMetreScale {  // 0.1 Nm
  static constexpr double kScale = 0.1;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = -100000;
  static constexpr std::int64_t kRawMax = 100000;
};
struct PascalScale {  // 1 Pa
  static constexpr double kScale = 1.0;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = -4000000;
  static constexpr std::int64_t kRawMax = 4000000;
};
struct DeciRadianPerSecondScale {  // 0.1 rad/s
  static constexpr double kScale = 0.1;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = -100000;
  static constexpr std::int64_t kRawMax = 100000;
};
struct TenThousandthScale {  // 1e-4
  static constexpr double kScale = 1e-4;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = 0;
  static constexpr std::int64_t kRawMax = 100000;
};

namespace adapt_detail {
// Bounds of the adapted values around the calibration: the kiss point +-100 kPa (twice the
// +-50 kPa shift of issue 12's target; a larger one is a fault, not wear), the friction factor
// 0.6 .. 1.5 (mu 0.078 .. 0.195 for the calibration's 0.13). Assumed, because they bound the
// issue's spread (+-20 % friction, plus the oil temperature's -7 %) with margin.
inline constexpr double kKissRange_Pa = 100.0e3;
inline constexpr std::int32_t kFrictionMin_e4 = 6000;
inline constexpr std::int32_t kFrictionMax_e4 = 15000;
// A launch's fit is used only with >= 20 samples (0.2 s of sole slip), a model-torque spread
// (standard deviation) of >= 10 Nm, a per-launch factor within 0.5 .. 2 and the slip above
// 10 rad/s (sliding friction, away from the lock-up). Assumed, because they reject launches
// too short or too flat to separate slope and intercept (tuned on the bench's launches).
inline constexpr std::int32_t kMinSamples = 20;
inline constexpr std::int32_t kMaxSamples = 1000;  // keeps every sum far inside int64
inline constexpr std::int64_t kMinSpread_dNm = 100;
inline constexpr std::int64_t kLaunchFactorMin_e4 = 5000;
inline constexpr std::int64_t kLaunchFactorMax_e4 = 20000;
inline constexpr double kMinSlip_rad_s = 10.0;
// Only samples where the clutch carries more than 5 Nm and the model predicts torque: under
// its kiss point a clutch carries nothing whatever the model says (a dead zone, not a line).
// Assumed, because well above the ECU estimate's resolution and the idle ripple.
inline constexpr double kMinTorque_Nm = 5.0;
inline constexpr double kStrategyPeriod_s = 0.010;
inline constexpr std::uint8_t kGainLaunches = 4;  // gain 1/min(launches + 1, 4)
// Mu-v slope monitor: the estimate's bound +-0.01 /(rad/s) (mu halves over 50 rad/s; the
// judder scenarios' curve falls by about 1.2e-3 /(rad/s), the nominal one rises by 0.7e-3), a
// launch's slope used within +-0.02 /(rad/s). Assumed, because twice and four times the
// steepest slope of the plant's allowed variation (mu_slope_delta_s_rad -1e-3 on mu 0.13).
inline constexpr std::int32_t kSlopeMax_e6 = 10000;
inline constexpr std::int32_t kLaunchSlopeMax_e6 = 20000;
// Judder-prone below -2e-4 /(rad/s): the friction falls by more than 2 % per 100 rad/s of
// slip. Assumed, because a sixth of the judder scenarios' slope and far from the nominal
// curve's +7e-4, while the launch-to-launch spread of the estimate is about 1e-4
// (docs/controller.md, "Mu-v slope monitor").
inline constexpr std::int32_t kJudderSlope_e6 = -200;
inline constexpr std::int64_t kSlopeRefSlip_dr = 100;  // 10 rad/s = kMinSlip_rad_s, 0.1 rad/s
}  // namespace adapt_detail

// Progress of the lock-up fit (Adaptation::FitStep).
enum class FitStatus : std::uint8_t {
  kIdle = 0,       // no fit pending
  kBusy = 1,       // one stage ran, more follow
  kUpdated = 2,    // the last stage ran and an estimate moved: apply and store them
  kUnchanged = 3,  // the last stage ran and no estimate moved (every launch fit out of bounds)
};

// What survives a reset, per clutch (NV record, adaptation_nv.hpp).
struct ClutchAdaptationRecord {
  std::int32_t kiss_pressure_Pa = 0;
  std::int32_t friction_e4 = 10000;  // friction factor x 1e4
  std::uint8_t launches = 0;         // launches adapted (the confidence), saturating at 255
  std::int32_t slope_e6 = 0;         // mu-v slope monitor: relative slope x 1e6, 1/(rad/s)
  std::uint8_t slope_launches = 0;   // launches whose slope was fitted (its confidence)
};

template <class A>
class Adaptation {
 public:
  using Pressure = typename A::Pressure;
  using Torque = typename A::Torque;
  using Ratio = typename A::Ratio;

  // Estimates = the calibration's (derived parameters p, engine inertia from the block).
  void Reset(const CalibrationBlock& c, const ControllerParams<A>& p) {
    *this = Adaptation{};
    inertia_per_period_ = FromFloat<typename A::SpeedGain>(
        c.Get(Param::kEngineInertia_kg_m2) / static_cast<float>(adapt_detail::kStrategyPeriod_s));
    for (int k = 0; k < 2; ++k) {
      cal_[k].kiss = p.clutch[k].kiss_pressure;
      cal_[k].per_torque = p.clutch[k].pressure_per_torque;
      est_[k].kiss = cal_[k].kiss;
      est_[k].friction = Lit<Ratio>(1.0);
      est_[k].per_torque = cal_[k].per_torque;
    }
  }

  // Takes a stored record if every value lies inside the bounds; false (nothing changed) if not.
  [[nodiscard]] bool Load(const ClutchAdaptationRecord (&r)[2]) {
    for (int k = 0; k < 2; ++k) {
      const Pressure kiss = FromScaled<Pressure, PascalScale>(r[k].kiss_pressure_Pa);
      if (r[k].friction_e4 < adapt_detail::kFrictionMin_e4 ||
          r[k].friction_e4 > adapt_detail::kFrictionMax_e4 || !InKissRange(k, kiss) ||
          r[k].slope_e6 < -adapt_detail::kSlopeMax_e6 ||
          r[k].slope_e6 > adapt_detail::kSlopeMax_e6) {
        return false;
      }
    }
    for (int k = 0; k < 2; ++k) {
      est_[k].kiss = FromScaled<Pressure, PascalScale>(r[k].kiss_pressure_Pa);
      est_[k].friction = FromScaled<Ratio, TenThousandthScale>(r[k].friction_e4);
      est_[k].launches = r[k].launches;
      est_[k].slope_e6 = r[k].slope_e6;
      est_[k].slope_launches = r[k].slope_launches;
      est_[k].per_torque = Slope(k);
    }
    return true;
  }

  void Store(ClutchAdaptationRecord (&r)[2]) const {
    for (int k = 0; k < 2; ++k) {
      r[k].kiss_pressure_Pa = ToScaled<PascalScale>(est_[k].kiss);
      r[k].friction_e4 = ToScaled<TenThousandthScale>(est_[k].friction);
      r[k].launches = est_[k].launches;
      r[k].slope_e6 = est_[k].slope_e6;
      r[k].slope_launches = est_[k].slope_launches;
    }
  }

  // The adapted kiss point and torque-to-pressure slope into the controller's parameters.
  void Apply(ControllerParams<A>& p) const {
    for (int k = 0; k < 2; ++k) {
      p.clutch[k].kiss_pressure = est_[k].kiss;
      p.clutch[k].pressure_per_torque = est_[k].per_torque;
    }
  }

  // 10 ms, after the clutch task, with the whole lock-up fit in this call. True when a launch
  // just locked and an estimate moved (the caller applies and persists them).
  [[nodiscard]] bool Observe(const SensorInputs<A>& in, const ControllerState<A>& s) {
    const bool caught_up = ObserveDeferred(in, s);
    return FinishFit() == FitStatus::kUpdated || caught_up;
  }

  // 10 ms, after the clutch task; a lock-up only starts the fit (fit_pending), which FitStep
  // advances one stage per call. A fit still pending here (runs lost to overruns) is finished
  // first, so the sums it reads are never those of a later launch: true when that moved an
  // estimate.
  [[nodiscard]] bool ObserveDeferred(const SensorInputs<A>& in, const ControllerState<A>& s) {
    const bool caught_up = FinishFit() == FitStatus::kUpdated;
    const bool sliding = s.phase == Phase::kSlip || s.phase == Phase::kSync;
    const typename A::Speed drum = s.slip_mean + s.hub_mean;  // 40 ms mean drum speed
    if (sliding) {
      if (last_phase_ != Phase::kSlip && last_phase_ != Phase::kSync) ClearSums();  // a new launch
      constexpr typename A::Speed kMinSlip = Lit<typename A::Speed>(adapt_detail::kMinSlip_rad_s);
      constexpr Torque kMinTorque = Lit<Torque>(adapt_detail::kMinTorque_Nm);
      const Torque inertial = Cast<Torque>(inertia_per_period_ * (drum - last_drum_));
      const Torque measured = delayed_engine_torque_ - inertial;
      // Each clutch's own slip for the slope: clutch 1 the 40 ms mean (centred 20 ms back, as
      // the delayed model torque), clutch 2 its 1 ms slip from 20 ms back.
      const typename A::Speed slip[2] = {s.slip_mean, delayed_slip2_};
      delayed_slip2_ = previous_slip2_;
      previous_slip2_ = in.drum_speed - in.shaft2_speed;
      for (int k = 0; k < 2; ++k) {
        const bool alone = s.engaged[k] && !s.engaged[1 - k];
        const Pressure p = k == 0 ? in.clutch1_pressure : in.clutch2_pressure;
        const Torque model = alone ? Div<Torque>(p - est_[k].kiss, est_[k].per_torque) : Torque{};
        if (history_ >= 2 && alone && delayed_alone_[k] && s.slip_mean > kMinSlip &&
            !s.pressure_open_loop[k] && measured > kMinTorque && delayed_model_[k] > Torque{}) {
          Add(k, delayed_model_[k], measured, slip[k]);
        }
        // The 40 ms mean's difference is centred 25 ms back: pair it with the 20 ms-old
        // pressure and engine torque.
        delayed_model_[k] = previous_model_[k];
        previous_model_[k] = model;
        delayed_alone_[k] = previous_alone_[k];
        previous_alone_[k] = alone && s.slip_mean > kMinSlip;
      }
      if (history_ < 2) ++history_;
    } else {
      history_ = 0;
      if (s.phase == Phase::kLocked && last_phase_ != Phase::kLocked) {
        fit_updated_ = false;
        BeginFit(0);
      }
      if (s.phase != Phase::kLocked) ClearSums();
    }
    delayed_engine_torque_ = previous_engine_torque_;
    previous_engine_torque_ = s.engine_torque;
    last_drum_ = drum;
    last_phase_ = s.phase;
    return caught_up;
  }

  [[nodiscard]] bool fit_pending() const { return stage_ != FitStage::kNone; }

  // Every stage still pending, in this call; kIdle when none was.
  FitStatus FinishFit() {
    FitStatus status = FitStatus::kIdle;
    while (fit_pending()) status = FitStep();
    return status;
  }

  // One stage of the pending lock-up fit (kIdle when none): per clutch with enough samples and
  // spread, the line's factor and the slope's moments, the slope's solve in up to three
  // stages (SlopeSolver), then the bounded update: five stages for a clutch whose slope fits.
  [[nodiscard]] FitStatus FitStep() {
    if (stage_ == FitStage::kNone) return FitStatus::kIdle;
    const int k = fit_clutch_;
    const Sums& s = sums_[k];
    switch (stage_) {
      case FitStage::kMoments: {
        const std::int64_t n = s.n;
        line_factor_e4_ = (n * s.sxy - s.sx * s.sy) * 10000 / (n * s.sxx - s.sx * s.sx);
        solver_.Start(MomentsOf(s));
        stage_ = solver_.done() ? FitStage::kUpdate : FitStage::kSolve;
        break;
      }
      case FitStage::kSolve:
        if (solver_.Step(s, adapt_detail::kSlopeRefSlip_dr)) stage_ = FitStage::kUpdate;
        break;
      case FitStage::kUpdate:
        fit_updated_ = Update(k) || fit_updated_;
        BeginFit(k + 1);
        break;
      case FitStage::kNone:
        break;
    }
    if (stage_ != FitStage::kNone) return FitStatus::kBusy;
    return fit_updated_ ? FitStatus::kUpdated : FitStatus::kUnchanged;
  }

  [[nodiscard]] Pressure kiss_pressure(int k) const { return est_[k].kiss; }
  [[nodiscard]] Ratio friction(int k) const { return est_[k].friction; }
  [[nodiscard]] std::uint8_t launches(int k) const { return est_[k].launches; }
  [[nodiscard]] std::int32_t samples(int k) const { return sums_[k].n; }
  // Mu-v slope monitor: the relative slope estimate (x 1e6, 1/(rad/s)), its confidence, and
  // whether the clutch is judder-prone (a fitted slope under kJudderSlope_e6).
  [[nodiscard]] std::int32_t mu_slope_e6(int k) const { return est_[k].slope_e6; }
  [[nodiscard]] std::uint8_t slope_launches(int k) const { return est_[k].slope_launches; }
  [[nodiscard]] bool judder_prone(int k) const {
    return est_[k].slope_launches > 0U && est_[k].slope_e6 < adapt_detail::kJudderSlope_e6;
  }

 private:
  using Sums = SlopeSums;  // 0.1 Nm, 0.01 Nm^2; z = x s / 16 (mu_v_slope.hpp)
  enum class FitStage : std::uint8_t { kNone, kMoments, kSolve, kUpdate };
  struct Estimate {
    Pressure kiss{};
    Ratio friction{};
    typename A::PressurePerTorque per_torque{};  // Pa/Nm, the calibration's / friction
    std::uint8_t launches = 0;
    std::int32_t slope_e6 = 0;
    std::uint8_t slope_launches = 0;
  };
  struct Calibration {
    Pressure kiss{};
    typename A::PressurePerTorque per_torque{};
  };

  [[nodiscard]] typename A::PressurePerTorque Slope(int k) const {
    return Div<typename A::PressurePerTorque>(cal_[k].per_torque, est_[k].friction);
  }
  [[nodiscard]] bool InKissRange(int k, Pressure kiss) const {
    constexpr Pressure kRange = Lit<Pressure>(adapt_detail::kKissRange_Pa);
    return kiss >= cal_[k].kiss - kRange && kiss <= cal_[k].kiss + kRange;
  }
  void Add(int k, Torque model, Torque measured, typename A::Speed slip) {
    Sums& s = sums_[k];
    if (s.n >= adapt_detail::kMaxSamples) return;
    // 0 < x <= 1000 Nm, |y| < 2^17 (0.1 Nm), 0 <= slip <= 400 rad/s: 0 <= z < 2^22, so the
    // n^2 covariances of FitSlope stay under 2^63 for n <= kMaxSamples.
    const std::int64_t x = Clamp<std::int64_t>(ToScaled<DeciNewtonMetreScale>(model), 0, 10000);
    const std::int64_t y = ToScaled<DeciNewtonMetreScale>(measured);
    const std::int64_t slip_dr =
        Clamp<std::int64_t>(ToScaled<DeciRadianPerSecondScale>(slip), 0, 4000);
    const std::int64_t z = x * slip_dr / slope_detail::kZPerSlip;
    ++s.n;
    s.sx += x;
    s.sy += y;
    s.sz += z;
    s.sxx += x * x;
    s.sxy += x * y;
    s.sxz += x * z;
    s.szz += z * z;
    s.szy += z * y;
  }
  void ClearSums() {
    for (Sums& s : sums_) s = Sums{};
  }

  // A clutch's launch is fitted only with >= kMinSamples samples and a model-torque spread of
  // >= kMinSpread_dNm (n^2 var(x) below: the line's denominator).
  [[nodiscard]] bool Fittable(int k) const {
    const Sums& s = sums_[k];
    if (s.n < adapt_detail::kMinSamples) return false;
    const std::int64_t n = s.n;
    const std::int64_t denominator = n * s.sxx - s.sx * s.sx;  // n^2 var(x)
    return denominator >= n * n * adapt_detail::kMinSpread_dNm * adapt_detail::kMinSpread_dNm;
  }
  // The fit's first stage for the first fittable clutch from `from` on; none: the fit is done.
  void BeginFit(int from) {
    stage_ = FitStage::kNone;
    for (int k = from; k < 2; ++k) {
      if (Fittable(k)) {
        fit_clutch_ = static_cast<std::uint8_t>(k);
        stage_ = FitStage::kMoments;
        return;
      }
    }
  }

  // The launch's line y = f x + b (its factor from the kMoments stage, the slope fit from kSolve)
  // and the bounded update of clutch k's estimate.
  bool Update(int k) {
    const Sums& s = sums_[k];
    const std::int64_t n = s.n;
    std::int64_t factor_e4 = line_factor_e4_;
    // Kiss shift in model torque: mean(x) - mean(y) / f, 0.1 Nm.
    std::int64_t shift_dNm = 0;
    Estimate& e = est_[k];
    // The mu-v slope: a judder-prone launch (friction falling with slip) takes the factor and
    // the kiss shift at the lowest sampled slip, where the clutch locks: the launch-mean line
    // would under-read the friction there and the clutch would grab (docs/controller.md).
    const SlopeFit& slope = solver_.fit();
    const bool slope_ok = slope.ok && slope.slope_e6 >= -adapt_detail::kLaunchSlopeMax_e6 &&
                          slope.slope_e6 <= adapt_detail::kLaunchSlopeMax_e6;
    if (slope_ok && slope.slope_e6 < adapt_detail::kJudderSlope_e6) {
      factor_e4 = slope.factor_e4;
      shift_dNm = slope.shift_dNm;
    } else if (factor_e4 > 0) {
      shift_dNm = (s.sx - s.sy * 10000 / factor_e4) / n;
    }
    if (factor_e4 < adapt_detail::kLaunchFactorMin_e4 ||
        factor_e4 > adapt_detail::kLaunchFactorMax_e4) {
      return false;
    }
    constexpr Ratio kGain[adapt_detail::kGainLaunches] = {Lit<Ratio>(1.0), Lit<Ratio>(0.5),
                                                          Lit<Ratio>(1.0 / 3.0), Lit<Ratio>(0.25)};
    const Ratio gain =
        kGain[e.launches < adapt_detail::kGainLaunches ? e.launches
                                                       : adapt_detail::kGainLaunches - 1];
    const Torque shift =
        FromScaled<Torque, DeciNewtonMetreScale>(static_cast<std::int32_t>(Clamp<std::int64_t>(
            shift_dNm, DeciNewtonMetreScale::kRawMin, DeciNewtonMetreScale::kRawMax)));
    const Pressure kiss_shift = Cast<Pressure>(e.per_torque * shift);
    constexpr Pressure kRange = Lit<Pressure>(adapt_detail::kKissRange_Pa);
    e.kiss = Clamp(e.kiss + Cast<Pressure>(gain * kiss_shift), cal_[k].kiss - kRange,
                   cal_[k].kiss + kRange);
    constexpr Ratio kOne = Lit<Ratio>(1.0);
    const Ratio launch_factor =
        FromScaled<Ratio, TenThousandthScale>(static_cast<std::int32_t>(factor_e4));
    const Ratio step = kOne + Cast<Ratio>(gain * (launch_factor - kOne));
    e.friction = Clamp(Cast<Ratio>(e.friction * step),
                       FromScaled<Ratio, TenThousandthScale>(adapt_detail::kFrictionMin_e4),
                       FromScaled<Ratio, TenThousandthScale>(adapt_detail::kFrictionMax_e4));
    e.per_torque = Slope(k);
    if (e.launches < 255U) ++e.launches;
    if (slope_ok) {  // the slope estimate moves by the same gain schedule, its own count
      const std::int32_t divisor = e.slope_launches < adapt_detail::kGainLaunches
                                       ? e.slope_launches + 1
                                       : adapt_detail::kGainLaunches;
      e.slope_e6 = Clamp<std::int32_t>(e.slope_e6 + (slope.slope_e6 - e.slope_e6) / divisor,
                                       -adapt_detail::kSlopeMax_e6, adapt_detail::kSlopeMax_e6);
      if (e.slope_launches < 255U) ++e.slope_launches;
    }
    return true;
  }

  Calibration cal_[2]{};
  Estimate est_[2]{};
  Sums sums_[2]{};
  typename A::SpeedGain inertia_per_period_{};  // J_e / 10 ms, Nm per rad/s of change
  typename A::Speed last_drum_{};
  Torque previous_engine_torque_{};
  Torque delayed_engine_torque_{};
  typename A::Speed previous_slip2_{};
  typename A::Speed delayed_slip2_{};
  Torque previous_model_[2]{};
  Torque delayed_model_[2]{};
  bool previous_alone_[2] = {false, false};
  bool delayed_alone_[2] = {false, false};
  std::uint8_t history_ = 0;
  Phase last_phase_ = Phase::kReady;
  // The pending lock-up fit: its stage and clutch, and what the earlier stages computed.
  FitStage stage_ = FitStage::kNone;
  std::uint8_t fit_clutch_ = 0;
  bool fit_updated_ = false;
  std::int64_t line_factor_e4_ = 0;
  SlopeSolver solver_{};
};

}  // namespace dct::tcu
