// The calibration block: table sanity, serialisation, CRC and range rejection.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "dct/tcu/calibration.hpp"

namespace dct::tcu {
namespace {

struct Bytes {
  std::uint8_t b[kCalibrationBlockBytes] = {};
};
Bytes Serialised(const CalibrationBlock& block) {
  Bytes out;
  SerialiseCalibration(block, out.b);
  return out;
}

TEST(Calibration, TableDeclaresEveryParameterOnceWithTheDefaultInRange) {
  std::set<std::string> names;
  for (const ParamSpec& p : kParamSpecs) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_LE(p.minimum, p.default_value) << p.name;
    EXPECT_LE(p.default_value, p.maximum) << p.name;
    EXPECT_NE(std::string(p.unit), "") << p.name;
  }
  EXPECT_EQ(names.size(), kParamCount);
  EXPECT_EQ(kCalibrationBlockBytes, 16 + 4 * kParamCount);
}

// The firmware checks and defaults with kParamLimits (no text, so the target image holds no
// descriptions); the host tools show kParamSpecs: both must say the same for every parameter.
TEST(Calibration, FirmwareLimitsAreTheTableRangesAndDefaults) {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    EXPECT_EQ(kParamLimits[i].minimum, kParamSpecs[i].minimum) << kParamSpecs[i].name;
    EXPECT_EQ(kParamLimits[i].maximum, kParamSpecs[i].maximum) << kParamSpecs[i].name;
    EXPECT_EQ(kParamLimits[i].default_value, kParamSpecs[i].default_value) << kParamSpecs[i].name;
  }
}

TEST(Calibration, DefaultBlockRoundTripsThroughTheSerialisedForm) {
  const Bytes bytes = Serialised(DefaultCalibration());
  EXPECT_EQ(bytes.b[0], 'D');
  EXPECT_EQ(bytes.b[3], 'C');
  CalibrationBlock parsed;
  ASSERT_EQ(ParseCalibration(bytes.b, sizeof(bytes.b), parsed), Diagnostic::kNone);
  EXPECT_EQ(std::memcmp(parsed.values, DefaultCalibration().values, sizeof(parsed.values)), 0);
}

TEST(Calibration, Crc32MatchesTheStandardCheckValue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(dct::bytes::Crc32Of(check, sizeof(check)), 0xCBF43926U);  // CRC-32/ISO-HDLC check value
}

TEST(Calibration, EverySingleBitFlipIsRejected) {
  const Bytes good = Serialised(DefaultCalibration());
  for (std::size_t byte = 0; byte < kCalibrationBlockBytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad.b[byte] = static_cast<std::uint8_t>(bad.b[byte] ^ (1U << bit));
      CalibrationBlock out;
      EXPECT_NE(ParseCalibration(bad.b, sizeof(bad.b), out), Diagnostic::kNone)
          << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(Calibration, CrcMismatchIsReportedAsSuch) {
  Bytes bad = Serialised(DefaultCalibration());
  bad.b[kCalibrationHeaderBytes + 5] ^= 0x10U;
  CalibrationBlock out;
  EXPECT_EQ(ParseCalibration(bad.b, sizeof(bad.b), out), Diagnostic::kCalibrationCrc);
  // and the output stays at the defaults
  EXPECT_EQ(std::memcmp(out.values, DefaultCalibration().values, sizeof(out.values)), 0);
}

TEST(Calibration, HeaderVersionAndLengthAreChecked) {
  CalibrationBlock out;
  Bytes b = Serialised(DefaultCalibration());
  EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b) - 1, out), Diagnostic::kCalibrationHeader);
  EXPECT_EQ(ParseCalibration(nullptr, sizeof(b.b), out), Diagnostic::kCalibrationHeader);
  CalibrationBlock v2 = DefaultCalibration();
  v2.version = kCalibrationVersion + 1;
  b = Serialised(v2);
  EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationVersion);
  b = Serialised(DefaultCalibration());
  b.b[6] = static_cast<std::uint8_t>(b.b[6] + 1);  // parameter count (CRC not recomputed)
  EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationHeader);
}

TEST(Calibration, ValuesOutsideTheirRangeOrNanAreRejectedEvenWithAGoodCrc) {
  CalibrationBlock out;
  for (const float v :
       {kParamSpecs[static_cast<std::size_t>(Param::kFillCurrent_A)].maximum * 2, -1.0F,
        std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kFillCurrent_A, v);
    const Bytes b = Serialised(block);
    EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationRange) << v;
  }
}

// The comfort slip torque cap (docs/controller.md, strategy item 6): 0.8 .. 2 x the ECU torque.
TEST(Calibration, SlipTorqueCapOutsideItsRangeIsRejected) {
  for (const float v : {0.8F, 1.0F, 2.0F}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortSlipTorqueCap, v);
    EXPECT_EQ(ValidateCalibration(block), Diagnostic::kNone) << v;
  }
  for (const float v : {0.79F, 0.0F, -1.0F, 2.01F, std::numeric_limits<float>::quiet_NaN()}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortSlipTorqueCap, v);
    const Bytes b = Serialised(block);
    CalibrationBlock out;
    EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationRange) << v;
  }
}

