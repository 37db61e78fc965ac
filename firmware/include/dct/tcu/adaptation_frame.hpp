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

}  // namespace dct::tcu
