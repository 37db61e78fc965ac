// Application glue: Init with good and bad calibration blocks, scheduling, safe state.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/memory/memory_board.hpp"
#include "tcu/application.hpp"

namespace dct::tcu {
namespace {

using hal::memory::MemoryBoard;

void StoreCalibration(MemoryBoard& board, const CalibrationBlock& block) {
  std::uint8_t bytes[kCalibrationBlockBytes] = {};
  SerialiseCalibration(block, bytes);
  ASSERT_TRUE(hal::IsOk(board.nv.Write(0, bytes, kCalibrationBlockBytes)));
}

template <class A>
class ApplicationTest : public ::testing::Test {};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(ApplicationTest, Arithmetics);

TYPED_TEST(ApplicationTest, GoodCalibrationInitialisesReady) {
  MemoryBoard board;
  StoreCalibration(board, DefaultCalibration());
  Application<MemoryBoard, TypeParam> app(board);
  EXPECT_EQ(app.Init(), hal::Status::kOk);
  EXPECT_EQ(app.phase(), Phase::kReady);
  EXPECT_FALSE(app.fault_latched());
}

TYPED_TEST(ApplicationTest, CorruptCalibrationLatchesSafeState) {
  MemoryBoard board;
  StoreCalibration(board, DefaultCalibration());
  board.nv.data()[kCalibrationHeaderBytes + 3] ^= 0x01U;  // one bit of the first value
  Application<MemoryBoard, TypeParam> app(board);
  EXPECT_EQ(app.Init(), hal::Status::kDataLoss);
  EXPECT_TRUE(app.fault_latched());
  EXPECT_EQ(app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kCalibrationCrc));
  EXPECT_EQ(app.phase(), Phase::kSafe);
  app.Poll();
  EXPECT_EQ(board.solenoids.current_uA(hal::SolenoidChannel::kClutch1), 0U);
  EXPECT_EQ(board.solenoids.current_uA(hal::SolenoidChannel::kClutch2), 0U);
}

}  // namespace
}  // namespace dct::tcu
