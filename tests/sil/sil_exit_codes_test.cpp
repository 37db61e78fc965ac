// The SIL programs as command-line tools (docs/sil.md, "Exit codes"): each exit code pinned
// for each program, option errors reported before anything starts, --help does nothing else,
// an earlier run never overwritten silently, an early stop leaves complete records.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "sil_test_util.hpp"

namespace dct::sil {
namespace {

using test::Bin;
using test::RunProgram;
using test::Scenario;
namespace fs = std::filesystem;

constexpr int kOk = 0;
constexpr int kUsage = 2;
constexpr int kCannotOpen = 3;
constexpr int kStopped = 5;

std::string Joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += a + " ";
  return s;
}

struct CodeCase {
  std::vector<std::string> args;
  int code;
  const char* message;
};

void ExpectCodes(const std::vector<CodeCase>& cases) {
  for (const CodeCase& c : cases) {
    const test::Result r = RunProgram(c.args);
    EXPECT_EQ(r.code, c.code) << Joined(c.args) << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << Joined(c.args) << "\n" << r.output;
  }
}

// The number of comma-separated fields of every line of a CSV file is the header's.
void ExpectCompleteRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << path;
  const auto fields = std::count(line.begin(), line.end(), ',');
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), fields) << path << " row " << rows;
  }
  EXPECT_GT(rows, 0) << path;
}

TEST(SilExitCodes, OptionErrorsAreTwoAndNameTheOptionFirst) {
  const std::string s = Scenario("launch_50_flat_one");
  ExpectCodes({
      {{Bin("dct-sil"), "--bogus"}, kUsage, "--bogus"},
      {{Bin("dct-sil"), "--scenario", s, "--bogus"}, kUsage, "--bogus"},
      {{Bin("dct-sil")}, kUsage, "--scenario is required"},
      {{Bin("dct-sil"), "--scenario", s, "--timeout", "0"}, kUsage, "--timeout"},
      {{Bin("dct-sil"), "--scenario", s, "--arithmetic", "double"}, kUsage, "--arithmetic"},
      {{Bin("dct-sil"), "--scenario", s, "--speed", "x"}, kUsage, "--speed"},
      {{Bin("dct-plant"), "--bogus"}, kUsage, "--bogus"},
      {{Bin("dct-plant"), "--scenario", s}, kUsage, "--out is required"},
      {{Bin("dct-plant"), "--scenario", s, "--out", "/tmp/x", "--max-resends", "0"},
       kUsage,
       "--max-resends"},
      {{Bin("dct-tcu"), "--bogus"}, kUsage, "--bogus"},
      {{Bin("dct-tcu"), "--calibration", "racing.bin"},
       kUsage,
       "racing.bin: cannot read the calibration image"},
      {{Bin("dct-tcu"), "--idle-exit", "-1"}, kUsage, "--idle-exit"},
      {{Bin("dct-tcu"), "--fault", "drop:PT_CLUTCH_FAST@1"},
       kUsage,
       "dct-tcu takes one kill:dct-tcu@T or stop:dct-tcu@T"},
      {{Bin("dct-tcu"), "--fault", "kill:dct-tcu@1", "--fault", "stop:dct-tcu@2"},
       kUsage,
       "dct-tcu takes one kill:dct-tcu@T"},
      {{Bin("dct-plant"), "--scenario", s, "--out", "/tmp/x", "--fault", "kill:dct-tcu@1"},
       kUsage,
       "dct-tcu's own fault"},
  });
}

