// The VM check (issue 5): the SIL over real SocketCAN inside a QEMU guest running Debian's own
// kernel, against the same lockstep scenario over the UDP bus on the host.
//
// SetUpTestSuite runs tests/vm/vm-check once (boot, guest job, host reference run); the tests
// then assert on the files it left. Paths come from CMake as compile definitions.
// DCT_VM_CHECK_REUSE=1 skips the run and asserts on the files of the last one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "candump_log.hpp"
#include "dct/can/bench_messages.hpp"
#include "dct/can/spec.hpp"
#include "lockstep_view.hpp"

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

bool exists(const std::string& path) {
  return std::ifstream(path).good();
}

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
    // DCT_VM_CHECK_REUSE=1: assert on the last run's results without booting again (to
    // look into a failure, or to see the assertions fail on a doctored result).
    const char* reuse = std::getenv("DCT_VM_CHECK_REUSE");
    if (reuse != nullptr && std::string(reuse) == "1") {
      std::cout << "vm_check: DCT_VM_CHECK_REUSE=1: reusing the results in " << kOut << std::endl;
      script_status_ = 0;
      return;
    }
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
  ASSERT_TRUE(exists(kOut + "/vm-status"))
      << "vm-check never started the VM (exit " << script_status_
      << "): qemu or Debian's kernel package missing? Its message is printed above.";
  EXPECT_EQ(read_file(kOut + "/vm-status"), "0\n") << "run-vm failed; guest console:\n"
                                                   << read_file(kShare + "/console.log");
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
      << "socketcan_test skipped tests where AF_CAN exists:\n"
      << xml;
}

void expect_sil_run_succeeded(const std::string& name) {
  const std::string dir = kShare + "/" + name;
  EXPECT_EQ(VmCheck::step_status(name), "0") << "dct-sil " << name << " failed in the guest:\n"
                                             << read_file(kShare + "/" + name + ".log");
  const std::string metrics = read_file(dir + "/metrics.json");
  ASSERT_FALSE(metrics.empty()) << dir << "/metrics.json missing";
  const auto parsed = nlohmann::json::parse(metrics, nullptr, false);
  EXPECT_FALSE(parsed.is_discarded()) << dir << "/metrics.json is not JSON";
  EXPECT_FALSE(read_file(dir + "/trace.csv").empty()) << dir << "/trace.csv missing or empty";
  EXPECT_FALSE(read_file(dir + "/bus.log").empty()) << dir << "/bus.log missing or empty";
}

TEST_F(VmCheck, LockstepSilSucceededOverSocketcan) {
  expect_sil_run_succeeded("lockstep");
  const auto vm =
      nlohmann::json::parse(read_file(kShare + "/lockstep/metrics.json"), nullptr, false);
  const auto host =
      nlohmann::json::parse(read_file(kOut + "/host-udp/metrics.json"), nullptr, false);
  ASSERT_FALSE(vm.is_discarded() || host.is_discarded());
  const auto ticks = nlohmann::json::json_pointer("/run/lockstep/ticks");
  ASSERT_TRUE(vm.contains(ticks) && host.contains(ticks)) << vm.dump(2);
  EXPECT_EQ(vm[ticks], host[ticks]) << "the guest and the host ran different numbers of ticks";
  std::cout << "vm_check: lockstep in the guest: " << vm["run"].dump() << std::endl;
}

TEST_F(VmCheck, RealtimeSilSucceededOverSocketcan) {
  expect_sil_run_succeeded("realtime");
  // Under TCG emulation the guest cannot keep 1 kHz: report how far it got, do not judge it.
  const auto m =
      nlohmann::json::parse(read_file(kShare + "/realtime/metrics.json"), nullptr, false);
  if (!m.is_discarded() && m.contains("run")) {
    std::cout << "vm_check: realtime in the guest: " << m["run"].dump() << std::endl;
  }
}

TEST_F(VmCheck, LockstepTraceInGuestIsBitIdenticalToHostUdpRun) {
  ASSERT_EQ(read_file(kOut + "/host-udp-status"), "0\n")
      << "the host reference run over UDP failed:\n"
      << read_file(kOut + "/host-udp.log");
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
  std::cout << "vm_check: lockstep trace.csv " << vm.size()
            << " bytes, identical: " << (vm == host ? "yes" : "no") << std::endl;
}

struct Logs {
  CandumpLog candump;  // what real candump -L vcan0 saw during the run
  CandumpLog bus;      // the project's bus.log of the run
};

Logs read_logs(const std::string& name) {
  Logs logs{read_candump_log(kShare + "/" + name + ".candump.log"),
            read_candump_log(kShare + "/" + name + "/bus.log")};
  EXPECT_TRUE(logs.candump.opened) << "no candump log for " << name;
  EXPECT_TRUE(logs.bus.opened) << "no bus.log for " << name;
  EXPECT_TRUE(logs.candump.bad_lines.empty())
      << "candump line not understood: " << logs.candump.bad_lines.front();
  EXPECT_TRUE(logs.bus.bad_lines.empty())
      << "bus.log line not in candump format: " << logs.bus.bad_lines.front();
  EXPECT_FALSE(logs.candump.frames.empty()) << "candump saw nothing on vcan0 during " << name;
  return logs;
}

