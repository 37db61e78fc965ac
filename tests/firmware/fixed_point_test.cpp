// Fixed-point operations: exactness, rounding and saturation at the limits; the generic
// operations in both arithmetics.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "dct/can/messages.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/signal_scale.hpp"

namespace dct::tcu {
namespace {

using fx::Q;
using Q16 = Q<16>;

TEST(FixedPoint, AdditionSaturatesAtBothLimits) {
  EXPECT_EQ((Q16::Max() + Lit<Q16>(1.0)).raw(), fx::kRawMax);
  EXPECT_EQ((Q16::Lowest() - Lit<Q16>(1.0)).raw(), fx::kRawMin);
  EXPECT_EQ((Q16::Max() + Q16::Max()).raw(), fx::kRawMax);
  EXPECT_EQ((Lit<Q16>(1.5) + Lit<Q16>(2.25)).raw(), 3.75 * 65536);
}

TEST(FixedPoint, RangeIsSymmetricSoNegationNeverOverflows) {
  EXPECT_EQ((-Q16::Lowest()).raw(), fx::kRawMax);
  EXPECT_EQ(Q16::FromRaw(std::numeric_limits<std::int32_t>::min()).raw(), fx::kRawMin);
  EXPECT_EQ(Abs(Q16::Lowest()).raw(), fx::kRawMax);
}

TEST(FixedPoint, ProductIsExactAndCastRoundsHalfAwayFromZero) {
  const auto p = Lit<Q<20>>(3.0) * Lit<Q<28>>(0.5);  // Wide<48>
  EXPECT_EQ(p.raw, std::int64_t{3} << 47);
  EXPECT_DOUBLE_EQ(ToDouble(Cast<Q<20>>(p)), 1.5);
  // 1 LSB of Q<1> is 0.5: 0.25 rounds to 0.5, -0.25 to -0.5, 0.2 to 0.
  EXPECT_EQ(Cast<Q<1>>(Lit<Q<2>>(0.25)).raw(), 1);
  EXPECT_EQ(Cast<Q<1>>(Lit<Q<2>>(-0.25)).raw(), -1);
  EXPECT_EQ(Cast<Q<1>>(Q<8>::FromRaw(51)).raw(), 0);
}

TEST(FixedPoint, CastSaturatesWhenTheTargetRangeIsSmaller) {
  EXPECT_EQ(Cast<Q<28>>(Lit<Q<16>>(100.0)).raw(), fx::kRawMax);  // Q<28> holds +-8
  EXPECT_EQ(Cast<Q<28>>(Lit<Q<16>>(-100.0)).raw(), fx::kRawMin);
  EXPECT_EQ(Cast<Q<16>>(Q16::Max() * Q16::Max()).raw(), fx::kRawMax);
  EXPECT_EQ(Cast<Q<16>>(Q16::Max() * Q16::Lowest()).raw(), fx::kRawMin);
}

TEST(FixedPoint, LiteralsRoundAndOutOfRangeIsAnAssert) {
  EXPECT_EQ(Lit<Q16>(1.0 / 65536.0 * 0.5).raw(), 1);  // half an LSB rounds up
  // Outside the format: no compile in a constant expression (firmware_lit_out_of_range_
  // does_not_compile), DCT_ASSERT at run time, never a silently saturated constant.
  volatile double too_big = 1e9;
  EXPECT_DEATH(static_cast<void>(Lit<Q16>(too_big)),
               "DCT_ASSERT failed at .*arithmetic.hpp:[0-9]+: Lit<Q<F>>: the literal is outside");
  volatile double too_small = -1e9;
  EXPECT_DEATH(static_cast<void>(Lit<Q16>(too_small)), "DCT_ASSERT failed");
}

TEST(FixedPoint, DivisionScalesSaturatesAndDefinesDivideByZero) {
  EXPECT_DOUBLE_EQ(ToDouble(Div<Q<28>>(Lit<Q<7>>(100.0), Lit<Q<7>>(400.0))), 0.25);
  EXPECT_EQ(Div<Q<28>>(Lit<Q<7>>(1e6), Lit<Q<7>>(1.0)).raw(), fx::kRawMax);
  EXPECT_EQ(Div<Q<28>>(Lit<Q<7>>(-1e6), Lit<Q<7>>(1.0)).raw(), fx::kRawMin);
  EXPECT_EQ(Div<Q<28>>(Lit<Q<7>>(5.0), Q<7>{}).raw(), 0);
  EXPECT_EQ(Div<float>(5.0F, 0.0F), 0.0F);
}

TEST(FixedPoint, FromFloatDecodesBitsWithIntegersOnly) {
  EXPECT_DOUBLE_EQ(ToDouble(FromFloat<Q<20>>(123.5F)), 123.5);
  EXPECT_DOUBLE_EQ(ToDouble(FromFloat<Q<20>>(-0.75F)), -0.75);
  EXPECT_NEAR(ToDouble(FromFloat<Q<26>>(0.216F)), 0.216, 1.5e-8);
  EXPECT_EQ(FromFloat<Q<20>>(1e30F).raw(), fx::kRawMax);
  EXPECT_EQ(FromFloat<Q<20>>(-1e30F).raw(), fx::kRawMin);
  EXPECT_EQ(FromFloat<Q<20>>(std::numeric_limits<float>::infinity()).raw(), fx::kRawMax);
  EXPECT_EQ(FromFloat<Q<20>>(std::numeric_limits<float>::quiet_NaN()).raw(), 0);
  EXPECT_EQ(FromFloat<Q<20>>(std::numeric_limits<float>::denorm_min()).raw(), 0);
  EXPECT_EQ(FromFloat<Q<20>>(0.0F).raw(), 0);
}

// Both arithmetics decode and encode the catalogue's encodings identically at the limits.
template <class T>
class ScaledTest : public ::testing::Test {};
using Types = ::testing::Types<float, Q<20>>;
TYPED_TEST_SUITE(ScaledTest, Types);

TYPED_TEST(ScaledTest, ShaftSpeedRoundTripsAtItsLimits) {
  using S = SignalScale<can::pt_clutch_fast::kDrumSpeed>;  // 0.05 rad/s, -100 rad/s offset
  EXPECT_NEAR(ToDouble(FromScaled<TypeParam, S>(0)), -100.0, 1e-5);
  EXPECT_NEAR(ToDouble(FromScaled<TypeParam, S>(16383)), 719.15, 1e-4);
  for (std::int32_t raw : {0, 1, 2000, 8191, 16382, 16383}) {
    EXPECT_EQ(ToScaled<S>(FromScaled<TypeParam, S>(raw)), raw) << raw;
  }
  EXPECT_EQ(ToScaled<S>(Lit<TypeParam>(2000.0)), 16383);  // saturates high
  EXPECT_EQ(ToScaled<S>(Lit<TypeParam>(-500.0)), 0);      // saturates low
}

TEST(Scaled, MicroampsRoundAndSaturateAtTheDriverLimit) {
  EXPECT_EQ(ToScaled<MicroampScale>(Lit<Q<26>>(0.2160004)), 216000);
  EXPECT_EQ(ToScaled<MicroampScale>(0.2160004F), 216000);
  EXPECT_EQ(ToScaled<MicroampScale>(Lit<Q<26>>(5.0)), 2'000'000);
  EXPECT_EQ(ToScaled<MicroampScale>(Lit<Q<26>>(-1.0)), 0);
  EXPECT_EQ(ToScaled<MicroampScale>(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace dct::tcu
