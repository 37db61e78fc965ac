#pragma once
// The firmware's two task periods, in one place, as bus facts: the 1 ms clutch task runs on
// each PT_CLUTCH_FAST cycle and sends TCU_SOLENOID_CMD; the 10 ms strategy task sends
// TCU_ENGINE_REQUEST and TCU_STATUS. Each period is those messages' cycle in the catalogue.

#include <cstdint>

#include "dct/can/messages.hpp"

namespace dct::tcu {

inline constexpr std::uint16_t kClutchTaskPeriod_ms = can::kPtClutchFast.cycle_ms;
inline constexpr std::uint16_t kStrategyTaskPeriod_ms = can::kTcuStatus.cycle_ms;
static_assert(can::kTcuSolenoidCmd.cycle_ms == kClutchTaskPeriod_ms &&
                  can::kTcuEngineRequest.cycle_ms == kStrategyTaskPeriod_ms &&
                  kStrategyTaskPeriod_ms % kClutchTaskPeriod_ms == 0,
              "the two tasks' periods come from these messages' cycles");

inline constexpr std::uint64_t kClutchTaskPeriod_us = std::uint64_t{kClutchTaskPeriod_ms} * 1000U;
inline constexpr std::uint32_t kStrategyDivider =  // 10 ms task every 10th 1 ms run
    std::uint32_t{kStrategyTaskPeriod_ms} / kClutchTaskPeriod_ms;
// Float, for Init's derivation of per-step increments (controller_params.hpp). Division is
// correctly rounded: 1 ms and 10 ms give exactly 0.001F and 0.010F.
inline constexpr float kClutchTaskPeriod_s = kClutchTaskPeriod_ms / 1000.0F;
inline constexpr float kStrategyTaskPeriod_s = kStrategyTaskPeriod_ms / 1000.0F;

}  // namespace dct::tcu
