// The SIL seen by the tools transmission engineers use: python-can's own udp_multicast
// can.logger records a launch over the UDP bus (inside a private network namespace), and
// the run's bus.log opens in python-can's CanutilsLogReader, can-utils log2asc and tshark.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "dct/can/bench_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/hal_host/candump_log.hpp"
#include "dct/sil/bridge/plant_bridge.hpp"
#include "sil_test_util.hpp"
#include "support/socket_watch.hpp"

namespace dct::sil {
namespace {

using test::Bin;
using test::RunProgram;

constexpr const char* kPython = "/usr/bin/python3";

bool HavePythonCan() {
  return std::system("/usr/bin/python3 -c 'import can, msgpack' >/dev/null 2>&1") == 0;
}

std::vector<hal_host::CandumpRecord> ReadLog(const std::string& path) {
  hal_host::CandumpFile f = hal_host::ReadCandumpFile(path);
  EXPECT_TRUE(f.ok) << f.error;
  return f.records;
}

std::string Key(const hal::CanFrame& f) {
  std::string k = std::to_string(f.id) + ":";
  for (unsigned i = 0; i < f.dlc; ++i) k += std::to_string(f.data[i]) + ",";
  return k;
}

TEST(SilTools, PythonCanLoggerRecordsALaunchOverUdp) {
  if (!HavePythonCan()) GTEST_SKIP() << "Debian python3-can / python3-msgpack not installed";
  if (!test::EnterPrivateNetworkNamespace()) {
    GTEST_SKIP() << "cannot create a private network namespace (needs CAP_SYS_ADMIN)";
  }
  const std::string dir = test::OutDir("pycan_logger");
  const std::string log = dir + "/python_can.log";
  const pid_t logger = fork();
  if (logger == 0) {
    execl(kPython, kPython, "-m", "can.logger", "-i", "udp_multicast", "-c", "239.74.163.2", "-f",
          log.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Ready once python-can has bound its socket and joined the group (it binds first): from
  // then on every datagram is queued for it, whenever it gets to read it.
  const bool joined = dct::test::WaitFor([] { return dct::test::GroupJoined("239.74.163.2"); },
                                         std::chrono::seconds(60));
  // Paced to real time (about 4500 frames/s) so python-can's receiver keeps up with the
  // socket's queue; lockstep results do not depend on the pace.
  const test::Result r =
      joined ? RunProgram({Bin("dct-sil"), "--scenario", test::ShortScenario(), "--bus",
                           "udp:239.74.163.2:43113", "--speed", "1", "--out", dir})
             : test::Result{-1, "python-can's can.logger never joined 239.74.163.2"};
  // Caught up: its queue is empty and it sleeps in select (twice in a row, 10 ms apart).
  const bool drained = dct::test::WaitUntilDrained(logger, 43113, std::chrono::seconds(60));
  const dct::test::UdpQueues queues = dct::test::QueuesOnPort(43113);
  kill(logger, SIGINT);
  int status = 0;
  waitpid(logger, &status, 0);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(drained) << "python-can never caught up with its socket queue";

  const auto sil = ReadLog(dir + "/bus.log");
  const auto logged = ReadLog(log);
  std::set<std::string> sil_frames;
  for (const auto& rec : sil) sil_frames.insert(Key(rec.frame));
  std::set<std::uint32_t> ids;
  std::size_t foreign = 0;
  for (const auto& rec : logged) {
    ids.insert(rec.frame.id);
    if (sil_frames.count(Key(rec.frame)) == 0) ++foreign;
  }
  // Every message of the catalogue went over python-can's bus, and what it logged is what
  // the SIL logged in bus.log.
  for (const can::MessageSpec* m : can::kAllMessages) {
    EXPECT_EQ(ids.count(m->id), 1U) << m->name << " not seen by python-can";
  }
  for (const can::MessageSpec* m : can::bench::kAllMessages) {
    EXPECT_EQ(ids.count(m->id), 1U) << m->name << " not seen by python-can";
  }
  EXPECT_EQ(foreign, 0U);
  // Every frame of bus.log reached python-can's socket: what it did not log, the kernel
  // counted as dropped for that socket (its queue was full while python-can was descheduled;
  // one frame per datagram). Nothing is lost unaccounted.
  EXPECT_GE(logged.size() + queues.drops, sil.size())
      << logged.size() << " logged + " << queues.drops << " dropped by the kernel, of "
      << sil.size();
  // A tick the lockstep protocol resent went over the wire twice but stands once in bus.log:
  // at most the plant's sensor frames + SIL_SYNC and the TCU's 3 frames + SIL_ACK again.
  constexpr std::size_t kMaxFramesPerResentTick = (kMaxSensorFramesPerTick + 1) + (3 + 1);
  const auto resends = test::Metrics(dir)["run"]["lockstep"]["resends"].get<std::size_t>();
  EXPECT_LE(logged.size() + queues.drops, sil.size() + resends * kMaxFramesPerResentTick)
      << logged.size() << " logged, " << queues.drops << " dropped, " << sil.size()
      << " in bus.log, " << resends << " resends";
  std::printf("python-can logged %zu frames (the kernel dropped %zu); the SIL's bus.log has %zu\n",
              logged.size(), queues.drops, sil.size());
}

// The lines of `text` that contain `needle`.
std::vector<std::string> LinesWith(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) {
    if (line.find(needle) != std::string::npos) out.push_back(line);
  }
  return out;
}

std::string FirstWord(const std::string& line) {
  std::istringstream s(line);
  std::string w;
  s >> w;
  return w;
}

// A lockstep bus.log is stamped from 2000-01-01T00:00:00Z plus simulated time
// (docs/sil.md), and all three tools show those times: the frames of tick 0 at 0, the last
// tick's 0.999 s later (the short scenario lasts 1 s), every frame counted once.
TEST(SilTools, BusLogTimesAreRightInPythonCanLog2ascAndTshark) {
  const std::string dir = test::OutDir("tools_buslog");
  ASSERT_EQ(
      RunProgram({Bin("dct-sil"), "--scenario", test::ShortScenario(), "--inproc", "--out", dir})
          .code,
      0);
  const std::string log = dir + "/bus.log";
  const std::size_t lines = ReadLog(log).size();
  ASSERT_GT(lines, 2000U);  // 1 s: >= 1 frame each way per 1 ms

  if (HavePythonCan()) {
    const test::Result py = RunProgram({kPython, "-c",
                                        "import can,sys\n"
                                        "m=list(can.LogReader(sys.argv[1]))\n"
                                        "assert all(not x.is_extended_id and x.dlc == len(x.data)"
                                        " for x in m)\n"
                                        "assert all(a.timestamp <= b.timestamp"
                                        " for a, b in zip(m, m[1:]))\n"
                                        "print('frames %d first %.6f span %.6f' % (len(m),"
                                        " m[0].timestamp, m[-1].timestamp - m[0].timestamp))\n",
                                        log});
    EXPECT_EQ(py.code, 0) << py.output;
    EXPECT_NE(
        py.output.find("frames " + std::to_string(lines) + " first 946684800.000000 span 0.999000"),
        std::string::npos)
        << py.output;
  } else {
    ADD_FAILURE() << "python3-can missing: tools/install-deps sil installs it";
  }
  if (std::system("command -v log2asc >/dev/null") == 0) {
    const test::Result asc = RunProgram({"/usr/bin/log2asc", "-I", log, "can0"});
    EXPECT_EQ(asc.code, 0) << asc.output;
    // One header (log2asc repeats it for every frame while the seconds field is 0).
    EXPECT_EQ(LinesWith(asc.output, "date ").size(), 1U) << asc.output.substr(0, 400);
    const std::vector<std::string> frames = LinesWith(asc.output, " Rx ");
    ASSERT_EQ(frames.size(), lines) << asc.output.substr(0, 400);
    EXPECT_EQ(FirstWord(frames.front()), "0.000000") << frames.front();
    EXPECT_EQ(FirstWord(frames.back()), "0.999000") << frames.back();
  } else {
    ADD_FAILURE() << "can-utils log2asc missing: tools/install-deps sil installs it";
  }
  if (std::system("command -v tshark >/dev/null") == 0) {
    const test::Result ts =
        RunProgram({"/usr/bin/tshark", "-r", log, "-T", "fields", "-e", "can.id", "-e",
                    "frame.time_epoch", "-e", "frame.time_relative"});
    EXPECT_EQ(ts.code, 0) << ts.output;
    std::istringstream s(ts.output);
    std::string line;
    std::vector<std::string> rows;
    while (std::getline(s, line)) {
      if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) != 0) {
        rows.push_back(line);
      }
    }
    ASSERT_EQ(rows.size(), lines) << ts.output.substr(0, 400);
    EXPECT_NE(rows.front().find("\t946684800.000000000\t0.000000000"), std::string::npos)
        << rows.front();
    EXPECT_NE(rows.back().find("\t946684800.999000000\t0.999000000"), std::string::npos)
        << rows.back();
  } else {
    ADD_FAILURE() << "tshark missing: tools/install-deps sil-tools installs it";
  }
}

}  // namespace
}  // namespace dct::sil
