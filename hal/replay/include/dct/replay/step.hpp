#pragma once
// One recorded step (one Application::Poll()) in memory, and its encoding. Freestanding.

#include <cstddef>
#include <cstdint>

#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"
#include "dct/replay/format.hpp"

namespace dct::replay {

// One thing the firmware did to its Board in a step, in call order.
struct Output {
  Tag tag = Tag::kNone;                   // kSent, kSolenoid, kWatchdogKick or kNvWrite
  hal::CanFrame frame{};                  // kSent
  std::uint8_t channel = 0;               // kSolenoid
  std::uint32_t value = 0;                // kSolenoid: current_uA; kNvWrite: offset
  std::uint32_t length = 0;               // kNvWrite
  std::uint32_t crc = 0;                  // kNvWrite: CRC-32 of the bytes written
  hal::Status status = hal::Status::kOk;  // what the Board returned
};

struct Step {
  std::uint64_t now_us = 0;
  hal::CanFrame inputs[kMaxInputsPerStep]{};
  std::size_t input_count = 0;
  Output outputs[kMaxOutputsPerStep]{};
  std::size_t output_count = 0;

  constexpr void Clear(std::uint64_t now) {
    now_us = now;
    input_count = 0;
    output_count = 0;
  }
};

[[nodiscard]] constexpr bool FramesEqual(const hal::CanFrame& a, const hal::CanFrame& b) {
  // Every byte and the FD flag (a record holds all 16 bytes and the flag, EncodeFrame).
  if (a.id != b.id || a.dlc != b.dlc || a.fd != b.fd || a.timestamp_us != b.timestamp_us) {
    return false;
  }
  for (std::size_t i = 0; i < hal::kCanFdMaxLength; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

[[nodiscard]] constexpr bool OutputsEqual(const Output& a, const Output& b) {
  if (a.tag != b.tag || a.status != b.status) return false;
  switch (a.tag) {
    case Tag::kSent:
      return FramesEqual(a.frame, b.frame);
    case Tag::kSolenoid:
      return a.channel == b.channel && a.value == b.value;
    case Tag::kWatchdogKick:
      return true;
    case Tag::kNvWrite:
      return a.value == b.value && a.length == b.length && a.crc == b.crc;
    default:
      return false;
  }
}

static_assert(kFrameDataBytes == hal::kCanFdMaxLength, "a record frame holds every data byte");

constexpr void EncodeFrame(const hal::CanFrame& f, std::uint8_t* p) {
  PutU16(&p[0], static_cast<std::uint16_t>(f.id));
  p[2] = f.dlc;
  p[3] = f.fd ? kFrameFlagFd : 0U;
  for (std::size_t i = 0; i < kFrameDataBytes; ++i) p[4 + i] = f.data[i];
  PutU64(&p[4 + kFrameDataBytes], f.timestamp_us);
}

// Flag bits other than kFrameFlagFd make the frame's dlc 0xFF, so IsWellFormed refuses it.
constexpr void DecodeFrame(const std::uint8_t* p, hal::CanFrame& f) {
  f.id = GetU16(&p[0]);
  f.dlc = (p[3] & static_cast<std::uint8_t>(~kFrameFlagFd)) != 0U ? 0xFFU : p[2];
  f.fd = (p[3] & kFrameFlagFd) != 0U;
  for (std::size_t i = 0; i < kFrameDataBytes; ++i) f.data[i] = p[4 + i];
  f.timestamp_us = GetU64(&p[4 + kFrameDataBytes]);
}

// Largest encoded step: used by writers to size a buffer.
inline constexpr std::size_t kMaxStepBytes = 1 + kStepBeginBytes +
                                             kMaxInputsPerStep * (1 + kFrameBytes) +
                                             kMaxOutputsPerStep * (1 + kSentBytes) + 1;

// Encodes a step (inputs first, then outputs, each in call order). Returns the byte count.
constexpr std::size_t EncodeStep(const Step& s, std::uint8_t (&out)[kMaxStepBytes]) {
  std::size_t n = 0;
  out[n++] = static_cast<std::uint8_t>(Tag::kStepBegin);
  PutU64(&out[n], s.now_us);
  n += kStepBeginBytes;
  for (std::size_t i = 0; i < s.input_count; ++i) {
    out[n++] = static_cast<std::uint8_t>(Tag::kReceived);
    EncodeFrame(s.inputs[i], &out[n]);
    n += kFrameBytes;
  }
  for (std::size_t i = 0; i < s.output_count; ++i) {
    const Output& o = s.outputs[i];
    out[n++] = static_cast<std::uint8_t>(o.tag);
    switch (o.tag) {
      case Tag::kSent:
        EncodeFrame(o.frame, &out[n]);
        out[n + kFrameBytes] = static_cast<std::uint8_t>(o.status);
        n += kSentBytes;
        break;
      case Tag::kSolenoid:
        out[n] = o.channel;
        PutU32(&out[n + 1], o.value);
        out[n + 5] = static_cast<std::uint8_t>(o.status);
        n += kSolenoidBytes;
        break;
      case Tag::kNvWrite:
        PutU32(&out[n], o.value);
        PutU32(&out[n + 4], o.length);
        PutU32(&out[n + 8], o.crc);
        out[n + 12] = static_cast<std::uint8_t>(o.status);
        n += kNvWriteBytes;
        break;
      default:  // kWatchdogKick has no fields
        break;
    }
  }
  out[n++] = static_cast<std::uint8_t>(Tag::kStepEnd);
  return n;
}

}  // namespace dct::replay
