#pragma once
// The bus the catalogue is laid out for, and its worst-case load. Freestanding C++17.
//
// Worst-case length of a classic CAN data frame with an 11-bit id and s data bytes, stuff
// bits included (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN) schedulability
// analysis: Refuted, revisited and revised", Real-Time Systems 35, 2007, eq. 2):
//   bits(s) = 8 s + 47 + floor((34 + 8 s - 1) / 4)
// 47 = SOF, id, RTR, IDE, r0, DLC, CRC, delimiters, ACK, EOF and the 3-bit intermission;
// 34 + 8 s of those bits are exposed to stuffing, at worst one stuff bit per 4 after the first.

#include <cstddef>
#include <cstdint>

#include "dct/can/messages.hpp"
#include "dct/can/spec.hpp"

namespace dct::can {

inline constexpr std::uint32_t kNominalBitrate_bit_s = 1'000'000;  // 1 Mbit/s arbitration
// CAN FD data phase of the secured frames (bit-rate switching). Assumed, because 2 Mbit/s is a
// common vehicle CAN FD data rate, within the 5 Mbit/s ISO 11898-2:2016 specifies
// transceivers for (docs/secoc.md).
inline constexpr std::uint32_t kDataBitrate_bit_s = 2'000'000;
inline constexpr double kMaxBusLoad = 0.50;  // design limit: half the bus stays free

[[nodiscard]] constexpr std::uint32_t WorstCaseFrameBits(std::uint32_t payload_bytes) {
  constexpr std::uint32_t kFixedBits = 47;
  constexpr std::uint32_t kStuffableFixedBits = 34;
  constexpr std::uint32_t kBitsPerStuffBit = 4;
  return 8U * payload_bytes + kFixedBits +
         (kStuffableFixedBits + 8U * payload_bytes - 1U) / kBitsPerStuffBit;
}

// CAN FD (ISO 11898-1:2015) data frame with an 11-bit id and n data bytes, worst case, as the
// Linux kernel counts it (include/linux/can/length.h, can_frame_bits(), since v6.5): the
// header (SOF to DLC, 22 bits) and the data are dynamically stuffed, at worst one stuff bit
// per 4 after the first; the CRC field (stuff count 4, CRC17 for n <= 16 or CRC21, delimiter,
// fixed stuff bits) has 28 or 33 bits; ACK slot, ACK delimiter and EOF 9; intermission 3.
//   S(n)    = (22 + 8 n) + floor((22 + 8 n - 1) / 4)
//   bits(n) = S(n) + crc(n) + 9 + 3                       (both phases at one bit rate)
inline constexpr std::uint32_t kFdHeaderBits = 22;
inline constexpr std::uint32_t kFdArbitrationBits = 17;  // SOF .. BRS, before the switch
inline constexpr std::uint32_t kFdTailBits = 9 + 3;      // ACK, delimiter, EOF, intermission

[[nodiscard]] constexpr std::uint32_t FdStuffedHeaderAndDataBits(std::uint32_t payload_bytes) {
  const std::uint32_t destuffed = kFdHeaderBits + 8U * payload_bytes;
  return destuffed + (destuffed - 1U) / 4U;
}
[[nodiscard]] constexpr std::uint32_t FdCrcFieldBits(std::uint32_t payload_bytes) {
  return payload_bytes <= 16U ? 28U : 33U;
}
[[nodiscard]] constexpr std::uint32_t WorstCaseFdFrameBits(std::uint32_t payload_bytes) {
  return FdStuffedHeaderAndDataBits(payload_bytes) + FdCrcFieldBits(payload_bytes) + kFdTailBits;
}

// With bit-rate switching: SOF to BRS (17 bits, at most 4 stuff bits among them), the CRC
// delimiter, ACK, EOF and intermission at the nominal rate, the rest at the data rate. Taking
// the most stuff bits (4) into the slow phase bounds the time from above:
//   t(n) = (17 + 4 + 1 + 12) / f_nominal + (S(n) - 21 + crc(n) - 1) / f_data
[[nodiscard]] constexpr double WorstCaseFdFrameTime_s(std::uint32_t payload_bytes,
                                                      double nominal_bit_s, double data_bit_s) {
  constexpr std::uint32_t kSlowStuffBits = (kFdArbitrationBits - 1U) / 4U;
  constexpr std::uint32_t kSlow = kFdArbitrationBits + kSlowStuffBits;
  constexpr std::uint32_t kCrcDelimiter = 1;
  const std::uint32_t fast = FdStuffedHeaderAndDataBits(payload_bytes) - kSlow +
                             FdCrcFieldBits(payload_bytes) - kCrcDelimiter;
  return static_cast<double>(kSlow + kCrcDelimiter + kFdTailBits) / nominal_bit_s +
         static_cast<double>(fast) / data_bit_s;
}

// Worst-case time of one frame of the message: a classic frame at the nominal rate, a secured
// one as a 12-byte CAN FD frame with bit-rate switching.
[[nodiscard]] constexpr double WorstCaseFrameTime_s(const MessageSpec& m,
                                                    double nominal_bit_s = kNominalBitrate_bit_s,
                                                    double data_bit_s = kDataBitrate_bit_s) {
  return m.secured ? WorstCaseFdFrameTime_s(FrameLength(m), nominal_bit_s, data_bit_s)
                   : static_cast<double>(WorstCaseFrameBits(m.dlc)) / nominal_bit_s;
}

// The share of the bus the message takes at its nominal cycle, worst case.
[[nodiscard]] constexpr double WorstCaseLoad(const MessageSpec& m,
                                             double nominal_bit_s = kNominalBitrate_bit_s,
                                             double data_bit_s = kDataBitrate_bit_s) {
  constexpr double kMillisPerSecond = 1000.0;
  return WorstCaseFrameTime_s(m, nominal_bit_s, data_bit_s) * kMillisPerSecond /
         static_cast<double>(m.cycle_ms);
}

// Bits per second a classic message takes at its nominal cycle, worst case.
[[nodiscard]] constexpr double WorstCaseBitsPerSecond(const MessageSpec& m) {
  constexpr double kMillisPerSecond = 1000.0;
  return static_cast<double>(WorstCaseFrameBits(m.dlc)) * kMillisPerSecond /
         static_cast<double>(m.cycle_ms);
}

// Fraction of the bus the vehicle's messages take at their nominal cycles, worst case (the
// secured ones' data phase at kDataBitrate_bit_s). The SIL bus also carries the bench frames:
// can::bench::WorstCaseBusLoad (dct/can/bench_messages.hpp).
[[nodiscard]] constexpr double WorstCaseBusLoad(
    std::uint32_t bitrate_bit_s = kNominalBitrate_bit_s) {
  double load = 0.0;
  for (const MessageSpec* m : kAllMessages) load += WorstCaseLoad(*m, bitrate_bit_s);
  return load;
}

}  // namespace dct::can
