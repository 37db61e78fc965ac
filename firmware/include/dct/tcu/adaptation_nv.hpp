#pragma once
// The adaptation's NV record: what the kiss-point and friction adaptation learned, kept over
// a reset. It lives behind the calibration block, at kAdaptationNvOffset.
//
// Serialised layout (little-endian, kAdaptationBlockBytes bytes):
//   0   u32  magic 'DCTA' (0x41544344)
//   4   u16  layout version (kAdaptationVersion)
//   6   u16  payload bytes (kAdaptationPayloadBytes)
//   8   per clutch 1, 2 (14 bytes each): i32 kiss pressure (Pa), i32 friction factor x 1e4,
//       u8 launches adapted, i32 mu-v slope x 1e6 (1/(rad/s)), u8 launches with a slope fit
//   36  u32  CRC-32 (as the calibration block's) over every byte before it
// Version 2 added the slope (the mu-v slope monitor); a version 1 record is not used.
// A block that fails any check is not used: the calibration's values stand (adaptation from
// scratch), which is always safe.

#include <cstddef>
#include <cstdint>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"
#include "dct/hal/status.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/calibration.hpp"

namespace dct::tcu {

inline constexpr std::uint32_t kAdaptationMagic = 0x41544344U;  // "DCTA" little-endian
inline constexpr std::uint16_t kAdaptationVersion = 2;
inline constexpr std::size_t kAdaptationClutchBytes = 14;
inline constexpr std::size_t kAdaptationPayloadBytes = 2 * kAdaptationClutchBytes;
inline constexpr std::size_t kAdaptationBlockBytes = 8 + kAdaptationPayloadBytes + 4;
// Behind the calibration block, on a 32-byte boundary.
inline constexpr std::size_t kAdaptationNvOffset = (kCalibrationBlockBytes + 31U) / 32U * 32U;

// Where the adaptation's start values came from (TCU_ADAPT.Source).
enum class AdaptationSource : std::uint8_t {
  kCalibration = 0,  // no record (blank NV): the calibration's values
  kStored = 1,       // the stored record
  kRejected = 2,     // a record failed its check (magic, version, size, CRC or a bound)
};

inline constexpr std::size_t kAdaptationCrcAt = kAdaptationBlockBytes - 4;

// Every byte before the CRC.
constexpr void SerialiseAdaptationPayload(const ClutchAdaptationRecord (&r)[2],
                                          std::uint8_t (&out)[kAdaptationBlockBytes]) {
  dct::bytes::PutU32(&out[0], kAdaptationMagic);
  dct::bytes::PutU16(&out[4], kAdaptationVersion);
  dct::bytes::PutU16(&out[6], static_cast<std::uint16_t>(kAdaptationPayloadBytes));
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t at = 8 + kAdaptationClutchBytes * k;
    dct::bytes::PutU32(&out[at], static_cast<std::uint32_t>(r[k].kiss_pressure_Pa));
    dct::bytes::PutU32(&out[at + 4], static_cast<std::uint32_t>(r[k].friction_e4));
    out[at + 8] = r[k].launches;
    dct::bytes::PutU32(&out[at + 9], static_cast<std::uint32_t>(r[k].slope_e6));
    out[at + 13] = r[k].slope_launches;
  }
}

constexpr void SerialiseAdaptation(const ClutchAdaptationRecord (&r)[2],
                                   std::uint8_t (&out)[kAdaptationBlockBytes]) {
  SerialiseAdaptationPayload(r, out);
  dct::bytes::PutU32(&out[kAdaptationCrcAt], dct::bytes::Crc32Of(out, kAdaptationCrcAt));
}

