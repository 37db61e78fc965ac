#pragma once
// TCU_ADAPTATION (docs/can-bus.md; docs/controller.md, "Adaptation"): what the adaptation
// holds per clutch: the kiss-point estimate (1 kPa on the bus), the friction factor (true /
// model torque per pressure, so the torque-to-pressure slope in force is the calibration's
// over it; 0.001) and its confidence, the launches adapted (saturating at 7 on the bus: the
// update gain is settled after 4). Sent every 100 ms on the run with period % 100 ==
// kAdaptationFramePhase, slot 7 of its 10 ms window: in the SIL's timing no MAC, strategy,
// plausibility, fault-memory or NV work runs there, so the packing never adds to a heavy
// run. Classic and E2E-protected, not SecOC-secured: no ECU acts on it (it is for the bench
// and service tools) and a MAC costs about 700 instructions (docs/porting.md).

#include <cstdint>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/signal_scale.hpp"

namespace dct::tcu {

inline constexpr std::uint32_t kAdaptationFrameDivider =  // 1 ms periods per frame
    std::uint32_t{can::kTcuAdaptation.cycle_ms} / can::kPtClutchFast.cycle_ms;
// Slot 7, and half a cycle away from the run PT_CLUTCH_THERMAL lands on (period % 100 == 7
// in the SIL), which has work of its own once the TCU reads the temperatures.
inline constexpr std::uint32_t kAdaptationFramePhase = 57;
static_assert(kAdaptationFramePhase < kAdaptationFrameDivider, "a phase inside the cycle");

namespace adapt_frame_detail {
template <const can::SignalSpec& kKiss, const can::SignalSpec& kFriction,
          const can::SignalSpec& kLaunches, class A>
constexpr void PutClutch(std::uint64_t& word, const Adaptation<A>& a, int k) {
  constexpr std::uint32_t kLaunchesMax = (1U << kLaunches.length_bits) - 1U;
  PutRaw<kKiss>(word, static_cast<std::uint32_t>(ToScaled<SignalScale<kKiss>>(a.kiss_pressure(k))));
  PutRaw<kFriction>(word,
                    static_cast<std::uint32_t>(ToScaled<SignalScale<kFriction>>(a.friction(k))));
  const std::uint32_t launches = a.launches(k);
  PutRaw<kLaunches>(word, launches > kLaunchesMax ? kLaunchesMax : launches);
}
}  // namespace adapt_frame_detail

template <class A>
[[nodiscard]] constexpr hal::CanFrame PackAdaptation(const Adaptation<A>& a,
                                                     can::E2eSender& sender) {
  namespace s = can::tcu_adaptation;
  hal::CanFrame f;
  f.id = can::kTcuAdaptation.id;
  f.dlc = can::kTcuAdaptation.dlc;
  std::uint64_t word = 0;
  adapt_frame_detail::PutClutch<s::kClutch1KissPressure, s::kClutch1FrictionFactor,
                                s::kClutch1AdaptedLaunches>(word, a, 0);
  adapt_frame_detail::PutClutch<s::kClutch2KissPressure, s::kClutch2FrictionFactor,
                                s::kClutch2AdaptedLaunches>(word, a, 1);
  can::StorePayload(word, f.data);
  sender.Protect(can::kTcuAdaptation, f);
  return f;
}

// TCU_MU_SLOPE (docs/controller.md, "Mu-v slope monitor"): per clutch the slope estimate
// (1e-5 /(rad/s), the estimate's 1e-6 truncated), judder-prone and the launches fitted
// (saturating at 7). Every 100 ms on period % 100 == kMuSlopeFramePhase, slot 7 as
// TCU_ADAPTATION (57) and TCU_CLUTCH_THERMAL (77).
inline constexpr std::uint32_t kMuSlopeFrameDivider =
    std::uint32_t{can::kTcuMuSlope.cycle_ms} / can::kPtClutchFast.cycle_ms;
inline constexpr std::uint32_t kMuSlopeFramePhase = 37;
static_assert(kMuSlopeFramePhase < kMuSlopeFrameDivider, "a phase inside the cycle");

namespace adapt_frame_detail {
template <const can::SignalSpec& kSlope, const can::SignalSpec& kProne,
          const can::SignalSpec& kLaunches, class A>
constexpr void PutSlope(std::uint64_t& word, const Adaptation<A>& a, int k) {
  constexpr std::uint32_t kLaunchesMax = (1U << kLaunches.length_bits) - 1U;
  constexpr std::int32_t kPerRaw = 10;       // 1e-6 estimate units per 1e-5 on the bus
  constexpr std::int32_t kOffsetRaw = 1024;  // the signal's offset, -0.01024 /(rad/s)
  // The two constants are the catalogue's scale and offset, and the estimate's bound
  // (+-kSlopeMax_e6) fits the signal's raw range, so the raw value never wraps.
  static_assert(kSlope.scale * 1e6 > kPerRaw - 1e-9 && kSlope.scale * 1e6 < kPerRaw + 1e-9,
                "kPerRaw is the signal's scale in 1e-6 units");
  static_assert(-kSlope.offset * 1e6 > kOffsetRaw * kPerRaw - 1e-6 &&
                    -kSlope.offset * 1e6 < kOffsetRaw * kPerRaw + 1e-6,
                "kOffsetRaw is the signal's offset in raw units");
  static_assert(kOffsetRaw - adapt_detail::kSlopeMax_e6 / kPerRaw >= 0 &&
                    kOffsetRaw + adapt_detail::kSlopeMax_e6 / kPerRaw < (1 << kSlope.length_bits),
                "the bounded estimate fits the signal");
  PutRaw<kSlope>(word, static_cast<std::uint32_t>(a.mu_slope_e6(k) / kPerRaw + kOffsetRaw));
  PutRaw<kProne>(word, a.judder_prone(k) ? 1U : 0U);
  const std::uint32_t launches = a.slope_launches(k);
  PutRaw<kLaunches>(word, launches > kLaunchesMax ? kLaunchesMax : launches);
}
}  // namespace adapt_frame_detail

template <class A>
[[nodiscard]] constexpr hal::CanFrame PackMuSlope(const Adaptation<A>& a, can::E2eSender& sender) {
  namespace s = can::tcu_mu_slope;
  hal::CanFrame f;
  f.id = can::kTcuMuSlope.id;
  f.dlc = can::kTcuMuSlope.dlc;
  std::uint64_t word = 0;
  adapt_frame_detail::PutSlope<s::kClutch1MuSlope, s::kClutch1JudderProne,
                               s::kClutch1SlopeLaunches>(word, a, 0);
  adapt_frame_detail::PutSlope<s::kClutch2MuSlope, s::kClutch2JudderProne,
                               s::kClutch2SlopeLaunches>(word, a, 1);
  can::StorePayload(word, f.data);
  sender.Protect(can::kTcuMuSlope, f);
  return f;
}

}  // namespace dct::tcu
