// The budgets as the post-link check recorded them for every target image (the board's bounds,
// firmware/boards/CMakeLists.txt; never above issue 6's 64 KiB flash, 16 KiB RAM), the worst
// static stack depth within the reserve, and for the replay images the firmware share (the
// image without its replay harness) within its bounds, with issue 15's targets (32 KiB flash,
// 8 KiB RAM) said met or NOT met. The link itself already fails when one is exceeded; this
// test states the figures in the test log and fails if an image was built without the check.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "qemu_run.hpp"

namespace dct::mcu_test {
namespace {

constexpr std::int64_t kFlashBudget_B = 64 * 1024;  // issue 6: no bound above these
constexpr std::int64_t kRamBudget_B = 16 * 1024;
constexpr std::int64_t kFlashTarget_B = 32 * 1024;  // issue 15 part 5
constexpr std::int64_t kRamTarget_B = 8 * 1024;

void ExpectWithinBudget(const std::string& elf, bool firmware_share = false) {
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
  const auto flash_budget = r.at("flash_budget_bytes").get<std::int64_t>();
  const auto ram_budget = r.at("ram_budget_bytes").get<std::int64_t>();
  EXPECT_GT(flash, 0);
  EXPECT_LE(flash, flash_budget);
  EXPECT_LE(ram, ram_budget);
  EXPECT_LE(flash_budget, kFlashBudget_B);
  EXPECT_LE(ram_budget, kRamBudget_B);
  if (firmware_share) {
    ASSERT_TRUE(r.contains("firmware_flash_bytes")) << "built without the firmware budgets";
    const auto fw_flash = r.at("firmware_flash_bytes").get<std::int64_t>();
    const auto fw_ram = r.at("firmware_ram_bytes").get<std::int64_t>();
    const auto fw_flash_budget = r.at("firmware_flash_budget_bytes").get<std::int64_t>();
    const auto fw_ram_budget = r.at("firmware_ram_budget_bytes").get<std::int64_t>();
    std::printf(
        "mcu figure: %s: firmware share flash %lld B (budget %lld; issue 15 target %lld %s), "
        "RAM %lld B (budget %lld; target %lld %s)\n",
        elf.c_str(), static_cast<long long>(fw_flash), static_cast<long long>(fw_flash_budget),
        static_cast<long long>(kFlashTarget_B), fw_flash <= kFlashTarget_B ? "met" : "NOT met",
        static_cast<long long>(fw_ram), static_cast<long long>(fw_ram_budget),
        static_cast<long long>(kRamTarget_B), fw_ram <= kRamTarget_B ? "met" : "NOT met");
    EXPECT_GT(fw_flash, 0);
    EXPECT_LT(fw_flash, flash);  // the harness is a part of the image
    EXPECT_LE(fw_flash, fw_flash_budget);
    EXPECT_LE(fw_ram, fw_ram_budget);
    EXPECT_LE(fw_flash_budget, flash_budget);
    EXPECT_LE(fw_ram_budget, ram_budget);
  }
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
  ExpectWithinBudget(M4fImage("dct-replay"), true);
}
TEST(McuBudget, FirmwareReplayM3Fixed) {
  ExpectWithinBudget(M3Image("dct-replay"), true);
}

}  // namespace
}  // namespace dct::mcu_test