// kCalibration for an erased or never-written record (every byte 0x00 or 0xFF), kRejected
// for any other failing block, kStored with `out` filled otherwise (bounds are checked by
// Adaptation::Load).
[[nodiscard]] constexpr AdaptationSource ParseAdaptation(
    const std::uint8_t (&bytes)[kAdaptationBlockBytes], ClutchAdaptationRecord (&out)[2]) {
  bool blank = true;
  for (std::size_t i = 0; i < kAdaptationBlockBytes; ++i) {
    blank = blank && (bytes[i] == 0x00U || bytes[i] == 0xFFU);
  }
  if (blank) return AdaptationSource::kCalibration;
  const std::uint16_t version = dct::bytes::GetU16(&bytes[4]);
  const std::uint16_t length = dct::bytes::GetU16(&bytes[6]);
  if (dct::bytes::GetU32(&bytes[0]) != kAdaptationMagic || version != kAdaptationVersion ||
      length != kAdaptationPayloadBytes ||
      dct::bytes::Crc32Of(bytes, kAdaptationCrcAt) !=
          dct::bytes::GetU32(&bytes[kAdaptationCrcAt])) {
    return AdaptationSource::kRejected;
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t at = 8 + kAdaptationClutchBytes * k;
    out[k].kiss_pressure_Pa = static_cast<std::int32_t>(dct::bytes::GetU32(&bytes[at]));
    out[k].friction_e4 = static_cast<std::int32_t>(dct::bytes::GetU32(&bytes[at + 4]));
    out[k].launches = bytes[at + 8];
    out[k].slope_e6 = static_cast<std::int32_t>(dct::bytes::GetU32(&bytes[at + 9]));
    out[k].slope_launches = bytes[at + 13];
  }
  return AdaptationSource::kStored;
}

// Result of one AdaptationNvWriter::Step.
enum class NvWriteStatus : std::uint8_t {
  kIdle = 0,     // nothing to write
  kBusy = 1,     // a stage ran (the bytes, or a part of the CRC), more follow
  kWritten = 2,  // the record went to NV
  kFailed = 3,   // the NV is too small or its Write failed: the previous record stands
};

// The record's write spread over 1 ms runs, so that no run carries it whole (docs/porting.md,
// "The adapting launch"): stage 1 takes the estimates and serialises them (the same bytes as
// SerialiseAdaptation), stages 2..6 compute the CRC-32 over the 36 bytes before it, 8 at a time
// (bitwise, about 55 instructions a byte on the Cortex-M3), stage 7 writes the block. The
// estimates are taken in stage 1, so a Request made while a write is under way (newer
// estimates) starts it again. Allocation-free, 48 bytes.
class AdaptationNvWriter {
 public:
  static constexpr std::size_t kCrcChunkBytes = 8;

  void Request() { stage_ = Stage::kSerialise; }
  void Cancel() { stage_ = Stage::kIdle; }
  [[nodiscard]] bool busy() const { return stage_ != Stage::kIdle; }

  template <class A, class Nv>
  [[nodiscard]] NvWriteStatus Step(const Adaptation<A>& adaptation, Nv& nv) {
    switch (stage_) {
      case Stage::kIdle:
        return NvWriteStatus::kIdle;
      case Stage::kSerialise: {
        ClutchAdaptationRecord records[2];
        adaptation.Store(records);
        SerialiseAdaptationPayload(records, bytes_);
        crc_ = dct::bytes::Crc32{};
        crc_done_ = 0;
        stage_ = Stage::kCrc;
        return NvWriteStatus::kBusy;
      }
      case Stage::kCrc: {
        const std::size_t left = kAdaptationCrcAt - crc_done_;
        const std::size_t length = left < kCrcChunkBytes ? left : kCrcChunkBytes;
        crc_.Update(&bytes_[crc_done_], length);
        crc_done_ = static_cast<std::uint8_t>(crc_done_ + length);
        if (crc_done_ == kAdaptationCrcAt) {
          dct::bytes::PutU32(&bytes_[kAdaptationCrcAt], crc_.value());
          stage_ = Stage::kWrite;
        }
        return NvWriteStatus::kBusy;
      }
      case Stage::kWrite:
        stage_ = Stage::kIdle;
        if (nv.size() < kAdaptationNvOffset + kAdaptationBlockBytes ||
            !hal::IsOk(nv.Write(kAdaptationNvOffset, bytes_, kAdaptationBlockBytes))) {
          return NvWriteStatus::kFailed;
        }
        return NvWriteStatus::kWritten;
    }
    return NvWriteStatus::kIdle;
  }

 private:
  enum class Stage : std::uint8_t { kIdle, kSerialise, kCrc, kWrite };
  Stage stage_ = Stage::kIdle;
  std::uint8_t crc_done_ = 0;  // CRC bytes done
  dct::bytes::Crc32 crc_{};
  std::uint8_t bytes_[kAdaptationBlockBytes] = {};
};

}  // namespace dct::tcu
