// The VM check's own candump line reader: it must accept exactly what candump -L writes.
#include "candump_log.hpp"

#include <gtest/gtest.h>

namespace dct::vmcheck {
namespace {

TEST(CandumpLine, ParsesStandardFrameAsCandumpWritesIt) {
  const auto f = parse_candump_line("(1797157401.625127) vcan0 123#DEADBEEF");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->id, 0x123U);
  EXPECT_FALSE(f->extended);
  EXPECT_EQ(f->data, (std::vector<std::uint8_t>{0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(f->iface, "vcan0");
  EXPECT_EQ(f->timestamp, "1797157401.625127");
  EXPECT_EQ(to_string(*f), "123#DEADBEEF");
}

TEST(CandumpLine, ParsesEmptyPayloadExtendedIdAndRemoteFrames) {
  const auto empty = parse_candump_line("(0.000001) can0 7FF#");
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->id, 0x7FFU);
  EXPECT_TRUE(empty->data.empty());
  const auto ext = parse_candump_line("(12.5) vcan0 1ABCDEF0#0011");
  ASSERT_TRUE(ext.has_value());
  EXPECT_TRUE(ext->extended);
  EXPECT_EQ(ext->id, 0x1ABCDEF0U);
  const auto rtr = parse_candump_line("(1.000000) vcan0 100#R");
  ASSERT_TRUE(rtr.has_value());
  EXPECT_TRUE(rtr->remote);
}

TEST(CandumpLine, SameFrameIgnoresTimeAndInterface) {
  const auto a = parse_candump_line("(1.000000) vcan0 101#0102");
  const auto b = parse_candump_line("(99.123456) can7 101#0102");
  const auto c = parse_candump_line("(1.000000) vcan0 101#0103");
  ASSERT_TRUE(a && b && c);
  EXPECT_TRUE(a->same_frame(*b));
  EXPECT_FALSE(a->same_frame(*c));
}

TEST(CandumpLine, ReadsCanFdFrames) {
  const auto f = parse_candump_line("(1.000000) vcan0 110##1000102030405060708AABBCC");
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->fd);
  EXPECT_EQ(f->fd_flags, 1);
  EXPECT_EQ(f->id, 0x110U);
  EXPECT_EQ(f->data.size(), 12U);
  EXPECT_EQ(f->data.back(), 0xCC);
  const auto classic = parse_candump_line("(1.000000) vcan0 110#000102030405060708");
  EXPECT_FALSE(classic.has_value()) << "9 bytes is no classic frame";
}

TEST(CandumpLine, RejectsWhatIsNotAFrameLine) {
  for (const char* bad :
       {"", "garbage", "(1.0) vcan0", "1.000000 vcan0 123#00", "(1.000000) vcan0 123#0",
        "(1.000000) vcan0 800#00", "(1.000000) vcan0 12#00",
        "(1.000000) vcan0 123#001122334455667788", "(1.000000) vcan0 123##X00",
        "(1.000000) vcan0 123##1000", "(1.000000) vcan0 123#XY", "(1.000000) vcan0 123#00 R",
        "(1.000000)  vcan0 123#00"}) {
    EXPECT_FALSE(parse_candump_line(bad).has_value()) << "accepted: '" << bad << "'";
  }
}

}  // namespace
}  // namespace dct::vmcheck