// Every numeric option refuses NaN, infinities, junk and out-of-range values; no path may be
// an empty string; every program refuses them before it starts anything (exit 2).
TEST(SilExitCodes, NumbersMustBeFiniteAndInRangeAndPathsNonEmpty) {
  const std::string s = Scenario("launch_50_flat_one");
  const std::string out = test::OutDir("bad_numbers") + "/not_created";
  std::vector<CodeCase> cases;
  const std::vector<std::pair<std::string, std::string>> numeric = {
      {"--ack-timeout-ms", "10000.5"}, {"--startup-timeout", "0"}, {"--speed", "-1"}};
  for (const char* program : {"dct-sil", "dct-plant"}) {
    for (const auto& [option, outside] : numeric) {
      for (const std::string& bad : {std::string("nan"), std::string("inf"), std::string("-inf"),
                                     std::string("1e400"), std::string("5x"), outside}) {
        cases.push_back(
            {{Bin(program), "--scenario", s, "--out", out, option, bad}, kUsage, option.c_str()});
      }
    }
    cases.push_back(
        {{Bin(program), "--scenario", s, "--out", ""}, kUsage, "--out: must not be empty"});
    cases.push_back({{Bin(program), "--scenario", "", "--out", out}, kUsage, "--scenario"});
    cases.push_back({{Bin(program), "--scenario", s, "--out", out, "--bus", ""}, kUsage, "--bus"});
  }
  for (const std::string& bad : {std::string("nan"), std::string("inf"), std::string("86401")}) {
    cases.push_back(
        {{Bin("dct-sil"), "--scenario", s, "--out", out, "--timeout", bad}, kUsage, "--timeout"});
  }
  cases.push_back(
      {{Bin("dct-sil"), "--scenario", s, "--inproc", "--record-io", ""}, kUsage, "--record-io"});
  for (const std::string& bad : {std::string("nan"), std::string("inf"), std::string("3601")}) {
    cases.push_back({{Bin("dct-tcu"), "--idle-exit", bad}, kUsage, "--idle-exit"});
  }
  cases.push_back({{Bin("dct-tcu"), "--metrics", ""}, kUsage, "--metrics"});
  cases.push_back({{Bin("dct-tcu"), "--calibration", ""}, kUsage, "--calibration"});
  ExpectCodes(cases);
  EXPECT_FALSE(fs::exists(out));
}

// --speed 0 runs unpaced; a speed above 0 but slower than one 1 ms tick per wall second is
// refused before anything starts (1e-9 waited 11.6 days a tick and ignored SIGTERM), naming the
// option, the value and what is allowed. The slowest allowed speed runs (stopped by --timeout).
TEST(SilExitCodes, SpeedBetweenZeroAndOneTickASecondIsRefused) {
  const std::string s = Scenario("launch_50_flat_one");
  const std::string out = test::OutDir("slow_speed") + "/not_created";
  std::vector<CodeCase> cases;
  for (const char* program : {"dct-sil", "dct-plant"}) {
    const auto speed = [&](const char* value) {
      return std::vector<std::string>{Bin(program), "--scenario", s,    "--out",
                                      out,          "--speed",    value};
    };
    cases.push_back({speed("1e-9"), kUsage,
                     "--speed: '1e-9' is outside [0.001, 1e+06] or 0 (as fast as possible)"});
    cases.push_back({speed("0.0009"), kUsage, "--speed: '0.0009' is outside [0.001, 1e+06]"});
    cases.push_back({speed("1e-310"), kUsage, "--speed: '1e-310' is outside [0.001, 1e+06]"});
    cases.push_back({speed("1e-400"), kUsage, "--speed: '1e-400' is too small to tell from 0"});
    cases.push_back({speed("-0.5"), kUsage, "--speed: '-0.5' is outside [0.001, 1e+06]"});
  }
  ExpectCodes(cases);
  EXPECT_FALSE(fs::exists(out));
  const std::string dir = test::OutDir("slowest_speed");
  const test::Result r = RunProgram({Bin("dct-sil"), "--scenario", s, "--inproc", "--speed",
                                     "0.001", "--timeout", "1", "--quiet", "--out", dir});
  EXPECT_EQ(r.code, kStopped) << r.output;
  EXPECT_EQ(test::Metrics(dir)["sil"]["stopped"], "timeout");
}

