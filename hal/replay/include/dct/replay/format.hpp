#pragma once
// The replay record: what the TCU received and produced, tick by tick, in a run on one Board.
// Written on the host (dct-tcu --record-io, dct-mcu-record), replayed on the target by
// ReplayBoard, which feeds the same inputs to the firmware and compares every output.
// Freestanding C++17: the target reads it with the same code the host writes it with.
//
// File layout, version 2 (all integers little-endian, no padding; docs/porting.md):
//
//   header   32 bytes
//     0  char[8]  magic "DCTRPLAY"
//     8  u16      format version (2; 1 had classic frames only)
//    10  u16      header size in bytes (32)
//    12  u8       arithmetic of the firmware that produced it (Arithmetic)
//    13  u8[3]    reserved, 0
//    16  u32      step count
//    20  u32      NV image size in bytes (what the Board's NvStorage held at start)
//    24  u32      tick period in microseconds (informative, 1000)
//    28  u32      reserved, 0
//   NV image      nv_bytes bytes
//   events        a tagged stream; every step is  StepBegin {event} StepEnd.
//                 Step 0 records Application::Init(), every further step one Poll().
//   trailer       tag kEnd, then u32 CRC-32 (IEEE 802.3, reflected, as zlib) of every byte
//                 before the CRC itself
//
// Events (tag byte, then fields):
//   0x10 StepBegin    u64 now_us (MonotonicTick::NowUs() during the step)
//   0x11 StepEnd
//   0x20 Received     frame: u16 id, u8 dlc, u8 flags (bit 0: CAN FD), u8[16] data,
//                     u64 timestamp_us                                        (an input)
//   0x30 Sent         frame as above, u8 status returned by Send             (an output)
//   0x31 Solenoid     u8 channel, u32 current_uA, u8 status returned         (an output)
//   0x32 WatchdogKick                                                        (an output)
//   0x33 NvWrite      u32 offset, u32 length, u32 CRC-32 of the bytes, u8 status (an output)
//   0xFF End
// Inputs are fed in their recorded order; outputs must match in their recorded order.

#include <cstddef>
#include <cstdint>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"

namespace dct::replay {

inline constexpr char kMagic[8] = {'D', 'C', 'T', 'R', 'P', 'L', 'A', 'Y'};
inline constexpr std::uint16_t kFormatVersion = 2;
inline constexpr std::size_t kHeaderBytes = 32;
inline constexpr std::uint32_t kNominalTickPeriod_us = 1000;

// Per-step capacity of the target's step buffer: a step that records more is rejected with
// a message, never truncated.
inline constexpr std::size_t kMaxInputsPerStep = 16;
inline constexpr std::size_t kMaxOutputsPerStep = 16;
inline constexpr std::size_t kMaxNvBytes = 1024;  // the TCU's NV layout (tcu/key_store_nv.hpp)

enum class Arithmetic : std::uint8_t { kUnknown = 0, kFloat = 1, kFixed = 2 };

enum class Tag : std::uint8_t {
  kNone = 0x00,  // never written; the zero value so step buffers live in .bss
  kStepBegin = 0x10,
  kStepEnd = 0x11,
  kReceived = 0x20,
  kSent = 0x30,
  kSolenoid = 0x31,
  kWatchdogKick = 0x32,
  kNvWrite = 0x33,
  kEnd = 0xFF,
};

// Encoded sizes after the tag byte.
inline constexpr std::size_t kFrameDataBytes = 16;  // hal::kCanFdMaxLength
inline constexpr std::size_t kFrameBytes = 2 + 1 + 1 + kFrameDataBytes + 8;
inline constexpr std::uint8_t kFrameFlagFd = 0x01;
inline constexpr std::size_t kStepBeginBytes = 8;
inline constexpr std::size_t kSentBytes = kFrameBytes + 1;
inline constexpr std::size_t kSolenoidBytes = 1 + 4 + 1;
inline constexpr std::size_t kNvWriteBytes = 4 + 4 + 4 + 1;

// The one CRC-32 and little-endian helpers (hal/bytes), under the names the format uses.
using bytes::Crc32;
using bytes::Crc32Of;
using bytes::GetU16;
using bytes::GetU32;
using bytes::GetU64;
using bytes::PutU16;
using bytes::PutU32;
using bytes::PutU64;

struct Header {
  std::uint16_t version = kFormatVersion;
  Arithmetic arithmetic = Arithmetic::kUnknown;
  std::uint32_t step_count = 0;
  std::uint32_t nv_bytes = 0;
  std::uint32_t tick_period_us = kNominalTickPeriod_us;
};

constexpr void EncodeHeader(const Header& h, std::uint8_t (&out)[kHeaderBytes]) {
  for (std::size_t i = 0; i < kHeaderBytes; ++i) out[i] = 0;
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) out[i] = static_cast<std::uint8_t>(kMagic[i]);
  PutU16(&out[8], h.version);
  PutU16(&out[10], static_cast<std::uint16_t>(kHeaderBytes));
  out[12] = static_cast<std::uint8_t>(h.arithmetic);
  PutU32(&out[16], h.step_count);
  PutU32(&out[20], h.nv_bytes);
  PutU32(&out[24], h.tick_period_us);
}

enum class HeaderError : std::uint8_t { kNone, kBadMagic, kBadVersion, kBadSize, kNvTooLarge };

[[nodiscard]] constexpr HeaderError DecodeHeader(const std::uint8_t (&in)[kHeaderBytes],
                                                 Header& h) {
  for (std::size_t i = 0; i < sizeof(kMagic); ++i) {
    if (in[i] != static_cast<std::uint8_t>(kMagic[i])) return HeaderError::kBadMagic;
  }
  h.version = GetU16(&in[8]);
  if (h.version != kFormatVersion) return HeaderError::kBadVersion;
  if (GetU16(&in[10]) != kHeaderBytes) return HeaderError::kBadSize;
  h.arithmetic = static_cast<Arithmetic>(in[12]);
  h.step_count = GetU32(&in[16]);
  h.nv_bytes = GetU32(&in[20]);
  h.tick_period_us = GetU32(&in[24]);
  if (h.nv_bytes > kMaxNvBytes) return HeaderError::kNvTooLarge;
  return HeaderError::kNone;
}

[[nodiscard]] constexpr const char* HeaderErrorText(HeaderError e) {
  switch (e) {
    case HeaderError::kNone:
      return "ok";
    case HeaderError::kBadMagic:
      return "not a replay record (magic is not DCTRPLAY)";
    case HeaderError::kBadVersion:
      return "unsupported replay format version (expected 2)";
    case HeaderError::kBadSize:
      return "replay header size is not 32";
    case HeaderError::kNvTooLarge:
      return "NV image larger than the replay limit (1024 bytes)";
  }
  return "unknown header error";
}

}  // namespace dct::replay
