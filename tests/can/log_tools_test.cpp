// A candump log written by CandumpWriter is read by the tools users have: python-can's
// CanutilsLogReader, can-utils log2asc and tshark ("Linux candump file"), with every frame's
// id, data and timestamp intact.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "dct/hal_host/candump_log.hpp"
#include "support/child_process.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

using std::chrono::milliseconds;
constexpr milliseconds kToolTimeout{60000};

std::vector<hal::CanFrame> SampleFrames() {
  std::vector<hal::CanFrame> v;
  for (int i = 0; i < 25; ++i) {
    hal::CanFrame f{};
    f.id = static_cast<std::uint32_t>((0x0A0 + 91 * i) & 0x7FF);
    f.dlc = static_cast<std::uint8_t>(i % 9);
    for (std::uint8_t b = 0; b < f.dlc; ++b)
      f.data[b] = static_cast<std::uint8_t>(0xF0 - 7 * i + b);
    f.timestamp_us = 1000U * static_cast<std::uint64_t>(i) + 7U;  // lockstep-style sim time
    v.push_back(f);
  }
  return v;
}

class LogTools : public testing::Test {
 protected:
  void SetUp() override {
    path_ = testing::TempDir() + "/dct_bus_" + std::to_string(getpid()) + ".log";
    CandumpWriter w;
    ASSERT_EQ(w.Open(path_, "vcan0"), Status::kOk) << w.last_error();
    for (const hal::CanFrame& f : SampleFrames()) ASSERT_EQ(w.Write(f), Status::kOk);
    ASSERT_EQ(w.Close(), Status::kOk);
  }
  void TearDown() override { std::remove(path_.c_str()); }

  static void SkipUnless(const char* tool) {
    if (access(tool, X_OK) != 0)
      GTEST_SKIP() << tool << " missing (tools/install-deps sil sil-tools)";
  }
  std::string path_;
};

std::string HexData(const hal::CanFrame& f, const char* sep) {
  std::string s;
  char two[3];
  for (std::uint8_t i = 0; i < f.dlc; ++i) {
    std::snprintf(two, sizeof two, "%02x", f.data[i]);
    if (i > 0) s += sep;
    s += two;
  }
  return s;
}

TEST_F(LogTools, PythonCanCanutilsLogReader) {
  SkipUnless("/usr/bin/python3");
  std::string out;
  const int rc = test::RunProcess(
      {"/usr/bin/python3", "-c",
       "import sys, can\n"
       "for m in can.CanutilsLogReader(sys.argv[1]):\n"
       "    print('%.6f %s %x %d %d %s' % (m.timestamp, m.channel, m.arbitration_id,\n"
       "          m.is_extended_id, m.dlc, m.data.hex()))\n",
       path_},
      out, kToolTimeout);
  ASSERT_EQ(rc, 0) << out;
  std::istringstream lines(out);
  for (const hal::CanFrame& f : SampleFrames()) {
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    char want[96];
    std::snprintf(want, sizeof want, "%.6f vcan0 %x 0 %d %s",
                  static_cast<double>(f.timestamp_us) * 1e-6, f.id, f.dlc, HexData(f, "").c_str());
    EXPECT_EQ(line, want);
  }
}

TEST_F(LogTools, CanUtilsLog2Asc) {
  SkipUnless("/usr/bin/log2asc");
  std::string out;
  ASSERT_EQ(test::RunProcess({"/usr/bin/log2asc", "-I", path_, "vcan0"}, out, kToolTimeout), 0)
      << out;
  // log2asc writes one "   <time> 1  <ID>  Rx   d <dlc> <bytes>" line per frame.
  std::size_t frames = 0;
  std::istringstream lines(out);
  std::string line;
  const std::vector<hal::CanFrame> want = SampleFrames();
  while (std::getline(lines, line)) {
    if (line.find(" Rx ") == std::string::npos) continue;
    ASSERT_LT(frames, want.size()) << out;
    const hal::CanFrame& f = want[frames++];
    char id[8];
    std::snprintf(id, sizeof id, "%X", f.id);
    std::istringstream w(line);
    std::string time, channel, asc_id, dir, d;
    int dlc = -1;
    w >> time >> channel >> asc_id >> dir >> d >> dlc;
    EXPECT_EQ(asc_id, id) << line;
    EXPECT_EQ(dlc, f.dlc) << line;
    for (std::uint8_t i = 0; i < f.dlc; ++i) {
      std::string byte;
      w >> byte;
      EXPECT_EQ(std::stoul(byte, nullptr, 16), f.data[i]) << line;
    }
  }
  EXPECT_EQ(frames, want.size()) << out;
}

TEST_F(LogTools, TsharkOpensItAsLinuxCandumpFile) {
  SkipUnless("/usr/bin/tshark");
  std::string out;
  const int rc = test::RunProcess({"/usr/bin/tshark", "-r", path_, "-T", "fields", "-e", "can.id",
                                   "-e", "can.len", "-e", "data.data"},
                                  out, kToolTimeout);
  ASSERT_EQ(rc, 0) << out;
  std::istringstream lines(out);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    if (line.find('\t') != std::string::npos) rows.push_back(line);  // not tshark's warnings
  }
  const std::vector<hal::CanFrame> want = SampleFrames();
  ASSERT_EQ(rows.size(), want.size()) << out;
  for (std::size_t i = 0; i < want.size(); ++i) {
    char expect[64];
    std::snprintf(expect, sizeof expect, "%u\t%d\t%s", want[i].id, want[i].dlc,
                  HexData(want[i], "").c_str());
    EXPECT_EQ(rows[i], expect);
  }
}

}  // namespace
}  // namespace dct::hal_host
