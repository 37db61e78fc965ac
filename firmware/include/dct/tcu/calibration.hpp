#pragma once
// The calibration block: plain data, versioned, CRC-guarded, every value range-checked
// against the one parameter table (calibration_params.hpp) before the firmware uses it.
//
// Serialised layout in NV storage (little-endian, kCalibrationBlockBytes bytes):
//   0   u32  magic 'DCTC' (0x43544344)
//   4   u16  layout version (kCalibrationVersion)
//   6   u16  parameter count (kParamCount)
//   8   u32  payload bytes (4 * kParamCount)
//   12  f32  value[kParamCount]   IEEE-754 binary32, in Param order
//   ..  u32  CRC-32 (IEEE 802.3, reflected 0xEDB88320, init and final XOR 0xFFFFFFFF) over
//            every byte before it
// Parsing reads bytes explicitly (no struct overlay), so the block is portable between the
// host tools that write it and any target.

#include <cstddef>
#include <cstdint>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"
#include "dct/tcu/calibration_params.hpp"
#include "dct/tcu/diagnostic.hpp"

namespace dct::tcu {

enum class Param : std::uint16_t {
#define DCT_TCU_PARAM_ENUM(name, unit, lo, hi, def, text) name,
  DCT_TCU_CALIBRATION_PARAMS(DCT_TCU_PARAM_ENUM)
#undef DCT_TCU_PARAM_ENUM
      kCount
};
inline constexpr std::size_t kParamCount = static_cast<std::size_t>(Param::kCount);

struct ParamSpec {
  const char* name;  // the enum name without the leading 'k'
  const char* unit;
  float minimum;
  float maximum;
  float default_value;
  const char* description;
};

inline constexpr ParamSpec kParamSpecs[kParamCount] = {
#define DCT_TCU_PARAM_SPEC(name, unit, lo, hi, def, text) \
  {&#name[1], unit, static_cast<float>(lo), static_cast<float>(hi), static_cast<float>(def), text},
    DCT_TCU_CALIBRATION_PARAMS(DCT_TCU_PARAM_SPEC)
#undef DCT_TCU_PARAM_SPEC
};

// What the firmware itself needs of the table: range and default, no text. The firmware reads
// only this, so the names, units and descriptions (about 11 KiB) stay out of the target image
// (docs/porting.md, "Where flash and RAM go"); host tools and tests read kParamSpecs. Both
// come from the one list above.
struct ParamLimits {
  float minimum;
  float maximum;
  float default_value;
};

inline constexpr ParamLimits kParamLimits[kParamCount] = {
#define DCT_TCU_PARAM_LIMITS(name, unit, lo, hi, def, text) \
  {static_cast<float>(lo), static_cast<float>(hi), static_cast<float>(def)},
    DCT_TCU_CALIBRATION_PARAMS(DCT_TCU_PARAM_LIMITS)
#undef DCT_TCU_PARAM_LIMITS
};

inline constexpr std::uint32_t kCalibrationMagic = 0x43544344U;  // "DCTC" little-endian
inline constexpr std::uint16_t kCalibrationVersion = 2;          // 2: LaunchStrategy and comfort
inline constexpr std::size_t kCalibrationHeaderBytes = 12;
inline constexpr std::size_t kCalibrationBlockBytes = kCalibrationHeaderBytes + 4 * kParamCount + 4;

// The calibration as the firmware uses it: one float per parameter.
struct CalibrationBlock {
  std::uint16_t version = kCalibrationVersion;
  float values[kParamCount] = {};

  [[nodiscard]] constexpr float Get(Param p) const { return values[static_cast<std::size_t>(p)]; }
  constexpr void Set(Param p, float v) { values[static_cast<std::size_t>(p)] = v; }
};
static_assert(sizeof(CalibrationBlock) == 4 + 4 * kParamCount, "plain data, no padding surprises");
static_assert(kCalibrationBlockBytes == 16 + 4 * kParamCount, "layout above");

[[nodiscard]] constexpr CalibrationBlock DefaultCalibration() {
  CalibrationBlock block;
  for (std::size_t i = 0; i < kParamCount; ++i) block.values[i] = kParamLimits[i].default_value;
  return block;
}

// Writes the block with header and CRC into out[kCalibrationBlockBytes].
constexpr void SerialiseCalibration(const CalibrationBlock& block,
                                    std::uint8_t (&out)[kCalibrationBlockBytes]) {
  dct::bytes::PutU32(&out[0], kCalibrationMagic);
  dct::bytes::PutU16(&out[4], block.version);
  dct::bytes::PutU16(&out[6], static_cast<std::uint16_t>(kParamCount));
  dct::bytes::PutU32(&out[8], static_cast<std::uint32_t>(4 * kParamCount));
  for (std::size_t i = 0; i < kParamCount; ++i) {
    dct::bytes::PutU32(&out[kCalibrationHeaderBytes + 4 * i],
                       __builtin_bit_cast(std::uint32_t, block.values[i]));
  }
  constexpr std::size_t kCrcAt = kCalibrationBlockBytes - 4;
  dct::bytes::PutU32(&out[kCrcAt], dct::bytes::Crc32Of(out, kCrcAt));
}

// Launch strategies the firmware knows (Param::kLaunchStrategy).
enum class Strategy : std::uint8_t { kPaperBaseline = 0, kComfort = 1 };

// Checks the strategy selector, then values against the table and the cross-parameter rules (tables
// increasing, release threshold under launch threshold, sync times ordered, clutch 2 released
// within the shortest synchronisation).
// Smallest non-zero ComfortSlipCapBalanceTime_s (s): J_e / tau at the largest engine inertia
// (5 kg m^2) is then 500 Nm/(rad/s), inside the fixed-point build's +-2048.
inline constexpr float kMinSlipCapBalanceTime_s = 0.01F;

[[nodiscard]] constexpr Diagnostic ValidateCalibration(const CalibrationBlock& block) {
  if (block.version != kCalibrationVersion) return Diagnostic::kCalibrationVersion;
  // The strategy selector first, so an unknown strategy is named as such (not as a range).
  const float strategy = block.Get(Param::kLaunchStrategy);
  if (!(strategy == 0.0F || strategy == 1.0F)) return Diagnostic::kCalibrationStrategy;
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const float v = block.values[i];
    if (!(v >= kParamLimits[i].minimum && v <= kParamLimits[i].maximum)) {
      return Diagnostic::kCalibrationRange;  // also catches NaN
    }
  }
  // The cap's balance filter: 0 is off, a time constant under 10 ms is outside its range
  // (its derived gain J_e / tau must fit the fixed-point build's Nm/(rad/s) format).
  const float balance_time = block.Get(Param::kComfortSlipCapBalanceTime_s);
  if (balance_time != 0.0F && balance_time < kMinSlipCapBalanceTime_s) {
    return Diagnostic::kCalibrationRange;
  }
  const auto increasing = [&block](Param first, std::size_t count) {
    const std::size_t f = static_cast<std::size_t>(first);
    for (std::size_t i = f + 1; i < f + count; ++i) {
      if (!(block.values[i] > block.values[i - 1])) return false;
    }
    return true;
  };
  const bool ordered =
      block.Get(Param::kPedalReleaseThreshold) < block.Get(Param::kPedalLaunchThreshold) &&
      block.Get(Param::kSyncTimeMin_s) <= block.Get(Param::kSyncTimeMax_s) &&
      // clutch 2 must be released before clutch 1 can lock
      block.Get(Param::kClutch2ReleaseTime_s) <= block.Get(Param::kSyncTimeMin_s);
  if (!increasing(Param::kTargetPedal0, 4) || !increasing(Param::kVfsPressure0_Pa, 8) ||
      !increasing(Param::kVfsCurrent0_A, 8) || !ordered) {
    return Diagnostic::kCalibrationTable;
  }
  return Diagnostic::kNone;
}

// Parses and checks a serialised block. On any failure `out` is left at the defaults and
// the diagnostic says why; the caller decides (the firmware goes to the safe state).
[[nodiscard]] constexpr Diagnostic ParseCalibration(const std::uint8_t* bytes, std::size_t length,
                                                    CalibrationBlock& out) {
  out = DefaultCalibration();
  if (bytes == nullptr || length < kCalibrationBlockBytes) return Diagnostic::kCalibrationHeader;
  const std::uint16_t version = dct::bytes::GetU16(&bytes[4]);
  const std::uint16_t count = dct::bytes::GetU16(&bytes[6]);
  if (dct::bytes::GetU32(&bytes[0]) != kCalibrationMagic || count != kParamCount ||
      dct::bytes::GetU32(&bytes[8]) != 4 * kParamCount) {
    return Diagnostic::kCalibrationHeader;
  }
  if (version != kCalibrationVersion) return Diagnostic::kCalibrationVersion;
  constexpr std::size_t kCrcAt = kCalibrationBlockBytes - 4;
  if (dct::bytes::Crc32Of(bytes, kCrcAt) != dct::bytes::GetU32(&bytes[kCrcAt]))
    return Diagnostic::kCalibrationCrc;
  CalibrationBlock parsed;
  parsed.version = version;
  for (std::size_t i = 0; i < kParamCount; ++i) {
    parsed.values[i] =
        __builtin_bit_cast(float, dct::bytes::GetU32(&bytes[kCalibrationHeaderBytes + 4 * i]));
  }
  const Diagnostic d = ValidateCalibration(parsed);
  if (d == Diagnostic::kNone) out = parsed;
  return d;
}

static_assert(ValidateCalibration(DefaultCalibration()) == Diagnostic::kNone,
              "the default calibration passes its own checks");

}  // namespace dct::tcu
