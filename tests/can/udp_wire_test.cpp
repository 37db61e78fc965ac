// The python-can udp_multicast datagram: our encoder is byte-identical to python-can 4.1's
// pack_message (golden bytes below were produced by it), and the decoder rejects every kind
// of junk python-can would reject, plus frames this classic 11-bit bus does not carry.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "dct/hal_host/udp_wire.hpp"

namespace dct::hal_host {
namespace {

// /usr/bin/python3: pack_message(can.Message(timestamp=1.5, arbitration_id=0x123,
//   is_extended_id=False, dlc=4, data=bytes([0xDE, 0xAD, 0xBE, 0xEF])))
const std::vector<std::uint8_t> kPythonCanGolden = {
    0x8B, 0xA9, 0x74, 0x69, 0x6D, 0x65, 0x73, 0x74, 0x61, 0x6D, 0x70, 0xCB, 0x3F, 0xF8, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0xAE, 0x61, 0x72, 0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x69, 0x6F, 0x6E,
    0x5F, 0x69, 0x64, 0xCD, 0x01, 0x23, 0xAE, 0x69, 0x73, 0x5F, 0x65, 0x78, 0x74, 0x65, 0x6E, 0x64,
    0x65, 0x64, 0x5F, 0x69, 0x64, 0xC2, 0xAF, 0x69, 0x73, 0x5F, 0x72, 0x65, 0x6D, 0x6F, 0x74, 0x65,
    0x5F, 0x66, 0x72, 0x61, 0x6D, 0x65, 0xC2, 0xAE, 0x69, 0x73, 0x5F, 0x65, 0x72, 0x72, 0x6F, 0x72,
    0x5F, 0x66, 0x72, 0x61, 0x6D, 0x65, 0xC2, 0xA7, 0x63, 0x68, 0x61, 0x6E, 0x6E, 0x65, 0x6C, 0xC0,
    0xA3, 0x64, 0x6C, 0x63, 0x04, 0xA4, 0x64, 0x61, 0x74, 0x61, 0xC4, 0x04, 0xDE, 0xAD, 0xBE, 0xEF,
    0xA5, 0x69, 0x73, 0x5F, 0x66, 0x64, 0xC2, 0xAE, 0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x65, 0x5F,
    0x73, 0x77, 0x69, 0x74, 0x63, 0x68, 0xC2, 0xB5, 0x65, 0x72, 0x72, 0x6F, 0x72, 0x5F, 0x73, 0x74,
    0x61, 0x74, 0x65, 0x5F, 0x69, 0x6E, 0x64, 0x69, 0x63, 0x61, 0x74, 0x6F, 0x72, 0xC2};

// pack_message(can.Message(timestamp=1.5, arbitration_id=0x123, is_extended_id=False,
//   is_fd=True, bitrate_switch=True, data=bytes(range(0xA0, 0xAC))))  (a 12-byte CAN FD frame)
const std::vector<std::uint8_t> kPythonCanFdGolden = {
    0x8B, 0xA9, 0x74, 0x69, 0x6D, 0x65, 0x73, 0x74, 0x61, 0x6D, 0x70, 0xCB, 0x3F, 0xF8, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0xAE, 0x61, 0x72, 0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x69, 0x6F, 0x6E,
    0x5F, 0x69, 0x64, 0xCD, 0x01, 0x23, 0xAE, 0x69, 0x73, 0x5F, 0x65, 0x78, 0x74, 0x65, 0x6E, 0x64,
    0x65, 0x64, 0x5F, 0x69, 0x64, 0xC2, 0xAF, 0x69, 0x73, 0x5F, 0x72, 0x65, 0x6D, 0x6F, 0x74, 0x65,
    0x5F, 0x66, 0x72, 0x61, 0x6D, 0x65, 0xC2, 0xAE, 0x69, 0x73, 0x5F, 0x65, 0x72, 0x72, 0x6F, 0x72,
    0x5F, 0x66, 0x72, 0x61, 0x6D, 0x65, 0xC2, 0xA7, 0x63, 0x68, 0x61, 0x6E, 0x6E, 0x65, 0x6C, 0xC0,
    0xA3, 0x64, 0x6C, 0x63, 0x0C, 0xA4, 0x64, 0x61, 0x74, 0x61, 0xC4, 0x0C, 0xA0, 0xA1, 0xA2, 0xA3,
    0xA4, 0xA5, 0xA6, 0xA7, 0xA8, 0xA9, 0xAA, 0xAB, 0xA5, 0x69, 0x73, 0x5F, 0x66, 0x64, 0xC3, 0xAE,
    0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x65, 0x5F, 0x73, 0x77, 0x69, 0x74, 0x63, 0x68, 0xC3, 0xB5,
    0x65, 0x72, 0x72, 0x6F, 0x72, 0x5F, 0x73, 0x74, 0x61, 0x74, 0x65, 0x5F, 0x69, 0x6E, 0x64, 0x69,
    0x63, 0x61, 0x74, 0x6F, 0x72, 0xC2};

hal::CanFrame Frame(std::uint32_t id, std::vector<std::uint8_t> data) {
  hal::CanFrame f{};
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}

TEST(UdpWire, EncodeIsByteIdenticalToPythonCan) {
  const EncodedDatagram d = EncodeDatagram(Frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), 1.5);
  ASSERT_EQ(d.size, kPythonCanGolden.size());
  EXPECT_EQ(std::vector<std::uint8_t>(d.bytes, d.bytes + d.size), kPythonCanGolden);
}

TEST(UdpWire, LargestFrameFitsTheBuffer) {
  const EncodedDatagram d = EncodeDatagram(Frame(0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}), 1e12);
  EXPECT_EQ(d.size, 162U);  // 154 + 8 data bytes; ids >= 0x100 take uint16 (0xCD)
  EXPECT_LT(d.size, kMaxEncodedDatagram);
  const DecodedDatagram back = DecodeDatagram({d.bytes, d.size});
  ASSERT_EQ(back.error, WireError::kNone);
  EXPECT_EQ(back.frame.id, 0x7FFU);
  EXPECT_EQ(back.frame.dlc, 8);
  EXPECT_EQ(back.frame.data[7], 8);
  EXPECT_DOUBLE_EQ(back.timestamp_s, 1e12);
}