// dct-mcu-record checks its options as the SIL programs do, with the same exit codes, before
// it runs anything (a device as --scenario would hang the parser; NaN would run forever).
TEST(SilExitCodes, McuRecordChecksItsOptionsFirst) {
  const std::string s = Scenario("launch_50_flat_one");
  const std::string out = test::OutDir("mcu_record") + "/x.rec";
  std::vector<CodeCase> cases;
  for (const std::string& bad :
       {std::string("nan"), std::string("inf"), std::string("-1"), std::string("601")}) {
    cases.push_back({{Bin("dct-mcu-record"), "--scenario", s, "--out", out, "--duration", bad},
                     kUsage,
                     "--duration"});
  }
  cases.push_back({{Bin("dct-mcu-record"), "--scenario", "/dev/zero", "--out", out},
                   kUsage,
                   "not a regular file"});
  cases.push_back({{Bin("dct-mcu-record"), "--out", out}, kUsage, "--scenario is required"});
  cases.push_back({{Bin("dct-mcu-record"), "--scenario", s, "--out", ""}, kUsage, "--out"});
  cases.push_back({{Bin("dct-mcu-record"), "--scenario", s, "--out", out, "--arithmetic", "double"},
                   kUsage,
                   "--arithmetic"});
  cases.push_back({{Bin("dct-mcu-record"), "--scenario", s, "--out", "/nonexistent/x.rec"},
                   kCannotOpen,
                   "--out /nonexistent/x.rec"});
  ExpectCodes(cases);
  EXPECT_FALSE(fs::exists(out));
  const test::Result help = RunProgram({Bin("dct-mcu-record"), "--help"});
  EXPECT_EQ(help.code, kOk);
  EXPECT_NE(help.output.find("Exit codes:"), std::string::npos) << help.output;
  const test::Result ok =
      RunProgram({Bin("dct-mcu-record"), "--scenario", s, "--out", out, "--duration", "0.05"});
  EXPECT_EQ(ok.code, kOk) << ok.output;
  EXPECT_TRUE(fs::exists(out));
}

// A scenario must be a regular file of sane size (a device or FIFO would hang the parser), and
// a fault must act within the run; both are refused before anything starts.
TEST(SilExitCodes, ScenarioFilesAndFaultTimesAreCheckedFirst) {
  const std::string dir = test::OutDir("bad_inputs");
  const std::string out = dir + "/not_created";
  const std::string fifo = dir + "/scenario.fifo", big = dir + "/big.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(big) << std::string((1U << 20U) + 1U, '#');
  const std::string s = Scenario("launch_50_flat_one");  // 5 s
  std::vector<CodeCase> cases;
  for (const char* program : {"dct-sil", "dct-plant"}) {
    cases.push_back({{Bin(program), "--scenario", "/dev/zero", "--out", out},
                     kUsage,
                     "--scenario /dev/zero: not a regular file"});
    cases.push_back(
        {{Bin(program), "--scenario", fifo, "--out", out}, kUsage, "not a regular file"});
    cases.push_back({{Bin(program), "--scenario", big, "--out", out}, kUsage, "bytes, more than"});
    cases.push_back(
        {{Bin(program), "--scenario", dir, "--out", out}, kUsage, "not a regular file"});
    cases.push_back(
        {{Bin(program), "--scenario", dir + "/none.toml", "--out", out}, kUsage, "no such file"});
  }
  // The calibration inputs too (a device would hang the TOML parser or the image reader).
  cases.push_back({{Bin("dct-tcu"), "--calibration", "/dev/zero"}, kUsage, "not a regular file"});
  for (const char* option : {"--toml", "--check", "--scenario"}) {
    cases.push_back({{Bin("dct-calibration"), option, "/dev/zero", "--output", dir + "/c.bin"},
                     kUsage,
                     "not a regular file"});
  }
  for (const char* fault :
       {"drop:PT_CLUTCH_FAST@5", "corrupt:0x100@99", "lose:ENGINE_STATUS@1e5"}) {
    cases.push_back({{Bin("dct-sil"), "--scenario", s, "--inproc", "--out", out, "--fault", fault},
                     kUsage,
                     "is not within the run"});
    cases.push_back({{Bin("dct-plant"), "--scenario", s, "--out", out, "--fault", fault},
                     kUsage,
                     "is not within the run"});
  }
  ExpectCodes(cases);
  EXPECT_FALSE(fs::exists(out));
  // The last tick of the run is still inside it.
  EXPECT_EQ(RunProgram({Bin("dct-sil"), "--scenario", test::ShortScenario(), "--inproc", "--quiet",
                        "--fault", "drop:PT_CLUTCH_FAST@0.999", "--out", dir + "/last_tick"})
                .code,
            kOk);
}