// The slip torque cap's balance filter (docs/controller.md, strategy item 6): 0 (off) or a time
// constant of 0.01 .. 2 s (under 10 ms J_e / tau would leave the fixed-point build's format).
TEST(Calibration, SlipCapBalanceTimeOutsideItsRangeIsRejected) {
  for (const float v : {0.0F, 0.01F, 0.1F, 2.0F}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortSlipCapBalanceTime_s, v);
    EXPECT_EQ(ValidateCalibration(block), Diagnostic::kNone) << v;
  }
  for (const float v : {0.0099F, 0.001F, -0.01F, 2.01F, std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity()}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortSlipCapBalanceTime_s, v);
    const Bytes b = Serialised(block);
    CalibrationBlock out;
    EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationRange) << v;
  }
}

// The comfort two-clutch share's road-load rule (docs/controller.md, strategy item 8): the load
// ratio at which the share reaches 0, 0 (off) .. 2.
TEST(Calibration, ShareZeroLoadOutsideItsRangeIsRejected) {
  for (const float v : {0.0F, 0.289F, 2.0F}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortShareZeroLoad, v);
    EXPECT_EQ(ValidateCalibration(block), Diagnostic::kNone) << v;
  }
  for (const float v : {-0.01F, -1.0F, 2.01F, std::numeric_limits<float>::quiet_NaN(),
                        std::numeric_limits<float>::infinity()}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kComfortShareZeroLoad, v);
    const Bytes b = Serialised(block);
    CalibrationBlock out;
    EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationRange) << v;
  }
}

// The comfort micro-slip close (docs/controller.md, strategy item 7): slip 0 .. 10 rad/s,
// hold 0 .. 1 s, close 0.05 .. 1 s (its inverse is a Q26 of at most 32 /s in the fixed build).
TEST(Calibration, MicroSlipParametersOutsideTheirRangesAreRejected) {
  struct Range {
    Param param;
    float good[2];
    float bad[3];
  };
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const Range ranges[] = {
      {Param::kComfortMicroSlip_rad_s, {0.0F, 10.0F}, {-0.01F, 10.01F, kNaN}},
      {Param::kComfortMicroSlipTime_s, {0.0F, 1.0F}, {-0.01F, 1.01F, kNaN}},
      {Param::kComfortMicroCloseTime_s, {0.05F, 1.0F}, {0.049F, 1.01F, kNaN}},
  };
  for (const Range& r : ranges) {
    for (const float v : r.good) {
      CalibrationBlock block = DefaultCalibration();
      block.Set(r.param, v);
      EXPECT_EQ(ValidateCalibration(block), Diagnostic::kNone) << v;
    }
    for (const float v : r.bad) {
      CalibrationBlock block = DefaultCalibration();
      block.Set(r.param, v);
      const Bytes b = Serialised(block);
      CalibrationBlock out;
      EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationRange) << v;
    }
  }
}

TEST(Calibration, AStrategyTheFirmwareDoesNotKnowIsNamedAsSuch) {
  for (const float v : {0.0F, 1.0F}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kLaunchStrategy, v);
    EXPECT_EQ(ValidateCalibration(block), Diagnostic::kNone) << v;
  }
  for (const float v : {2.0F, 0.5F, -1.0F, 255.0F, std::numeric_limits<float>::quiet_NaN()}) {
    CalibrationBlock block = DefaultCalibration();
    block.Set(Param::kLaunchStrategy, v);
    const Bytes b = Serialised(block);
    CalibrationBlock out;
    EXPECT_EQ(ParseCalibration(b.b, sizeof(b.b), out), Diagnostic::kCalibrationStrategy) << v;
  }
}

TEST(Calibration, TablesMustIncreaseAndRulesHold) {
  CalibrationBlock block = DefaultCalibration();
  block.Set(Param::kVfsPressure3_Pa, block.Get(Param::kVfsPressure2_Pa));
  EXPECT_EQ(ValidateCalibration(block), Diagnostic::kCalibrationTable);
  block = DefaultCalibration();
  block.Set(Param::kPedalReleaseThreshold, block.Get(Param::kPedalLaunchThreshold));
  EXPECT_EQ(ValidateCalibration(block), Diagnostic::kCalibrationTable);
  block = DefaultCalibration();
  block.Set(Param::kClutch2ReleaseTime_s, block.Get(Param::kSyncTimeMin_s) + 0.01F);
  EXPECT_EQ(ValidateCalibration(block), Diagnostic::kCalibrationTable);
}

}  // namespace
}  // namespace dct::tcu
