#pragma once
// Thermal derating per clutch (issue 12 part 2; docs/controller.md, "Thermal derating").
// PT_CLUTCH_THERMAL (100 ms, DCT_IO) gives each pack's temperature T_k. Each clutch's
// derating factor is
//   d_k = 1 - clamp(T_k - T_start, 0, T_full - T_start) / (T_full - T_start) x (1 - d_min)
// in integer 0.1 C and 1e-4 (the same numbers in both builds). Applied in ready only (never
// under a launch), on slot 7 of the 10 ms window (the run the frame lands on in the SIL: no
// MAC, strategy, plausibility or fault-memory work), and only when a factor changed:
//   - the launch: the engine speed target's excess over idle x d_launch, d_launch =
//     min(d_1, d_2) (a launch's slip work grows with the slip speed; the launch mode is only
//     chosen at the launch, so both clutches count);
//   - the two-clutch split moves away from the hotter clutch by the factors' difference:
//     clutch 1 hotter -> share + (share_max - share)(d_2 - d_1), clutch 2 hotter ->
//     share x (1 - (d_1 - d_2)); clutch 2's release time stays the calibration's.
// With both factors 1 every parameter is the calibration's, bit for bit. A frame failing its
// length, E2E or range check is ignored; after the catalogue's timeout without a good frame
// the temperatures count as unknown: the derating in force is kept (no new decisions on stale
// data) and TCU_CLUTCH_THERMAL reports them invalid. Not a fault: a lost temperature sensor
// never opens the clutches.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/signal_scale.hpp"

namespace dct::tcu {

namespace thermal_detail {
// The derating's calibration. Assumed, because no pack temperature limit is published for
// this transmission: T_start where wet DCT packs are commonly first protected, T_full well
// before the oil's own limit in the pack, d_min keeping a launch possible (the engine speed
// target keeps 60 % of its excess over idle).
inline constexpr std::int32_t kStart_dC = 1300;      // T_start 130 C: derating begins
inline constexpr std::int32_t kFull_dC = 1800;       // T_full 180 C: full derating
inline constexpr std::int32_t kMinFactor_e4 = 6000;  // d_min 0.6
inline constexpr std::int32_t kOne_e4 = 10000;       // d = 1: not derated
inline constexpr double kShareMax = 0.8;  // the calibration's upper bound of TwoClutchShare
inline constexpr std::int32_t kSpan_dC = kFull_dC - kStart_dC;
static_assert(kSpan_dC > 0 && kMinFactor_e4 > 0 && kMinFactor_e4 <= kOne_e4, "derating range");

// 1e-4 x d for a temperature in 0.1 C.
[[nodiscard]] constexpr std::int32_t Factor_e4(std::int32_t t_dC) {
  std::int32_t over_dC = t_dC - kStart_dC;
  if (over_dC <= 0) return kOne_e4;
  if (over_dC > kSpan_dC) over_dC = kSpan_dC;
  return kOne_e4 - over_dC * (kOne_e4 - kMinFactor_e4) / kSpan_dC;
}

// The catalogue's temperature encoding (raw 0.1 C, offset -40 C) as integers.
inline constexpr std::int32_t kRawOffset_dC = -400;
static_assert(can::pt_clutch_thermal::kClutch1Temperature.scale == 0.1 &&
                  can::pt_clutch_thermal::kClutch1Temperature.offset == -40.0 &&
                  can::tcu_clutch_thermal::kClutch1Temperature.scale == 0.1 &&
                  can::tcu_clutch_thermal::kClutch1Temperature.offset == -40.0,
              "temperatures in 0.1 C from -40 C");
}  // namespace thermal_detail

inline constexpr std::uint32_t kThermalApplySlot = 7;  // the 1 ms run of the 10 ms window

template <class A>
class Thermal {
 public:
  using Ratio = typename A::Ratio;
  using Speed = typename A::Speed;
  using Table = decltype(ControllerParams<A>::target);

  // Remembers the calibration's values the derating scales (call after DeriveParams and the
  // adaptation, which touches none of them).
  void Reset(const ControllerParams<A>& p, std::uint64_t now_us) {
    *this = Thermal{};
    cal_target_ = p.target;
    cal_share_ = p.two_clutch_share;
    cal_release_step_ = p.share_release_step;
    idle_speed_ = p.idle_speed;
    // share_release_step = share x dt / release time: keep its part per share.
    release_per_share_ = p.two_clutch_share > Ratio{}
                             ? Div<Ratio>(p.share_release_step, p.two_clutch_share)
                             : Ratio{};
    last_good_us_ = now_us;
  }