// Exit 4: the run finished but its results did not fit. A 64 KiB tmpfs in a private mount
// namespace (the trace of a 1 s run is ~10x that), in-process and over the UDP bus.
TEST(SilExitCodes, ResultsThatCannotBeWrittenAreFour) {
  constexpr int kWriteFailed = 4;
  const std::string dir = test::OutDir("disk_full");
  const std::string scenario = test::ShortScenario();
  for (const std::string& bus : {std::string("--inproc"), std::string("--bus=udp")}) {
    const std::string cmd =
        "ip link set lo up && ip route add 224.0.0.0/4 dev lo && "
        "mount -t tmpfs -o size=64k tmpfs '" +
        dir + "' && exec '" + Bin("dct-sil") + "' --scenario '" + scenario + "' " + bus +
        " --quiet --out '" + dir + "/run'";
    const test::Result r = RunProgram({"/usr/bin/unshare", "-m", "-n", "/bin/sh", "-c", cmd});
    EXPECT_EQ(r.code, kWriteFailed) << bus << "\n" << r.output;
    EXPECT_NE(r.output.find("write failed"), std::string::npos) << bus << "\n" << r.output;
  }
}

// Exit 1: the run started and failed. dct-plant alone on a UDP bus with no TCU gives up when
// its startup timeout passes; dct-sil whose dct-tcu is killed in the middle of a run names the
// dead process (the plant finds it silent and runs on alone first). Each in private network,
// mount and PID namespaces, so the multicast stays on loopback and pkill sees only this test's
// processes.
TEST(SilExitCodes, ARunThatStartsAndFailsIsOne) {
  constexpr int kRunFailed = 1;
  const std::string namespaces = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && ";
  const std::string alone = test::OutDir("plant_alone");
  const test::Result plant =
      RunProgram({"/usr/bin/unshare", "-n", "/bin/sh", "-c",
                  namespaces + "exec '" + Bin("dct-plant") + "' --scenario '" +
                      test::ShortScenario() + "' --bus udp --startup-timeout 0.3 --key-file '" +
                      test::TestKeyFile() + "' --out '" + alone + "'"});
  EXPECT_EQ(plant.code, kRunFailed) << plant.output;
  EXPECT_NE(plant.output.find("no answer from a TCU"), std::string::npos) << plant.output;

  const std::string dir = test::OutDir("tcu_killed");
  // Waits (without a fixed sleep) until the plant has written trace rows, then kills dct-tcu.
  const std::string script = namespaces + "'" + Bin("dct-sil") + "' --scenario '" +
                             Scenario("launch_50_flat_one") +
                             "' --bus udp --speed 1 --quiet --force --out '" + dir +
                             "' & sil=$!; "
                             "until [ \"$(wc -l < '" +
                             dir +
                             "/trace.csv' 2>/dev/null || echo 0)\" -gt 100 ]; do "
                             "kill -0 $sil 2>/dev/null || break; sleep 0.01; done; "
                             "pkill -KILL -x dct-tcu; wait $sil";
  const test::Result sil = RunProgram(
      {"/usr/bin/unshare", "-m", "-n", "-p", "-f", "--mount-proc", "/bin/sh", "-c", script});
  EXPECT_EQ(sil.code, kRunFailed) << sil.output;
  EXPECT_NE(sil.output.find("dct-tcu exited early"), std::string::npos) << sil.output;
  ExpectCompleteRows(dir + "/trace.csv");
}

// "--out=" is an empty value, not a missing one: named as such before anything starts.
TEST(SilExitCodes, AnEmptyValueAfterAnEqualsSignIsNamed) {
  const std::string s = Scenario("launch_50_flat_one");
  const std::string out = test::OutDir("empty_equals") + "/not_created";
  ExpectCodes({
      {{Bin("dct-sil"), "--scenario", s, "--out="}, kUsage, "--out: must not be empty"},
      {{Bin("dct-sil"), "--scenario=", "--out", out}, kUsage, "--scenario: must not be empty"},
      {{Bin("dct-plant"), "--scenario", s, "--out="}, kUsage, "--out: must not be empty"},
      {{Bin("dct-tcu"), "--metrics="}, kUsage, "--metrics: must not be empty"},
      {{Bin("dct-mcu-record"), "--scenario", s, "--out="}, kUsage, "--out: must not be empty"},
      {{Bin("dct-sil"), "--bogus="}, kUsage, "--bogus"},
  });
  EXPECT_FALSE(fs::exists(out));
}

