#pragma once
// The plant's exchange period: one Plant::Advance, one PT_CLUTCH_FAST out, one solenoid command
// in. Integration substeps divide it (PlantParams::numerics). The SIL asserts it equal to the
// catalogue's PT_CLUTCH_FAST cycle (dct/sil/tick.hpp); the physics itself does not depend on CAN.

namespace dct::plant {

inline constexpr double kExchangePeriod_s = 1e-3;

}  // namespace dct::plant