// Index of the first frame where a and b differ (a.size() if b starts with all of a).
std::size_t first_difference(const std::vector<LoggedFrame>& a, const std::vector<LoggedFrame>& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i].same_frame(b[i])) ++i;
  return i;
}

std::string frame_at(const std::vector<LoggedFrame>& frames, std::size_t i) {
  return i < frames.size() ? to_string(frames[i]) : std::string("(end)");
}

TEST_F(VmCheck, RealCandumpAndBusLogHoldTheSameLockstepFrames) {
  const Logs logs = read_logs("lockstep");
  const LockstepView view = ReduceToLockstepView(logs.candump.frames);
  std::cout << "vm_check: lockstep: candump saw " << logs.candump.frames.size() << " frames ("
            << view.syncs << " SIL_SYNC, " << view.acks << " SIL_ACK, " << view.resent_plant_blocks
            << " resent plant ticks, " << view.resent_tcu_blocks
            << " resent TCU answers); bus.log holds " << logs.bus.frames.size() << std::endl;
  EXPECT_EQ(view.unknown_frames, 0U) << "frames of neither side on vcan0";
  EXPECT_EQ(view.unterminated_frames, 0U) << "frames after the last SIL_SYNC/SIL_ACK";
  EXPECT_GT(view.syncs, 0U) << "no SIL_SYNC on vcan0: not a lockstep run?";
  const auto& bus = logs.bus.frames;
  const std::size_t i = first_difference(view.frames, bus);
  EXPECT_EQ(view.frames.size(), bus.size()) << "frame counts differ";
  EXPECT_TRUE(i == view.frames.size() && i == bus.size())
      << "first difference at frame " << i << ": candump " << frame_at(view.frames, i)
      << ", bus.log " << frame_at(bus, i);
}

// Real time: the plant logs its own frames as it sends them and the TCU's as it reads them
// (the latest first each period), so the two directions are compared separately. The TCU's
// last frames, sent after the plant's final read, are on the bus but not in bus.log.
TEST_F(VmCheck, RealCandumpAndBusLogAgreeOnTheRealtimeRun) {
  const Logs logs = read_logs("realtime");
  const auto wire_plant = SentBy(logs.candump.frames, can::bench::Side::kPlant);
  const auto wire_tcu = SentBy(logs.candump.frames, can::bench::Side::kTcu);
  const auto log_plant = SentBy(logs.bus.frames, can::bench::Side::kPlant);
  const auto log_tcu = SentBy(logs.bus.frames, can::bench::Side::kTcu);
  std::cout << "vm_check: realtime: candump saw " << logs.candump.frames.size() << " frames ("
            << wire_plant.size() << " plant, " << wire_tcu.size() << " TCU); bus.log holds "
            << logs.bus.frames.size() << " (" << log_plant.size() << " plant, " << log_tcu.size()
            << " TCU)" << std::endl;
  // In real time the plant's SIL_SYNC carries its clock (docs/sil.md); no SIL_ACK.
  const auto syncs = [](const std::vector<LoggedFrame>& frames) {
    return std::count_if(frames.begin(), frames.end(), [](const LoggedFrame& f) {
      return !f.extended && !f.remote && f.id == can::bench::kSilSync.id;
    });
  };
  const auto wire_syncs = static_cast<std::size_t>(syncs(logs.candump.frames));
  EXPECT_EQ(wire_plant.size() + wire_tcu.size() + wire_syncs, logs.candump.frames.size())
      << "frames of neither side on vcan0";
  EXPECT_GT(wire_syncs, 0U) << "the plant sent no SIL_SYNC in real time";
  EXPECT_EQ(wire_syncs, static_cast<std::size_t>(syncs(logs.bus.frames)))
      << "bus.log's SIL_SYNC frames are not what was on the wire";
  const std::size_t p = first_difference(wire_plant, log_plant);
  EXPECT_TRUE(p == wire_plant.size() && p == log_plant.size())
      << "plant frames differ at " << p << ": candump " << frame_at(wire_plant, p) << ", bus.log "
      << frame_at(log_plant, p);
  const std::size_t t = first_difference(log_tcu, wire_tcu);
  EXPECT_EQ(t, log_tcu.size()) << "bus.log's TCU frames are not what was on the wire, from " << t
                               << ": bus.log " << frame_at(log_tcu, t) << ", candump "
                               << frame_at(wire_tcu, t);
  EXPECT_FALSE(log_tcu.empty()) << "the plant received no TCU frame in real time";
}

}  // namespace
}  // namespace dct::vmcheck
