// The budgets of issue 6, as the post-link check recorded them for every target image:
// flash <= 64 KiB, RAM (data + bss + stack reserve) <= 16 KiB, worst static stack depth
// within the reserve. The link itself already fails when one is exceeded; this test states
// the figures in the test log and fails if an image was built without the check.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "qemu_run.hpp"

namespace dct::mcu_test {
namespace {

constexpr std::int64_t kFlashBudget_B = 64 * 1024;
constexpr std::int64_t kRamBudget_B = 16 * 1024;

void ExpectWithinBudget(const std::string& elf) {
  if (!DCT_MCU_HAVE_TOOLCHAIN) GTEST_SKIP() << "arm-none-eabi-gcc not found";
  if (!FileExists(elf)) GTEST_SKIP() << elf << " was not built";
  const std::string report_path = elf.substr(0, elf.size() - 4) + ".budget.json";
  std::ifstream in(report_path);
  ASSERT_TRUE(in.good()) << "no budget report " << report_path;
  const nlohmann::json r = nlohmann::json::parse(in);
  const auto flash = r.at("flash_bytes").get<std::int64_t>();
  const auto ram = r.at("ram_bytes").get<std::int64_t>();
  const auto stack = r.at("stack_worst_bytes").get<std::int64_t>();
  const auto reserve = r.at("stack_reserved_bytes").get<std::int64_t>();
  std::printf("%s: flash %lld B, RAM %lld B (stack reserve %lld B), worst stack %lld B\n",
              elf.c_str(), static_cast<long long>(flash), static_cast<long long>(ram),
              static_cast<long long>(reserve), static_cast<long long>(stack));
  EXPECT_GT(flash, 0);
  EXPECT_LE(flash, kFlashBudget_B);
  EXPECT_LE(ram, kRamBudget_B);
  EXPECT_GT(stack, 0);
  EXPECT_LE(stack, reserve);
  EXPECT_GT(r.at("callgraph_files").get<int>(), 0);
}

TEST(McuBudget, SelftestM4f) {
  ExpectWithinBudget(M4fImage("dct-selftest"));
}
TEST(McuBudget, SelftestM3) {
  ExpectWithinBudget(M3Image("dct-selftest"));
}
TEST(McuBudget, FirmwareReplayM4fFloat) {
  ExpectWithinBudget(M4fImage("dct-replay"));
}
TEST(McuBudget, FirmwareReplayM3Fixed) {
  ExpectWithinBudget(M3Image("dct-replay"));
}

}  // namespace
}  // namespace dct::mcu_test
