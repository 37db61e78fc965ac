// candump -l lines: the exact text candump writes, and the parser's answers to good and bad
// lines (python-can's logger variant with " R" included).
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp
#include <unistd.h>  // rmdir

#include <cstdio>
#include <fstream>
#include <string>

#include "dct/hal_host/candump_log.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

hal::CanFrame Frame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  hal::CanFrame f{};
  f.id = id;
  for (std::uint8_t b : data) f.data[f.dlc++] = b;
  return f;
}

TEST(CandumpLog, FormatMatchesCandump) {
  // Real candump -L in the VM: "(1797157401.625127) vcan0 123#DEADBEEF".
  EXPECT_EQ(FormatCandumpLine(1797157401625127ULL, "vcan0", Frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1797157401.625127) vcan0 123#DEADBEEF");
  EXPECT_EQ(FormatCandumpLine(1000, "sil", Frame(0x0A0, {})), "(0000000000.001000) sil 0A0#");
  EXPECT_EQ(FormatCandumpLine(0, "sil", Frame(0x7FF, {0, 1, 2, 3, 4, 5, 6, 0xFF})),
            "(0000000000.000000) sil 7FF#00010203040506FF");
}

// The writers' path appends to a reused buffer: the same text as printf's "(%010llu.%06llu)",
// also past ten digits of seconds, and nothing of the buffer's old content is lost.
TEST(CandumpLog, AppendedLinesEqualFormattedOnes) {
  std::string out = "kept|";
  AppendCandumpLine(out, 99999999999000001ULL, "can0", Frame(0x001, {0x0F}));
  EXPECT_EQ(out, "kept|(99999999999.000001) can0 001#0F");
  for (const std::uint64_t us : {0ULL, 1ULL, 999999ULL, 1000000ULL, 1797157401625127ULL}) {
    char want[64];
    std::snprintf(want, sizeof want, "(%010llu.%06llu) x 123#", us / 1000000ULL, us % 1000000ULL);
    std::string line;
    AppendCandumpLine(line, us, "x", Frame(0x123, {}));
    EXPECT_EQ(line, want);
    EXPECT_EQ(FormatCandumpLine(us, "x", Frame(0x123, {})), want);
  }
}

TEST(CandumpLog, ParseRoundTrip) {
  const hal::CanFrame f = Frame(0x3A0, {0x12, 0x34, 0x56});
  const std::string line = FormatCandumpLine(123456789, "vcan0", f);
  const ParsedCandumpLine p = ParseCandumpLine(line + "\n");
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.record.timestamp_us, 123456789U);
  EXPECT_EQ(p.record.iface, "vcan0");
  EXPECT_EQ(p.record.frame.id, 0x3A0U);
  EXPECT_EQ(p.record.frame.dlc, 3);
  EXPECT_EQ(p.record.frame.data[2], 0x56);
  EXPECT_EQ(p.record.frame.timestamp_us, 123456789U);
}

TEST(CandumpLog, AcceptsPythonCanLoggerLines) {
  const ParsedCandumpLine p = ParseCandumpLine("(1702400000.123456) can0 1A0#0102 R");
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.record.frame.id, 0x1A0U);
  const ParsedCandumpLine lower = ParseCandumpLine("(1.000001) vcan0 0a0#abcd");
  ASSERT_TRUE(lower.ok) << lower.error;
  EXPECT_EQ(lower.record.frame.data[1], 0xCD);
  EXPECT_EQ(lower.record.timestamp_us, 1000001U);
}

void ExpectBad(const std::string& line, const std::string& fragment) {
  const ParsedCandumpLine p = ParseCandumpLine(line);
  EXPECT_FALSE(p.ok) << line;
  EXPECT_NE(p.error.find(fragment), std::string::npos) << line << " -> " << p.error;
}

