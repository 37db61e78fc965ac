// The target machinery before the firmware: the catalogue codec and E2E workload computed on
// the emulated Cortex-M4F (hard float) and Cortex-M3 (soft float) must print exactly the
// digests the host computes; the instruction-count plugin must see both marker windows.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "catalogue_digest.hpp"
#include "qemu_run.hpp"
#include "scratch_dir.hpp"

namespace dct::mcu_test {
namespace {

std::string Hex(std::uint32_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%08x", v);
  return buffer;
}

std::string ExpectedLine() {
  const board::selftest::Digests d = board::selftest::ComputeDigests();
  return "selftest frames " + Hex(d.frames) + " decoded " + Hex(d.decoded) + " crc8 " +
         Hex(d.crc8_check) + " count " + std::to_string(d.frame_count);
}

void ExpectSelftestMatchesHost(const std::string& machine, const std::string& elf) {
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const QemuRun run = RunQemu({machine, elf, {}, ""});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(ExpectedLine()), std::string::npos)
      << "host computes: " << ExpectedLine() << "\ntarget printed:\n"
      << run.output;
}

// Prints the line the selftest image must print (docs/porting.md's qemu command).
TEST(McuSelftest, HostDigestsAreTheKnownValues) {
  std::printf("mcu figure: the host computes \"%s\"\n", ExpectedLine().c_str());
  const board::selftest::Digests d = board::selftest::ComputeDigests();
  EXPECT_EQ(d.crc8_check, 0x4BU);  // CRC-8 SAE J1850 check value
  EXPECT_EQ(d.frame_count, board::selftest::kRounds * can::kMessageCount);
}

TEST(McuSelftest, CortexM4fHardFloatMatchesHostBitForBit) {
  ExpectSelftestMatchesHost("mps2-an386", M4fImage("dct-selftest"));
}

TEST(McuSelftest, CortexM3SoftFloatMatchesHostBitForBit) {
  ExpectSelftestMatchesHost("lm3s6965evb", M3Image("dct-selftest"));
}

// Why -ffp-contract=off: the same workload built with GCC's default contraction fuses
// raw * scale + offset into vfma.f32 on the M4F, which rounds once instead of twice, and the
// decoded floats no longer match the host's. (Integer frames are unaffected.)
TEST(McuSelftest, FmaContractionOnCortexM4fChangesTheFloatResults) {
  const std::string elf = M4fImage("dct-selftest-fma");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const QemuRun run = RunQemu({"mps2-an386", elf, {}, ""});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const board::selftest::Digests d = board::selftest::ComputeDigests();
  EXPECT_NE(run.output.find("selftest frames " + Hex(d.frames)), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("decoded " + Hex(d.decoded)), std::string::npos)
      << "with FMA contraction the M4F still matched the host bit for bit:\n"
      << run.output;
}

TEST(McuSelftest, PluginCountsTheMarkedWindows) {
  const std::string elf = M4fImage("dct-selftest");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const std::string counts = ScratchPath("selftest_counts.txt");
  const CountedRun r = RunCounted({"mps2-an386", elf, {}, ""}, counts);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_EQ(r.run.exit_code, 0) << r.run.output;
  ASSERT_EQ(r.windows.size(), 2U) << r.run.output;
  EXPECT_GT(r.windows[0], 0U);  // the markers themselves
  EXPECT_LT(r.windows[0], 20U);
  EXPECT_GT(r.windows[1], 100000U);  // 512 frames encoded, protected, decoded, CRC-32'd
  // Deterministic: a second run counts exactly the same.
  const CountedRun again = RunCounted({"mps2-an386", elf, {}, ""}, counts);
  EXPECT_EQ(again.windows, r.windows);
}

}  // namespace
}  // namespace dct::mcu_test
