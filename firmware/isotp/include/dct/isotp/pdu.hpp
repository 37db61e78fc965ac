#pragma once
// ISO 15765-2:2016 (ISO-TP) protocol data units on classic CAN, normal addressing: the
// protocol control information (PCI) of single, first, consecutive and flow-control frames,
// parsed from and written to the bytes of one CAN payload. Pure functions over bytes (no
// state), so a fuzzer can drive Parse directly. docs/diagnostics.md, "ISO-TP".
//
//   SF  0x0L d1..dL                 L = SF_DL 1..7 (0 is the CAN FD escape: invalid here)
//   FF  0x1L LL d1..d6              12-bit FF_DL 8..4095; FF_DL = 0: 32-bit FF_DL in bytes
//                                   2..5 (escape, only for FF_DL > 4095), then d1..d2
//   CF  0x2N d..                    N = sequence number 0..15, the first CF carries 1
//   FC  0x3S BS STmin               S = flow status 0 CTS, 1 WAIT, 2 OVFLW
//
// Freestanding C++17.

#include <cstddef>
#include <cstdint>

namespace dct::isotp {

inline constexpr std::size_t kCanFrameBytes = 8;  // classic CAN: every frame sent is padded to 8
inline constexpr std::size_t kSingleFrameMaxBytes = 7;
inline constexpr std::size_t kFirstFrameDataBytes = 6;
inline constexpr std::size_t kConsecutiveFrameDataBytes = 7;
inline constexpr std::uint32_t kFirstFrameMinLength = 8;  // shorter messages are single frames
inline constexpr std::uint32_t kFirstFrameMaxLength12 = 4095;
inline constexpr std::uint8_t kSequenceMask = 0x0F;
// Padding of unused bytes: 0xCC, the value ISO 15765-2 recommends for padding and Linux
// can-isotp's default pad content.
inline constexpr std::uint8_t kDefaultPadding = 0xCC;

enum class PciType : std::uint8_t {
  kSingle = 0,
  kFirst = 1,
  kConsecutive = 2,
  kFlowControl = 3,
};

enum class FlowStatus : std::uint8_t { kContinueToSend = 0, kWait = 1, kOverflow = 2 };

// Why a frame is not a usable N_PDU; every such frame is ignored (ISO 15765-2 9.8).
enum class ParseError : std::uint8_t {
  kNone = 0,
  kEmpty,              // no PCI byte
  kReservedType,       // PCI type 4..15
  kSingleFrameLength,  // SF_DL 0 (escape needs CAN FD), > 7, or more than the frame carries
  kFirstFrameLength,   // FF with CAN_DL != 8, FF_DL < 8, or an escape with FF_DL <= 4095
  kNoData,             // CF without a data byte
  kShortFlowControl,   // FC with fewer than 3 bytes
};

struct Pdu {
  PciType type = PciType::kSingle;
  std::uint32_t message_length = 0;    // SF_DL or FF_DL
  std::uint8_t sequence = 0;           // CF: SN
  std::uint8_t flow_status = 0;        // FC: FS as received (validated by the sender)
  std::uint8_t block_size = 0;         // FC: BS
  std::uint8_t st_min = 0;             // FC: STmin as received
  const std::uint8_t* data = nullptr;  // the message bytes this frame carries
  std::size_t data_length = 0;         // SF: SF_DL; FF: 6 (2 with the escape); CF: CAN_DL - 1
};

// Decodes one received CAN payload (length = CAN_DL; classic CAN: a longer payload is read as
// its first 8 bytes).
[[nodiscard]] ParseError Parse(const std::uint8_t* frame, std::size_t length, Pdu& out);

// STmin as received in a flow control, in microseconds: 0x00..0x7F ms, 0xF1..0xF9 100..900 us;
// reserved values mean the longest STmin, 127 ms (ISO 15765-2 9.6.5.4).
[[nodiscard]] std::uint32_t StMinMicroseconds(std::uint8_t st_min);

// Frame writers: always 8 bytes (CAN_DL 8), unused bytes set to `padding`.
void WriteSingleFrame(const std::uint8_t* data, std::size_t length, std::uint8_t padding,
                      std::uint8_t (&out)[kCanFrameBytes]);
void WriteFirstFrame(const std::uint8_t* data, std::uint32_t message_length,
                     std::uint8_t (&out)[kCanFrameBytes]);
void WriteConsecutiveFrame(std::uint8_t sequence, const std::uint8_t* data, std::size_t length,
                           std::uint8_t padding, std::uint8_t (&out)[kCanFrameBytes]);
void WriteFlowControl(FlowStatus status, std::uint8_t block_size, std::uint8_t st_min,
                      std::uint8_t padding, std::uint8_t (&out)[kCanFrameBytes]);

}  // namespace dct::isotp