// The other command-line tools use the same numbers for the same things (docs/sil.md, "Exit
// codes"): each code each tool has, pinned. An output under a regular file cannot be created,
// even by root.
TEST(SilExitCodes, ToolsUseTheirDocumentedCodes) {
  constexpr int kDiffers = 1;
  constexpr int kWriteFailed = 4;
  const std::string dir = test::OutDir("tool_codes");
  const std::string file = dir + "/a_file";
  std::ofstream(file) << "x\n";
  const std::string s = Scenario("launch_50_flat_one");
  const std::string cal = Bin("dct-calibration");
  const std::string plant_sim = DCT_PLANT_SIM_BIN;
  const std::string plant_scenario =
      std::string(DCT_SOURCE_DIR) + "/sil/scenarios/open_loop/open_loop_30_flat_one.toml";
  ExpectCodes({
      {{cal, "--bogus"}, kUsage, "--bogus"},
      {{cal, "--check", "/dev/zero"}, kUsage, "not a regular file"},
      {{cal, "--scenario", s}, kUsage, "--output FILE is required"},
      {{cal, "--scenario", s, "--output", file + "/x.bin"}, kCannotOpen, "x.bin"},
      {{cal, "--scenario", s, "--output", dir + "/c.bin"}, kOk, ""},
      {{cal, "--check", dir + "/c.bin"}, kOk, "SpeedKp"},
      {{cal, "--help"}, kOk, "Exit codes:"},
      {{DCT_DBC_BIN, "--bogus"}, kUsage, "--bogus"},
      {{DCT_DBC_BIN, "--check", "/dev/zero"}, kUsage, "not a regular file"},
      {{DCT_DBC_BIN, "--check", file}, kDiffers, "differs from the catalogue"},
      {{DCT_DBC_BIN, "--output", file + "/x.dbc"}, kCannotOpen, "cannot write"},
      {{DCT_DBC_BIN, "--check", std::string(DCT_SOURCE_DIR) + "/docs/dct.dbc"}, kOk, ""},
      {{DCT_DBC_BIN, "--help"}, kOk, "Exit codes:"},
      {{plant_sim, "--bogus"}, kUsage, "--bogus"},
      {{plant_sim, "--scenario", plant_scenario}, kUsage, "are required"},
      {{plant_sim, "--scenario", "/dev/zero", "--out", dir + "/p"}, kUsage, "not a regular file"},
      {{plant_sim, "--scenario", plant_scenario, "--out", file + "/p"},
       kCannotOpen,
       "cannot write"},
      {{plant_sim, "--scenario", plant_scenario, "--out", dir + "/again"}, kOk, ""},
      {{plant_sim, "--scenario", plant_scenario, "--out", dir + "/again"},
       kUsage,
       "holds an earlier run (trace.csv); choose another folder, or --force"},
      {{plant_sim, "--scenario", plant_scenario, "--out", dir + "/again", "--force"}, kOk, ""},
      {{plant_sim, "--help"}, kOk, "Exit codes:"},
  });
  // 4: the trace did not fit (a 16 KiB tmpfs in a private mount namespace).
  const std::string full = test::OutDir("tool_codes_full");
  const test::Result r =
      RunProgram({"/usr/bin/unshare", "-m", "/bin/sh", "-c",
                  "mount -t tmpfs -o size=16k tmpfs '" + full + "' && exec '" + plant_sim +
                      "' --scenario '" + plant_scenario + "' --out '" + full + "/p'"});
  EXPECT_EQ(r.code, kWriteFailed) << r.output;
  EXPECT_NE(r.output.find("error writing"), std::string::npos) << r.output;
}