TEST(UdpWire, RoundTripEveryLengthAndIdWidth) {
  for (std::uint32_t id : {0x000U, 0x07FU, 0x080U, 0x0FFU, 0x100U, 0x7FFU}) {
    for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
      hal::CanFrame f{};
      f.id = id;
      f.dlc = dlc;
      for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i + id);
      const EncodedDatagram d = EncodeDatagram(f, 0.25);
      const DecodedDatagram back = DecodeDatagram({d.bytes, d.size});
      ASSERT_EQ(back.error, WireError::kNone) << id << " " << int{dlc};
      EXPECT_EQ(back.frame.id, id);
      ASSERT_EQ(back.frame.dlc, dlc);
      for (std::uint8_t i = 0; i < dlc; ++i) EXPECT_EQ(back.frame.data[i], f.data[i]);
    }
  }
}

TEST(UdpWire, CanFdFrameIsByteIdenticalToPythonCan) {
  std::vector<std::uint8_t> data;
  for (std::uint8_t b = 0xA0; b < 0xAC; ++b) data.push_back(b);
  hal::CanFrame f = Frame(0x123, data);
  f.fd = true;
  const EncodedDatagram d = EncodeDatagram(f, 1.5);
  EXPECT_EQ(std::vector<std::uint8_t>(d.bytes, d.bytes + d.size), kPythonCanFdGolden);
  const DecodedDatagram back = DecodeDatagram(kPythonCanFdGolden);
  ASSERT_EQ(back.error, WireError::kNone);
  EXPECT_TRUE(back.frame.fd);
  EXPECT_EQ(back.frame.dlc, 12);
  EXPECT_EQ(back.frame.data[11], 0xAB);
}

