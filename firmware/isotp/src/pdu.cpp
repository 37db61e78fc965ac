// ISO-TP N_PDU codec; see dct/isotp/pdu.hpp.

#include "dct/isotp/pdu.hpp"

namespace dct::isotp {
namespace {

constexpr std::uint8_t kTypeShift = 4;
constexpr std::uint8_t kLowNibble = 0x0F;
constexpr std::size_t kEscapeHeaderBytes = 6;  // PCI, 0x00, 32-bit FF_DL
constexpr std::size_t kFlowControlBytes = 3;
constexpr std::uint32_t kStMinMaxMs = 0x7F;
constexpr std::uint8_t kStMinMicroFirst = 0xF1;
constexpr std::uint8_t kStMinMicroLast = 0xF9;
constexpr std::uint32_t kUsPerMs = 1000;
constexpr std::uint32_t kUsPerStMinMicroStep = 100;

void Fill(std::uint8_t (&out)[kCanFrameBytes], std::size_t from, std::uint8_t padding) {
  for (std::size_t i = from; i < kCanFrameBytes; ++i) out[i] = padding;
}

ParseError ParseSingle(const std::uint8_t* frame, std::size_t length, Pdu& out) {
  const std::uint8_t sf_dl = frame[0] & kLowNibble;
  if (sf_dl == 0 || sf_dl > kSingleFrameMaxBytes || sf_dl > length - 1) {
    return ParseError::kSingleFrameLength;
  }
  out.message_length = sf_dl;
  out.data = frame + 1;
  out.data_length = sf_dl;
  return ParseError::kNone;
}

ParseError ParseFirst(const std::uint8_t* frame, std::size_t length, Pdu& out) {
  if (length != kCanFrameBytes) return ParseError::kFirstFrameLength;
  const std::uint32_t ff_dl12 = (static_cast<std::uint32_t>(frame[0] & kLowNibble) << 8) | frame[1];
  if (ff_dl12 != 0) {
    if (ff_dl12 < kFirstFrameMinLength) return ParseError::kFirstFrameLength;
    out.message_length = ff_dl12;
    out.data = frame + 2;
    out.data_length = kFirstFrameDataBytes;
    return ParseError::kNone;
  }
  const std::uint32_t ff_dl32 = (static_cast<std::uint32_t>(frame[2]) << 24) |
                                (static_cast<std::uint32_t>(frame[3]) << 16) |
                                (static_cast<std::uint32_t>(frame[4]) << 8) | frame[5];
  if (ff_dl32 <= kFirstFrameMaxLength12) return ParseError::kFirstFrameLength;
  out.message_length = ff_dl32;
  out.data = frame + kEscapeHeaderBytes;
  out.data_length = kCanFrameBytes - kEscapeHeaderBytes;
  return ParseError::kNone;
}

}  // namespace

ParseError Parse(const std::uint8_t* frame, std::size_t length, Pdu& out) {
  out = Pdu{};
  if (frame == nullptr || length == 0) return ParseError::kEmpty;
  if (length > kCanFrameBytes) length = kCanFrameBytes;  // classic CAN view of the payload
  const auto type = static_cast<std::uint8_t>(frame[0] >> kTypeShift);
  switch (type) {
    case static_cast<std::uint8_t>(PciType::kSingle):
      out.type = PciType::kSingle;
      return ParseSingle(frame, length, out);
    case static_cast<std::uint8_t>(PciType::kFirst):
      out.type = PciType::kFirst;
      return ParseFirst(frame, length, out);
    case static_cast<std::uint8_t>(PciType::kConsecutive):
      out.type = PciType::kConsecutive;
      if (length < 2) return ParseError::kNoData;
      out.sequence = frame[0] & kLowNibble;
      out.data = frame + 1;
      out.data_length = length - 1;
      return ParseError::kNone;
    case static_cast<std::uint8_t>(PciType::kFlowControl):
      out.type = PciType::kFlowControl;
      if (length < kFlowControlBytes) return ParseError::kShortFlowControl;
      out.flow_status = frame[0] & kLowNibble;
      out.block_size = frame[1];
      out.st_min = frame[2];
      return ParseError::kNone;
    default:
      return ParseError::kReservedType;
  }
}

std::uint32_t StMinMicroseconds(std::uint8_t st_min) {
  if (st_min <= kStMinMaxMs) return st_min * kUsPerMs;
  if (st_min >= kStMinMicroFirst && st_min <= kStMinMicroLast) {
    return static_cast<std::uint32_t>(st_min - 0xF0U) * kUsPerStMinMicroStep;
  }
  return kStMinMaxMs * kUsPerMs;
}

void WriteSingleFrame(const std::uint8_t* data, std::size_t length, std::uint8_t padding,
                      std::uint8_t (&out)[kCanFrameBytes]) {
  if (length > kSingleFrameMaxBytes) length = kSingleFrameMaxBytes;
  out[0] = static_cast<std::uint8_t>(length);
  for (std::size_t i = 0; i < length; ++i) out[1 + i] = data[i];
  Fill(out, 1 + length, padding);
}

void WriteFirstFrame(const std::uint8_t* data, std::uint32_t message_length,
                     std::uint8_t (&out)[kCanFrameBytes]) {
  out[0] = static_cast<std::uint8_t>((static_cast<std::uint8_t>(PciType::kFirst) << kTypeShift) |
                                     ((message_length >> 8) & kLowNibble));
  out[1] = static_cast<std::uint8_t>(message_length & 0xFFU);
  for (std::size_t i = 0; i < kFirstFrameDataBytes; ++i) out[2 + i] = data[i];
}

void WriteConsecutiveFrame(std::uint8_t sequence, const std::uint8_t* data, std::size_t length,
                           std::uint8_t padding, std::uint8_t (&out)[kCanFrameBytes]) {
  if (length > kConsecutiveFrameDataBytes) length = kConsecutiveFrameDataBytes;
  out[0] = static_cast<std::uint8_t>(
      (static_cast<std::uint8_t>(PciType::kConsecutive) << kTypeShift) | (sequence & kLowNibble));
  for (std::size_t i = 0; i < length; ++i) out[1 + i] = data[i];
  Fill(out, 1 + length, padding);
}

void WriteFlowControl(FlowStatus status, std::uint8_t block_size, std::uint8_t st_min,
                      std::uint8_t padding, std::uint8_t (&out)[kCanFrameBytes]) {
  out[0] =
      static_cast<std::uint8_t>((static_cast<std::uint8_t>(PciType::kFlowControl) << kTypeShift) |
                                static_cast<std::uint8_t>(status));
  out[1] = block_size;
  out[2] = st_min;
  Fill(out, kFlowControlBytes, padding);
}

}  // namespace dct::isotp