TEST(SilExitCodes, HelpPrintsHelpAndDoesNothingElse) {
  const std::string cwd = test::OutDir("help_cwd");
  for (const char* program : {"dct-sil", "dct-plant", "dct-tcu"}) {
    const test::Result r =
        RunProgram({"/bin/sh", "-c", "cd '" + cwd + "' && exec '" + Bin(program) + "' --help"});
    EXPECT_EQ(r.code, kOk) << program;
    EXPECT_NE(r.output.find("Exit codes:"), std::string::npos) << program << r.output;
    EXPECT_TRUE(fs::is_empty(cwd)) << program << " wrote something";
  }
}

TEST(SilExitCodes, BadBusOrRecordFileFailsBeforeAnythingIsCreated) {
  const std::string out = testing::TempDir() + "/dct_sil_test/not_created";
  fs::remove_all(out);
  const std::string s = Scenario("launch_50_flat_one");
  ExpectCodes({
      {{Bin("dct-sil"), "--scenario", s, "--bus", "udp:1.2.3", "--out", out}, kUsage, "--bus"},
      {{Bin("dct-sil"), "--scenario", s, "--bus", "inproc:two", "--out", out},
       kUsage,
       "use --inproc"},
      {{Bin("dct-sil"), "--scenario", s, "--inproc", "--bus", "udp", "--out", out},
       kUsage,
       "choose one"},
      {{Bin("dct-sil"), "--scenario", s, "--bus", "socketcan:nosuchcan0", "--out", out},
       kCannotOpen,
       "nosuchcan0"},
      {{Bin("dct-sil"), "--scenario", s, "--inproc", "--record-io", "/nonexistent/x.rec", "--out",
        out},
       kCannotOpen,
       "--record-io /nonexistent/x.rec"},
      {{Bin("dct-tcu"), "--record-io", "/nonexistent/x.rec"}, kCannotOpen, "--record-io"},
      {{Bin("dct-tcu"), "--bus", "socketcan:nosuchcan0"}, kCannotOpen, "nosuchcan0"},
      {{Bin("dct-plant"), "--scenario", s, "--bus", "socketcan:nosuchcan0", "--out", out,
        "--key-file", test::TestKeyFile()},
       kCannotOpen,
       "nosuchcan0"},
  });
  EXPECT_FALSE(fs::exists(out));
}

TEST(SilExitCodes, AnEarlierRunIsNeverOverwrittenWithoutForce) {
  const std::string dir = test::OutDir("earlier_run");
  const std::string s = test::ShortScenario();
  ASSERT_EQ(RunProgram({Bin("dct-sil"), "--scenario", s, "--inproc", "--quiet", "--out", dir}).code,
            kOk);
  const std::string before = test::FileBytes(dir + "/metrics.json");
  const test::Result again =
      RunProgram({Bin("dct-sil"), "--scenario", s, "--inproc", "--out", dir});
  EXPECT_EQ(again.code, kUsage);
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(test::FileBytes(dir + "/metrics.json"), before);
  EXPECT_EQ(RunProgram({Bin("dct-sil"), "--scenario", s, "--inproc", "--force", "--out", dir}).code,
            kOk);
}

TEST(SilExitCodes, DefaultOutputIsANewFolderPerRun) {
  const std::string cwd = test::OutDir("default_out");
  const std::string cmd = "cd '" + cwd + "' && exec '" + Bin("dct-sil") + "' --scenario '" +
                          test::ShortScenario() + "' --inproc";
  const test::Result first = RunProgram({"/bin/sh", "-c", cmd});
  const test::Result second = RunProgram({"/bin/sh", "-c", cmd});
  ASSERT_EQ(first.code, kOk) << first.output;
  ASSERT_EQ(second.code, kOk) << second.output;
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(cwd + "/results")) runs.push_back(e.path());
  ASSERT_EQ(runs.size(), 2U);
  for (const fs::path& run : runs) {
    EXPECT_EQ(run.filename().string().rfind("short_launch-", 0), 0U) << run;
    EXPECT_TRUE(fs::exists(run / "metrics.json")) << run;
    const std::string name = run.filename().string();
    EXPECT_TRUE(first.output.find(name) != std::string::npos ||
                second.output.find(name) != std::string::npos)
        << "no summary names the output folder " << run;
  }
}

