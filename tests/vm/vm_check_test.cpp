// The VM check (issue 5): the SIL over real SocketCAN inside a QEMU guest running Debian's own
// kernel, against the same lockstep scenario over the UDP bus on the host.
//
// SetUpTestSuite runs tests/vm/vm-check once (boot, guest job, host reference run); the tests
// then assert on the files it left. Paths come from CMake as compile definitions.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "candump_log.hpp"

namespace dct::vmcheck {
namespace {

const std::string kOut = DCT_VM_OUT_DIR;
const std::string kShare = kOut + "/share";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// `name value` lines (the share's `steps` and the run's `timings`).
std::map<std::string, std::string> read_pairs(const std::string& path) {
  std::map<std::string, std::string> out;
  std::istringstream in(read_file(path));
  std::string name;
  std::string value;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    if (fields >> name >> value) {
      out[name] = value;
    }
  }
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

// The value of attribute NAME of GoogleTest XML's root <testsuites> element, or "".
std::string xml_root_attribute(const std::string& xml, const std::string& name) {
  const std::size_t root = xml.find("<testsuites ");
  const std::size_t end = xml.find('>', root);
  if (root == std::string::npos || end == std::string::npos) {
    return "";
  }
  const std::string element = xml.substr(root, end - root);
  const std::string key = " " + name + "=\"";
  const std::size_t at = element.find(key);
  if (at == std::string::npos) {
    return "";
  }
  const std::size_t begin = at + key.size();
  return element.substr(begin, element.find('"', begin) - begin);
}

class VmCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string cmd = shell_quote(DCT_VM_CHECK_SCRIPT) + " --out " + shell_quote(kOut) +
                            " --sil " + shell_quote(DCT_SIL_EXE) + " --plant " +
                            shell_quote(DCT_PLANT_EXE) + " --tcu " + shell_quote(DCT_TCU_EXE) +
                            " --socketcan-test " + shell_quote(DCT_SOCKETCAN_TEST_EXE) +
                            " --scenario " + shell_quote(DCT_VM_SCENARIO);
    std::cout << "vm_check: " << cmd << std::endl;
    script_status_ = std::system(cmd.c_str());
    std::cout << "vm_check: vm-check exited with " << script_status_ << "; results in " << kOut
              << "\nvm_check: timings (s): " << read_file(kOut + "/timings") << std::endl;
  }

 public:

  static std::string step_status(const std::string& step) {
    const auto steps = read_pairs(kShare + "/steps");
    const auto it = steps.find(step);
    return it == steps.end() ? "missing" : it->second;
  }

  static int script_status_;  // NOLINT: set once by SetUpTestSuite
};

int VmCheck::script_status_ = -1;

TEST_F(VmCheck, GuestBootedRanItsJobAndReportedThroughQemu) {
  EXPECT_EQ(read_file(kOut + "/vm-status"), "0\n")
      << "run-vm failed; guest console:\n" << read_file(kShare + "/console.log");
  EXPECT_TRUE(exists(kShare + "/boot-seconds")) << "the guest never mounted the 9p share";
}

TEST_F(VmCheck, SocketcanTransportTestsPassedInsideTheGuest) {
  EXPECT_EQ(step_status("socketcan_test"), "0") << read_file(kShare + "/socketcan_test.log");
  const std::string xml = read_file(kShare + "/socketcan_test.xml");
  ASSERT_FALSE(xml.empty()) << "no GoogleTest XML from socketcan_test";
  const std::string tests = xml_root_attribute(xml, "tests");
  std::cout << "vm_check: socketcan_test in the guest: " << tests << " tests, "
            << xml_root_attribute(xml, "failures") << " failures" << std::endl;
  EXPECT_NE(tests, "") << xml;
  EXPECT_NE(tests, "0") << "socketcan_test ran no tests";
  EXPECT_EQ(xml_root_attribute(xml, "failures"), "0") << xml;
  EXPECT_EQ(xml_root_attribute(xml, "errors"), "0") << xml;
  EXPECT_EQ(xml.find("result=\"skipped\""), std::string::npos)
      << "socketcan_test skipped tests where AF_CAN exists:\n" << xml;
}