// can-utils' FD form: ID##F then the data, F the flags nibble (1 = BRS).
TEST(CandumpLog, CanFdFramesRoundTrip) {
  hal::CanFrame f{};
  f.id = 0x120;
  f.fd = true;
  f.dlc = 12;
  for (std::uint8_t i = 0; i < 12; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  const std::string line = FormatCandumpLine(2500000, "vcan0", f);
  EXPECT_EQ(line, "(0000000002.500000) vcan0 120##1A0A1A2A3A4A5A6A7A8A9AAAB");
  const ParsedCandumpLine p = ParseCandumpLine(line);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_TRUE(p.record.frame.fd);
  EXPECT_EQ(p.record.frame.dlc, 12);
  EXPECT_EQ(p.record.frame.data[11], 0xAB);
  const ParsedCandumpLine no_brs = ParseCandumpLine("(1.000000) vcan0 123##0DEAD");
  ASSERT_TRUE(no_brs.ok) << no_brs.error;
  EXPECT_TRUE(no_brs.record.frame.fd);
  EXPECT_EQ(no_brs.record.frame.dlc, 2);
  // A classic line stays classic.
  const ParsedCandumpLine classic = ParseCandumpLine("(1.000000) vcan0 123#DEAD");
  ASSERT_TRUE(classic.ok);
  EXPECT_FALSE(classic.record.frame.fd);
}

TEST(CandumpLog, RejectsWithReasons) {
  ExpectBad("", "'(SECONDS.MICROS)'");
  ExpectBad("1.000000 vcan0 123#00", "'(SECONDS.MICROS)'");
  ExpectBad("(1.0) vcan0 123#00", "6 fraction digits");
  ExpectBad("(1.000000)vcan0 123#00", "' IFACE'");
  ExpectBad("(1.000000) vcan0", "IFACE ID#DATA");
  ExpectBad("(1.000000) vcan0 12300", "no '#'");
  ExpectBad("(1.000000) vcan0 12#00", "3 (standard) or 8");
  ExpectBad("(1.000000) vcan0 1G3#00", "not hex");
  ExpectBad("(1.000000) vcan0 12345678#00", "extended frame");
  ExpectBad("(1.000000) vcan0 800#00", "above 7FF");  // 3 hex digits, but not an 11-bit id
  ExpectBad("(1.000000) vcan0 FFF#00", "above 7FF");
  ExpectBad("(1.000000) vcan0 123##", "flags digit");
  ExpectBad("(1.000000) vcan0 123##5DEAD", "flags digit");
  ExpectBad("(1.000000) vcan0 123##1000102030405060708", "CAN FD data");       // 9 bytes
  ExpectBad("(1.000000) vcan0 123##1" + std::string(40, '0'), "CAN FD data");  // 20 bytes
  ExpectBad("(1.000000) vcan0 123##1DEA", "CAN FD data");
  ExpectBad("(1.000000) vcan0 123#R", "remote frame");
  ExpectBad("(1.000000) vcan0 123#001", "hex byte pairs");
  ExpectBad("(1.000000) vcan0 123#000102030405060708", "hex byte pairs");
  ExpectBad("(1.000000) vcan0 123#0x", "not hex");
  ExpectBad("(1.000000) vcan0 123#00 X", "unexpected text 'X'");
}

TEST(CandumpLog, WriterAndFileReader) {
  // A folder of this process's own: a fixed name in a shared TempDir (/tmp when the binary
  // runs outside ctest) could be written by another build's run of this test at the same time.
  std::string folder = testing::TempDir() + "/dct_candump_XXXXXX";
  ASSERT_NE(mkdtemp(folder.data()), nullptr);
  const std::string path = folder + "/candump_test.log";
  CandumpWriter w;
  ASSERT_EQ(w.Open(path, "vcan0"), Status::kOk) << w.last_error();
  hal::CanFrame a = Frame(0x100, {1, 2});
  a.timestamp_us = 1000;
  ASSERT_EQ(w.Write(a), Status::kOk);
  ASSERT_EQ(w.Write(Frame(0x6F0, {0, 0, 9}), 2000), Status::kOk);
  EXPECT_EQ(w.Write(Frame(0x800, {}), 3000), Status::kInvalidArgument);
  EXPECT_EQ(w.lines_written(), 2U);
  ASSERT_EQ(w.Close(), Status::kOk);
  EXPECT_EQ(w.Write(a), Status::kFailedPrecondition);

  const CandumpFile file = ReadCandumpFile(path);
  ASSERT_TRUE(file.ok) << file.error;
  ASSERT_EQ(file.records.size(), 2U);
  EXPECT_EQ(file.records[1].frame.id, 0x6F0U);
  EXPECT_EQ(file.records[1].timestamp_us, 2000U);

  std::ofstream(path, std::ios::app) << "\n(3.000000) vcan0 garbage\n";
  const CandumpFile bad = ReadCandumpFile(path);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find(path + ":4: "), std::string::npos) << bad.error;
  std::remove(path.c_str());

  const CandumpFile missing = ReadCandumpFile("/nonexistent/dct.log");
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.error.find("cannot open"), std::string::npos);
  CandumpWriter nowhere;
  EXPECT_EQ(nowhere.Open("/nonexistent/dir/x.log", "vcan0"), Status::kUnavailable);
  EXPECT_EQ(nowhere.Open(path, "two words"), Status::kInvalidArgument);
  std::remove(path.c_str());
  rmdir(folder.c_str());
}

}  // namespace
}  // namespace dct::hal_host
