#pragma once
// Which firmware the replay image runs: tcu::Application on the replay Board, in the
// arithmetic of this build (the cortex-m4f image links dct_firmware_float, the cortex-m3
// image dct_firmware_fixed, which defines DCT_TCU_ARITH_FIXED).

#include "dct/hal/status.hpp"
#include "dct/replay/format.hpp"
#include "dct/replay/replay_board.hpp"
#include "dct/tcu/application.hpp"

namespace dct::board {

#if defined(DCT_TCU_ARITH_FIXED)
using BuildArith = tcu::FixedArith;
inline constexpr replay::Arithmetic kBuildArithmetic = replay::Arithmetic::kFixed;
#else
using BuildArith = tcu::FloatArith;
inline constexpr replay::Arithmetic kBuildArithmetic = replay::Arithmetic::kFloat;
#endif
inline constexpr const char* kBuildArithmeticName = BuildArith::kName;

static_assert(tcu::kNvLayoutBytes <= replay::kMaxNvBytes,
              "the replay's NV image must hold the TCU's NV layout (key store at its end)");

using ReplayApplication = tcu::Application<replay::ReplayBoard, BuildArith>;

// Init() may legitimately fail (a bad calibration block puts the firmware in its safe state);
// the replay compares what it does either way and reports the status.
inline bool InitApplication(ReplayApplication& app) {
  return hal::IsOk(app.Init());
}

}  // namespace dct::board
