// A UDS session during a launch changes nothing the launch does: the bench (firmware and plant
// in one process) runs the standard launch with and without a scripted tester, and trace.csv
// (every plant state, every TCU frame the plant acts on) is the same byte for byte, while the
// tester's requests were answered (the ECUReset during the launch refused with 0x22).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dct/sil/bench/bench.hpp"
#include "dct/sil/observer.hpp"
#include "trace_digest.hpp"

namespace dct::sil {
namespace {

TesterFrame Request(std::uint64_t tick, std::uint32_t id, std::vector<std::uint8_t> bytes) {
  TesterFrame f;
  f.tick = tick;
  f.frame.id = id;
  f.frame.dlc = 8;
  for (std::size_t i = 0; i < 8; ++i) f.frame.data[i] = i < bytes.size() ? bytes[i] : 0xCC;
  return f;
}

struct Outcome {
  std::string digest;
  std::vector<hal::CanFrame> answers;  // the TCU's frames on 0x7E9
};

class Answers final : public RunObserver {
 public:
  explicit Answers(std::vector<hal::CanFrame>& out) : out_(out) {}
  void OnFrame(const hal::CanFrame& frame, std::uint64_t stamp_us) override {
    (void)stamp_us;
    if (frame.id == 0x7E9) out_.push_back(frame);
  }

 private:
  std::vector<hal::CanFrame>& out_;
};

Outcome RunWith(const std::vector<TesterFrame>& tester, const std::string& dir) {
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/launch_50_flat_two.toml", error);
  EXPECT_TRUE(launch.has_value()) << error;
  if (!launch) return {};
  launch->tester = tester;
  std::filesystem::create_directories(dir);
  TraceFile trace;
  EXPECT_TRUE(trace.Open(dir + "/trace.csv", error)) << error;
  Outcome run;
  Answers answers(run.answers);
  const LaunchResult r = RunLaunch(*launch, {&trace, &answers});
  EXPECT_TRUE(r.ok) << r.error;
  run.digest = test::FileDigest(dir + "/trace.csv");
  std::filesystem::remove_all(dir);
  return run;
}

TEST(UdsBench, ASessionDuringTheLaunchChangesNothingItDoes) {
  const std::string base = testing::TempDir() + "/dct_uds_bench_" + std::to_string(getpid());
  const Outcome quiet = RunWith({}, base + "/quiet");
  const Outcome talked = RunWith(
      {
          Request(450, 0x7E1, {0x02, 0x10, 0x03}),  // extended session
          // Answered in the first run without the strategy, a SecOC MAC, the plausibility
          // checks or the fault-memory record: 471 -> 476.
          Request(471, 0x7E1, {0x03, 0x22, 0xF1, 0x90}),  // VIN, segmented
          Request(478, 0x7E1, {0x30, 0x00, 0x00}),
          Request(501, 0x7E1, {0x02, 0x19, 0x0A}),  // all DTCs, segmented (FF at 506)
          Request(508, 0x7E1, {0x30, 0x02, 0x03}),  // BS 2, STmin 3 ms
          Request(515, 0x7E1, {0x30, 0x02, 0x03}), Request(522, 0x7E1, {0x30, 0x02, 0x03}),
          Request(529, 0x7E1, {0x30, 0x02, 0x03}), Request(536, 0x7E1, {0x30, 0x02, 0x03}),
          Request(543, 0x7E1, {0x30, 0x02, 0x03}), Request(550, 0x7E1, {0x30, 0x02, 0x03}),
          Request(557, 0x7E1, {0x30, 0x02, 0x03}), Request(564, 0x7E1, {0x30, 0x02, 0x03}),
          Request(571, 0x7E1, {0x30, 0x02, 0x03}), Request(578, 0x7E1, {0x30, 0x02, 0x03}),
          Request(585, 0x7E1, {0x30, 0x02, 0x03}),  // 40 DTCs: 163 bytes, 23 CFs
          Request(611, 0x7E1, {0x02, 0x11, 0x01}),  // ECUReset during the launch: 0x22
          Request(631, 0x7E1, {0x02, 0x10, 0x02}),  // programming session: 0x22
          Request(651, 0x7DF, {0x02, 0x3E, 0x80}),  // functional, no answer
          Request(661, 0x7E1, {0x02, 0x14, 0xFF}),  // wrong length: 0x13
      },
      base + "/talked");
  ASSERT_FALSE(quiet.digest.empty());
  EXPECT_EQ(talked.digest, quiet.digest) << "the launch changed under diagnostics";
  EXPECT_TRUE(quiet.answers.empty());
  std::vector<std::vector<std::uint8_t>> singles;
  std::size_t consecutive = 0;
  for (const hal::CanFrame& f : talked.answers) {
    if ((f.data[0] >> 4) == 0) singles.emplace_back(f.data + 1, f.data + 1 + (f.data[0] & 0x0F));
    if ((f.data[0] >> 4) == 2) ++consecutive;
  }
  EXPECT_EQ(consecutive, 2U + 23U) << "VIN and the DTC report (40 DTCs) arrived whole";
  const std::vector<std::vector<std::uint8_t>> expected = {
      {0x50, 0x03, 0x00, 0x32, 0x01, 0xF4},
      {0x7F, 0x11, 0x22},
      {0x7F, 0x10, 0x22},
      {0x7F, 0x14, 0x13},
  };
  EXPECT_EQ(singles, expected);
}

}  // namespace
}  // namespace dct::sil