// python's msgpack writes a float timestamp as float64 even when it is integral; msgpack-cxx's
// pack_double would have written 0.0 as the integer 0 and, near 2^64, converted out of range
// (the fuzz input tests/fuzz/corpus/udp_wire/timestamp_uint64_near_2_64).
// /usr/bin/python3: pack_message(can.Message(timestamp=T, ...)) bytes 11..19 for T below.
TEST(UdpWire, IntegralTimestampsAreFloat64LikePythonCan) {
  struct Case {
    double timestamp_s;
    std::array<std::uint8_t, 9> float64;
  };
  const Case cases[] = {
      {0.0, {0xCB, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
      {3.0, {0xCB, 0x40, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
      {18446744073709551360.0, {0xCB, 0x43, 0xF0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
  };
  for (const Case& c : cases) {
    const EncodedDatagram d = EncodeDatagram(Frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), c.timestamp_s);
    std::vector<std::uint8_t> expected = kPythonCanGolden;
    std::copy(c.float64.begin(), c.float64.end(), expected.begin() + 11);
    EXPECT_EQ(std::vector<std::uint8_t>(d.bytes, d.bytes + d.size), expected) << c.timestamp_s;
    const DecodedDatagram back = DecodeDatagram({d.bytes, d.size});
    ASSERT_EQ(back.error, WireError::kNone);
    EXPECT_EQ(back.timestamp_s, c.timestamp_s);
  }
}

TEST(UdpWire, CanFdLengthsCarriedAndRefused) {
  for (std::uint8_t length = 0; length <= hal::kCanFdMaxLength; ++length) {
    hal::CanFrame f{};
    f.id = 0x120;
    f.fd = true;
    f.dlc = length;
    for (std::uint8_t i = 0; i < length; ++i) f.data[i] = static_cast<std::uint8_t>(i + 1);
    const EncodedDatagram d = EncodeDatagram(f, 0.0);
    EXPECT_LT(d.size, kMaxEncodedDatagram);
    const DecodedDatagram back = DecodeDatagram({d.bytes, d.size});
    if (hal::IsCanFdLength(length)) {
      ASSERT_EQ(back.error, WireError::kNone) << int{length};
      EXPECT_TRUE(back.frame.fd);
      EXPECT_EQ(back.frame.dlc, length);
      if (length > 0) {
        EXPECT_EQ(back.frame.data[length - 1], length);
      }
    } else {
      EXPECT_EQ(back.error, WireError::kFd) << int{length};  // 9..11, 13..15: no FD length
    }
  }
  // Longer than this project carries: python-can's 20-byte FD frame is junk here.
  // (dlc value at offset 100, the bin length at 107, the 12 data bytes at 108..119.)
  std::vector<std::uint8_t> twenty = kPythonCanFdGolden;
  ASSERT_EQ(twenty.at(100), 12);
  ASSERT_EQ(twenty.at(107), 12);
  twenty[100] = 20;
  twenty[107] = 20;
  twenty.insert(twenty.begin() + 120, 8, std::uint8_t{0x55});
  EXPECT_EQ(DecodeDatagram(twenty).error, WireError::kFd);
}

TEST(UdpWire, DecodesThePythonGolden) {
  const DecodedDatagram d = DecodeDatagram(kPythonCanGolden);
  ASSERT_EQ(d.error, WireError::kNone);
  EXPECT_EQ(d.frame.id, 0x123U);
  EXPECT_EQ(d.frame.dlc, 4);
  EXPECT_EQ(d.frame.data[0], 0xDE);
  EXPECT_EQ(d.frame.data[3], 0xEF);
  EXPECT_DOUBLE_EQ(d.timestamp_s, 1.5);
}

// Replaces the byte at `index` of the golden datagram.
std::vector<std::uint8_t> Patched(std::size_t index, std::uint8_t value) {
  std::vector<std::uint8_t> v = kPythonCanGolden;
  v.at(index) = value;
  return v;
}

TEST(UdpWire, JunkIsClassified) {
  // Offsets in the golden datagram: is_extended_id value 53, is_remote_frame 70,
  // is_error_frame 86, dlc value 100, is_fd 118, arbitration_id uint16 36..37.
  EXPECT_EQ(DecodeDatagram(Patched(53, 0xC3)).error, WireError::kExtended);
  EXPECT_EQ(DecodeDatagram(Patched(70, 0xC3)).error, WireError::kRemote);
  EXPECT_EQ(DecodeDatagram(Patched(86, 0xC3)).error, WireError::kErrorFrame);
  EXPECT_EQ(DecodeDatagram(Patched(100, 0x05)).error, WireError::kDlcMismatch);
  const DecodedDatagram fd = DecodeDatagram(Patched(118, 0xC3));  // is_fd: a 4-byte FD frame
  EXPECT_EQ(fd.error, WireError::kNone);
  EXPECT_TRUE(fd.frame.fd);
  EXPECT_EQ(DecodeDatagram(Patched(36, 0x08)).error, WireError::kIdOutOfRange);  // 0x823
  EXPECT_EQ(DecodeDatagram(Patched(53, 0x01)).error, WireError::kWrongType);     // int, not bool
  EXPECT_EQ(DecodeDatagram(Patched(2, 0x75)).error, WireError::kUnknownKey);     // "uimestamp"
  EXPECT_EQ(DecodeDatagram(Patched(0, 0x93)).error, WireError::kTrailingBytes);  // array of 3, rest
  EXPECT_EQ(DecodeDatagram(Patched(0, 0xC1)).error, WireError::kMalformed);      // never-used byte
  std::vector<std::uint8_t> truncated = kPythonCanGolden;
  for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{50}, truncated.size() - 1}) {
    std::vector<std::uint8_t> t(truncated.begin(), truncated.begin() + static_cast<long>(cut));
    EXPECT_EQ(DecodeDatagram(t).error, WireError::kMalformed) << cut;
  }
  std::vector<std::uint8_t> trailing = kPythonCanGolden;
  trailing.push_back(0xC0);
  EXPECT_EQ(DecodeDatagram(trailing).error, WireError::kTrailingBytes);
  const std::vector<std::uint8_t> not_map = {0x2A};  // the integer 42
  EXPECT_EQ(DecodeDatagram(not_map).error, WireError::kNotMap);
  const std::vector<std::uint8_t> empty_map = {0x80};  // {}: python-can defaults to extended
  EXPECT_EQ(DecodeDatagram(empty_map).error, WireError::kExtended);
  // Huge declared sizes with no bytes behind them: refused without allocating them.
  const std::vector<std::uint8_t> huge_array = {0xDD, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(DecodeDatagram(huge_array).error, WireError::kMalformed);
  const std::vector<std::uint8_t> huge_map = {0xDF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(DecodeDatagram(huge_map).error, WireError::kMalformed);
  const std::vector<std::uint8_t> huge_bin = {0xC6, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(DecodeDatagram(huge_bin).error, WireError::kMalformed);
  std::vector<std::uint8_t> deep(64, 0x91);  // [[[[...]]]] nested 64 deep
  deep.push_back(0xC0);
  EXPECT_EQ(DecodeDatagram(deep).error, WireError::kMalformed);
  const std::vector<std::uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_NE(DecodeDatagram(text).error, WireError::kNone);
}

TEST(UdpWire, EveryByteFlipOfTheGoldenIsDecodedOrRejectedSafely) {
  // Single-byte corruption anywhere: either a valid frame (a value changed) or a WireError,
  // never a crash (ASan/UBSan builds check the "never").
  int rejected = 0;
  for (std::size_t i = 0; i < kPythonCanGolden.size(); ++i) {
    for (std::uint8_t x : {std::uint8_t{0x01}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
      std::vector<std::uint8_t> v = kPythonCanGolden;
      v[i] ^= x;
      const DecodedDatagram d = DecodeDatagram(v);
      if (d.error != WireError::kNone) {
        ++rejected;
      } else {
        EXPECT_LE(d.frame.id, hal::kCanStandardIdMax);
        EXPECT_LE(d.frame.dlc, hal::kCanMaxDlc);
      }
    }
  }
  EXPECT_GT(rejected, 300);  // most corruptions hit keys or type bytes
}

}  // namespace
}  // namespace dct::hal_host