TEST(SilExitCodes, SummaryStatesOutcomeFaultsAndOutputs) {
  const std::string dir = test::OutDir("summary");
  const test::Result r =
      RunProgram({Bin("dct-sil"), "--scenario", test::ShortScenario(), "--inproc", "--fault",
                  "drop:PT_CLUTCH_FAST@0.5", "--out", dir});
  ASSERT_EQ(r.code, kOk) << r.output;
  for (const char* text : {": OK", "lock-up", "drop:PT_CLUTCH_FAST@0.5", "diagnostic 0x11",
                           "fault latched", "trace.csv"}) {
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
  }
  EXPECT_NE(r.output.find(dir), std::string::npos) << r.output;
  const test::Result quiet = RunProgram({Bin("dct-sil"), "--scenario", test::ShortScenario(),
                                         "--inproc", "--quiet", "--force", "--out", dir});
  EXPECT_EQ(quiet.code, kOk);
  EXPECT_EQ(quiet.output, "");
}

// --timeout stops an in-process run as it stops two processes: exit 5, complete records.
TEST(SilExitCodes, TimeoutStopsAnInprocRunWithCompleteRecords) {
  const std::string dir = test::OutDir("timeout_inproc");
  const test::Result r = RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_two"),
                                     "--inproc", "--speed", "1", "--timeout", "1", "--out", dir});
  EXPECT_EQ(r.code, kStopped) << r.output;
  EXPECT_NE(r.output.find("--timeout 1 s reached"), std::string::npos) << r.output;
  ExpectCompleteRows(dir + "/trace.csv");
  const nlohmann::json m = test::Metrics(dir);
  EXPECT_EQ(m["sil"]["stopped"], "timeout");
  EXPECT_EQ(m["run"]["stopped"], true);
  EXPECT_LT(m["trace_rows"].get<int>(), 5000);
}

// SIGINT as from a terminal: the run stops, exit 5, complete records, metrics.json.
TEST(SilExitCodes, InterruptStopsAnInprocRunWithCompleteRecords) {
  const std::string dir = test::OutDir("interrupt_inproc");
  const std::string program = Bin("dct-sil");
  const std::string scenario = Scenario("launch_50_flat_two");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(program.c_str(), program.c_str(), "--scenario", scenario.c_str(), "--inproc", "--speed",
          "1", "--quiet", "--out", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Readiness: the run has started once trace.csv holds rows.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         (!fs::exists(dir + "/trace.csv") || fs::file_size(dir + "/trace.csv") < 4096)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kStopped);
  ExpectCompleteRows(dir + "/trace.csv");
  EXPECT_EQ(test::Metrics(dir)["sil"]["stopped"], "interrupted");
}

}  // namespace
}  // namespace dct::sil

namespace dct::sil {
namespace {

// The scripts: --help prints the usage and does nothing else (no download, no run, no
// folder, no cache), an unknown option is an error.
TEST(SilExitCodes, ScriptsHelpPrintsHelpAndDoesNothingElse) {
  const std::string cwd = test::OutDir("script_help_cwd");
  const std::string home = test::OutDir("script_help_home");
  for (const char* script : {"sil/demo", "tests/vm/fetch-kernel", "tests/vm/vm-check",
                             "tests/vm/run-vm", "tests/vm/build-initramfs"}) {
    const std::string path = std::string(DCT_SOURCE_DIR) + "/" + script;
    const test::Result help =
        RunProgram({"/bin/sh", "-c",
                    "cd '" + cwd + "' && HOME='" + home + "' XDG_CACHE_HOME='" + home +
                        "/cache' exec '" + path + "' --help"});
    EXPECT_EQ(help.code, kOk) << script << "\n" << help.output;
    EXPECT_GT(help.output.size(), 100U) << script;
    EXPECT_EQ(help.output.find("set -euo"), std::string::npos) << script << help.output;
    EXPECT_TRUE(fs::is_empty(cwd)) << script << " wrote into the current folder";
    EXPECT_TRUE(fs::is_empty(home)) << script << " wrote into HOME";
    const test::Result bad = RunProgram({path, "--bogus"});
    EXPECT_NE(bad.code, kOk) << script;
    EXPECT_NE(bad.output.find("--bogus"), std::string::npos) << script << bad.output;
  }
}

}  // namespace
}  // namespace dct::sil
