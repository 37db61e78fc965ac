#pragma once
// The SIL's tick, in one place: the lockstep exchange period, the plant's integration step
// (plant::kExchangePeriod_s, asserted equal where both are seen) and the firmware's 1 ms task.
// It is a bus fact: the cycle of PT_CLUTCH_FAST, the catalogue's fastest message.

#include <cstdint>

#include "dct/can/messages.hpp"

namespace dct::sil {

inline constexpr std::uint64_t kTickPeriod_us = std::uint64_t{can::kPtClutchFast.cycle_ms} * 1000U;
inline constexpr std::uint64_t kTickPeriod_ns = kTickPeriod_us * 1000U;
inline constexpr double kTickPeriod_s = static_cast<double>(kTickPeriod_us) * 1e-6;
static_assert(kTickPeriod_us == 1000, "the plant integrates and the firmware runs at 1 ms");

}  // namespace dct::sil