void expect_sil_run_succeeded(const std::string& name) {
  const std::string dir = kShare + "/" + name;
  EXPECT_EQ(VmCheck::step_status(name), "0")
      << "dct-sil " << name << " failed in the guest:\n" << read_file(kShare + "/" + name + ".log");
  const std::string metrics = read_file(dir + "/metrics.json");
  ASSERT_FALSE(metrics.empty()) << dir << "/metrics.json missing";
  const auto parsed = nlohmann::json::parse(metrics, nullptr, false);
  EXPECT_FALSE(parsed.is_discarded()) << dir << "/metrics.json is not JSON";
  EXPECT_FALSE(read_file(dir + "/trace.csv").empty()) << dir << "/trace.csv missing or empty";
  EXPECT_FALSE(read_file(dir + "/bus.log").empty()) << dir << "/bus.log missing or empty";
}

TEST_F(VmCheck, LockstepSilSucceededOverSocketcan) { expect_sil_run_succeeded("lockstep"); }

TEST_F(VmCheck, RealtimeSilSucceededOverSocketcan) { expect_sil_run_succeeded("realtime"); }

TEST_F(VmCheck, LockstepTraceInGuestIsBitIdenticalToHostUdpRun) {
  ASSERT_EQ(read_file(kOut + "/host-udp-status"), "0\n")
      << "the host reference run over UDP failed:\n" << read_file(kOut + "/host-udp.log");
  const std::string vm = read_file(kShare + "/lockstep/trace.csv");
  const std::string host = read_file(kOut + "/host-udp/trace.csv");
  ASSERT_FALSE(vm.empty());
  ASSERT_FALSE(host.empty());
  if (vm != host) {
    std::size_t line = 1;
    std::size_t i = 0;
    for (; i < vm.size() && i < host.size() && vm[i] == host[i]; ++i) {
      line += vm[i] == '\n' ? 1U : 0U;
    }
    ADD_FAILURE() << "trace.csv differs (vm " << vm.size() << " bytes, host " << host.size()
                  << " bytes), first at byte " << i << ", line " << line;
  }
  std::cout << "vm_check: lockstep trace.csv " << vm.size() << " bytes, identical: "
            << (vm == host ? "yes" : "no") << std::endl;
}

void expect_same_frames(const std::string& name, bool exact) {
  const CandumpLog candump = read_candump_log(kShare + "/" + name + ".candump.log");
  const CandumpLog bus = read_candump_log(kShare + "/" + name + "/bus.log");
  ASSERT_TRUE(candump.opened) << "no candump log for " << name;
  ASSERT_TRUE(bus.opened) << "no bus.log for " << name;
  EXPECT_TRUE(candump.bad_lines.empty()) << "candump line not understood: " << candump.bad_lines[0];
  EXPECT_TRUE(bus.bad_lines.empty()) << "bus.log line not in candump format: " << bus.bad_lines[0];
  std::cout << "vm_check: " << name << ": candump saw " << candump.frames.size()
            << " frames, bus.log holds " << bus.frames.size() << std::endl;
  ASSERT_FALSE(candump.frames.empty()) << "candump saw nothing on vcan0";
  if (!exact) {
    return;
  }
  ASSERT_EQ(candump.frames.size(), bus.frames.size()) << "frame counts differ";
  for (std::size_t i = 0; i < candump.frames.size(); ++i) {
    ASSERT_TRUE(candump.frames[i].same_frame(bus.frames[i]))
        << "frame " << i << ": candump " << to_string(candump.frames[i]) << ", bus.log "
        << to_string(bus.frames[i]);
  }
}

TEST_F(VmCheck, RealCandumpAndBusLogHoldTheSameLockstepFrames) {
  expect_same_frames("lockstep", true);
}

TEST_F(VmCheck, RealCandumpRecordedTheRealtimeRun) { expect_same_frames("realtime", false); }

}  // namespace
}  // namespace dct::vmcheck
