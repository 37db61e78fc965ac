// The VM machinery alone (used only until dct-sil, dct-plant, dct-tcu and socketcan_test are
// built): Debian's kernel boots under QEMU TCG, the CAN modules load, vcan0 comes up and real
// candump inside the guest records every frame cansend and cangen put on it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "candump_log.hpp"

namespace dct::vmcheck {
namespace {

constexpr std::size_t kSentFrames = 2002;  // tests/vm/guest/smoke-job: 2 cansend + 2000 cangen

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(VmMachinery, RealCandumpInTheGuestRecordsEveryFrameSentOnVcan0) {
  const std::string out = DCT_VM_OUT_DIR;
  const std::string cmd = std::string("'") + DCT_VM_CHECK_SCRIPT + "' --smoke --out '" + out + "'";
  const int status = std::system(cmd.c_str());
  std::cout << "vm_smoke: timings (s): " << read_file(out + "/timings") << std::endl;
  ASSERT_EQ(status, 0) << "guest console:\n" << read_file(out + "/share/console.log");
  const CandumpLog log = read_candump_log(out + "/share/smoke/candump.log");
  EXPECT_TRUE(log.bad_lines.empty()) << log.bad_lines.front();
  ASSERT_EQ(log.frames.size(), kSentFrames);
  EXPECT_EQ(to_string(log.frames[0]), "123#DEADBEEF");
  EXPECT_EQ(to_string(log.frames[1]), "7FF#0011223344556677");
  EXPECT_EQ(log.frames[0].iface, "vcan0");
}

}  // namespace
}  // namespace dct::vmcheck