  // One PT_CLUTCH_THERMAL frame: used when classic, of its length, E2E-valid and every signal
  // in range; anything else is ignored.
  void Accept(const hal::CanFrame& f, std::uint64_t now_us) {
    namespace m = can::pt_clutch_thermal;
    if (f.fd || f.dlc != can::kPtClutchThermal.dlc) return;
    if (!can::E2eStatusIsUsable(rx_.Check(can::kPtClutchThermal, f))) return;
    const std::uint64_t word = can::LoadPayload(f.data);
    std::int32_t raw[3] = {};
    if (!ReadRaw<m::kClutch1Temperature>(word, raw[0]) ||
        !ReadRaw<m::kClutch2Temperature>(word, raw[1]) ||
        !ReadRaw<m::kOilTemperature>(word, raw[2])) {
      return;
    }
    for (int k = 0; k < 2; ++k) {
      temperature_dC_[k] = raw[k] + thermal_detail::kRawOffset_dC;
      const std::int32_t d_e4 = thermal_detail::Factor_e4(temperature_dC_[k]);
      if (d_e4 != factor_e4_[k]) pending_ = true;
      factor_e4_[k] = d_e4;
    }
    valid_ = true;
    last_good_us_ = now_us;
  }

  // The timeout, and (slot 7, in ready, a factor changed) the derating into the controller's
  // parameters. True when it applied.
  bool Step(ControllerParams<A>& p, bool ready, std::uint32_t window_slot, std::uint64_t now_us) {
    if (valid_ &&
        now_us - last_good_us_ > std::uint64_t{can::kPtClutchThermal.timeout_ms} * 1000U) {
      valid_ = false;  // unknown: the derating in force stays
      ++timeouts_;
    }
    if (!pending_ || !ready || window_slot != kThermalApplySlot) return false;
    pending_ = false;
    Apply(p);
    return true;
  }

  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] std::int32_t temperature_dC(int k) const { return temperature_dC_[k]; }
  [[nodiscard]] std::int32_t factor_e4(int k) const { return factor_e4_[k]; }  // received
  [[nodiscard]] std::int32_t applied_factor_e4(int k) const { return applied_e4_[k]; }
  [[nodiscard]] std::int32_t applied_launch_e4() const { return applied_launch_e4_; }
  [[nodiscard]] bool derated(int k) const { return applied_e4_[k] < thermal_detail::kOne_e4; }
  [[nodiscard]] std::uint32_t timeouts() const { return timeouts_; }

 private:
  void Apply(ControllerParams<A>& p) {
    using thermal_detail::kOne_e4;
    applied_e4_[0] = factor_e4_[0];
    applied_e4_[1] = factor_e4_[1];
    applied_launch_e4_ = Min(factor_e4_[0], factor_e4_[1]);
    p.target = cal_target_;
    if (applied_launch_e4_ < kOne_e4) {
      // y -> idle + d (y - idle) is affine, so every segment's slope scales by d too: no
      // division (the table's Prepare) in the firmware's step.
      const Ratio d = Factor(applied_launch_e4_);
      constexpr std::size_t kPoints = decltype(p.target)::kPoints;
      for (std::size_t i = 0; i < kPoints; ++i) {
        p.target.y[i] = idle_speed_ + Cast<Speed>(d * (cal_target_.y[i] - idle_speed_));
      }
      for (std::size_t i = 0; i + 1 < kPoints; ++i) {
        p.target.slope[i] = ScaleSlope(cal_target_.slope[i], d);
      }
    }
    p.two_clutch_share = cal_share_;
    p.share_release_step = cal_release_step_;
    const std::int32_t hotter1_e4 = factor_e4_[1] - factor_e4_[0];  // > 0: clutch 1 the hotter
    if (hotter1_e4 == 0) return;  // the calibration's split, exactly
    if (hotter1_e4 > 0) {
      constexpr Ratio kShareMax = Lit<Ratio>(thermal_detail::kShareMax);
      p.two_clutch_share =
          cal_share_ + Cast<Ratio>(Factor(hotter1_e4) * Max(kShareMax - cal_share_, Ratio{}));
    } else {
      p.two_clutch_share = Cast<Ratio>(Factor(kOne_e4 + hotter1_e4) * cal_share_);
    }
    p.share_release_step = Cast<Ratio>(p.two_clutch_share * release_per_share_);
  }

  // 1e-4 x d as a Ratio.
  [[nodiscard]] static Ratio Factor(std::int32_t e4) {
    return FromScaled<Ratio, TenThousandthScale>(e4);
  }

  // A segment's slope times d (0 < d < 1).
  template <class S>
  [[nodiscard]] static S ScaleSlope(S s, Ratio d) {
    if constexpr (std::is_same_v<S, float>) {
      return s * d;
    } else {
      S out = s;
      out.mantissa = static_cast<std::int32_t>(
          fx::ShiftRightRound(std::int64_t{s.mantissa} * d.raw(), Ratio::kFracBits));
      return out;
    }
  }

  Table cal_target_{};
  Ratio cal_share_{};
  Ratio cal_release_step_{};
  Ratio release_per_share_{};
  Speed idle_speed_{};
  can::E2eReceiver rx_{};
  std::int32_t temperature_dC_[2] = {0, 0};
  std::int32_t factor_e4_[2] = {thermal_detail::kOne_e4, thermal_detail::kOne_e4};
  std::int32_t applied_e4_[2] = {thermal_detail::kOne_e4, thermal_detail::kOne_e4};
  std::int32_t applied_launch_e4_ = thermal_detail::kOne_e4;
  std::uint64_t last_good_us_ = 0;
  std::uint32_t timeouts_ = 0;
  bool valid_ = false;
  bool pending_ = false;
};

// TCU_CLUTCH_THERMAL, 100 ms on the run with period % 100 == kThermalFramePhase (slot 7 of
// its window, 70 ms after PT_CLUTCH_THERMAL lands and 20 ms after TCU_ADAPTATION): the
// temperatures the TCU last received, which clutches it derates, the launch's factor in
// force and whether the temperatures are current. Classic, E2E, not SecOC-secured (as
// TCU_ADAPTATION: no ECU acts on it).
inline constexpr std::uint32_t kThermalFrameDivider =
    std::uint32_t{can::kTcuClutchThermal.cycle_ms} / can::kPtClutchFast.cycle_ms;
inline constexpr std::uint32_t kThermalFramePhase = 77;
static_assert(kThermalFramePhase < kThermalFrameDivider &&
                  kThermalFramePhase % 10 == kThermalApplySlot,
              "a phase inside the cycle, on the slot the derating runs in");

template <class A>
[[nodiscard]] constexpr hal::CanFrame PackThermal(const Thermal<A>& t, can::E2eSender& sender) {
  namespace s = can::tcu_clutch_thermal;
  constexpr std::int32_t kRawMax =
      static_cast<std::int32_t>(SignalScale<s::kClutch1Temperature>::kRawMax);
  constexpr std::int32_t kLaunchRawPerE4 = 10;  // LaunchDerating in 0.001
  hal::CanFrame f;
  f.id = can::kTcuClutchThermal.id;
  f.dlc = can::kTcuClutchThermal.dlc;
  std::uint64_t word = 0;
  const std::int32_t raw1 =
      Clamp(t.temperature_dC(0) - thermal_detail::kRawOffset_dC, std::int32_t{0}, kRawMax);
  const std::int32_t raw2 =
      Clamp(t.temperature_dC(1) - thermal_detail::kRawOffset_dC, std::int32_t{0}, kRawMax);
  PutRaw<s::kClutch1Temperature>(word, static_cast<std::uint32_t>(raw1));
  PutRaw<s::kClutch2Temperature>(word, static_cast<std::uint32_t>(raw2));
  PutRaw<s::kClutch1Derated>(word, t.derated(0) ? 1U : 0U);
  PutRaw<s::kClutch2Derated>(word, t.derated(1) ? 1U : 0U);
  PutRaw<s::kLaunchDerating>(
      word,
      static_cast<std::uint32_t>((t.applied_launch_e4() + kLaunchRawPerE4 / 2) / kLaunchRawPerE4));
  PutRaw<s::kTemperatureValid>(word, t.valid() ? 1U : 0U);
  can::StorePayload(word, f.data);
  sender.Protect(can::kTcuClutchThermal, f);
  return f;
}

}  // namespace dct::tcu
