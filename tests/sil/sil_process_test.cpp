// Whole launches through the SIL processes (dct-sil starting dct-plant and dct-tcu, or both
// in one process with --inproc): lockstep determinism across runs and transports, fault
// injection putting the firmware in its safe state within the stated time, lost frames
// recovered, bad arguments and files rejected with a message and a non-zero exit.
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dct/can/messages.hpp"
#include "dct/sil/trace.hpp"
#include "sil_test_util.hpp"
#include "trace_digest.hpp"

namespace dct::sil {
namespace {

using test::Bin;
using test::FileBytes;
using test::Metrics;
using test::RunProgram;
using test::Scenario;
using test::ShortScenario;

// docs/sil.md "Safe state": a frame the firmware acts on is declared lost after its
// catalogue timeout (PT_CLUTCH_FAST 10 ms); the next 1 ms run latches the fault and writes
// zero currents; the plant applies them from the next tick. So the currents are zero at the
// latest timeout + 2 ms after the last good frame; TCU_STATUS (10 ms) reports it at most
// 10 ms later.
constexpr double kSecondsPerMs = 1e-3;
constexpr double kFastTimeout_s = can::kPtClutchFast.timeout_ms * kSecondsPerMs;
constexpr double kTaskPeriod_s = can::kTcuSolenoidCmd.cycle_ms * kSecondsPerMs;  // 1 ms task
constexpr double kStatusPeriod_s = can::kTcuStatus.cycle_ms * kSecondsPerMs;
constexpr int kPhaseSafe = static_cast<int>(can::LaunchPhase::kSafe);

std::vector<TraceRow> Trace(const std::string& dir) {
  std::string error;
  std::vector<TraceRow> rows = ReadTraceFile(dir + "/trace.csv", error);
  EXPECT_FALSE(rows.empty()) << error;
  return rows;
}

TEST(SilProcess, LockstepRunsAreBitIdentical) {
  const std::string a = test::OutDir("repeat_a");
  const std::string b = test::OutDir("repeat_b");
  ASSERT_EQ(RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_two"), "--inproc",
                        "--out", a})
                .code,
            0);
  // The second run with the first run's keys (its keys.txt): the MACs on the bus are the same.
  ASSERT_TRUE(std::filesystem::exists(a + "/keys.txt"));
  ASSERT_EQ(RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_two"), "--inproc",
                        "--key-file", a + "/keys.txt", "--out", b})
                .code,
            0);
  EXPECT_EQ(FileBytes(a + "/trace.csv"), FileBytes(b + "/trace.csv"));
  EXPECT_EQ(FileBytes(a + "/bus.log"), FileBytes(b + "/bus.log"));
  EXPECT_FALSE(std::filesystem::exists(b + "/keys.txt")) << "given keys are not copied";
  // Other keys: other MACs on the bus, the same behaviour.
  const std::string c = test::OutDir("repeat_c");
  ASSERT_EQ(RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_two"), "--inproc",
                        "--out", c})
                .code,
            0);
  EXPECT_EQ(FileBytes(a + "/trace.csv"), FileBytes(c + "/trace.csv"));
  EXPECT_NE(FileBytes(a + "/bus.log"), FileBytes(c + "/bus.log"));
  EXPECT_EQ(Trace(a).size(), 5000U);
}

TEST(SilProcess, InprocAndUdpGiveIdenticalTraces) {
  if (!test::EnterPrivateNetworkNamespace()) {
    GTEST_SKIP() << "cannot create a private network namespace (needs CAP_SYS_ADMIN): "
                    "the UDP run would send multicast in the host namespace";
  }
  for (const char* arithmetic : {"float", "fixed"}) {
    const std::string inproc = test::OutDir(std::string("inproc_") + arithmetic);
    const std::string udp = test::OutDir(std::string("udp_") + arithmetic);
    ASSERT_EQ(RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--inproc",
                          "--arithmetic", arithmetic, "--out", inproc})
                  .code,
              0);
    const test::Result r =
        RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--bus",
                    "udp:239.74.163.2:43117", "--arithmetic", arithmetic, "--key-file",
                    inproc + "/keys.txt", "--out", udp});
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(FileBytes(inproc + "/trace.csv"), FileBytes(udp + "/trace.csv")) << arithmetic;
    EXPECT_EQ(FileBytes(inproc + "/bus.log"), FileBytes(udp + "/bus.log")) << arithmetic;
    // ... and both are the recorded behaviour (sil_digest_test pins every scenario in-process).
    EXPECT_EQ(
        test::FileDigest(udp + "/trace.csv"),
        test::ReadDigests(DCT_SIL_DIGEST_FILE)[test::DigestKey("launch_50_flat_one", arithmetic)])
        << arithmetic;
    const nlohmann::json m = Metrics(udp);
    EXPECT_EQ(m["run"]["lockstep"]["ticks"], 5000);
    EXPECT_EQ(m["tcu"]["lockstep"]["ticks"], 5000);
    EXPECT_EQ(m["sil"]["tcu_exit"], 0);
    EXPECT_EQ(m["tcu"]["board"]["arithmetic"], arithmetic);
  }
}

// The first time after `from_s` where pred(row) holds, or -1.
template <typename Pred>
double FirstTime(const std::vector<TraceRow>& rows, double from_s, Pred pred) {
  for (const TraceRow& r : rows) {
    if (r.time_s >= from_s - 1e-9 && pred(r)) return r.time_s;
  }
  return -1.0;
}

// The safe ramp (docs/controller.md, "Faults and reactions"): a frame fault holds the loaded
// clutches at half torque for SafeRampTime_s (the calibration's 34 ms) before the currents go
// to zero.
constexpr double kSafeRamp_s = 0.034;

void ExpectSafeStateAfter(const std::string& dir, double fault_s, double detect_budget_s,
                          int diagnostic) {
  const std::vector<TraceRow> rows = Trace(dir);
  ASSERT_FALSE(rows.empty());
  // Before the fault the launch was running (clutch 1 commanded).
  const double engaged =
      FirstTime(rows, 0.0, [](const TraceRow& r) { return r.solenoid1_current_A > 0.05; });
  ASSERT_GE(engaged, 0.0);
  ASSERT_LT(engaged, fault_s) << "the fault must hit a running launch";
  const double zero = FirstTime(rows, fault_s, [](const TraceRow& r) {
    return r.solenoid1_current_A == 0.0 && r.solenoid2_current_A == 0.0;
  });
  ASSERT_GE(zero, 0.0) << "currents never went to zero";
  EXPECT_LE(zero - fault_s, detect_budget_s + kSafeRamp_s + 2 * kTaskPeriod_s + 1e-9);
  const double reported = FirstTime(rows, fault_s, [](const TraceRow& r) {
    return r.tcu_fault == 1 && r.tcu_phase == kPhaseSafe;
  });
  ASSERT_GE(reported, 0.0) << "TCU_STATUS never reported the safe state";
  EXPECT_LE(reported - fault_s, detect_budget_s + kStatusPeriod_s + 2 * kTaskPeriod_s + 1e-9);
  // Latched: currents stay zero and the throttle request is idle to the end.
  for (const TraceRow& r : rows) {
    if (r.time_s < zero) continue;
    ASSERT_EQ(r.solenoid1_current_A, 0.0) << r.time_s;
    ASSERT_EQ(r.solenoid2_current_A, 0.0) << r.time_s;
    if (r.time_s > reported) {
      ASSERT_EQ(r.tcu_diagnostic, diagnostic) << r.time_s;
      ASSERT_TRUE(r.throttle_request_active == 0 || r.throttle_request == 0.0) << r.time_s;
    }
  }
  EXPECT_EQ(Metrics(dir)["launch"]["tcu_fault_seen"], true);
}

TEST(SilProcess, MissingFramePutsTheFirmwareInItsSafeState) {
  const std::string dir = test::OutDir("drop_fast");
  const test::Result r =
      RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_two"), "--inproc",
                  "--fault", "drop:PT_CLUTCH_FAST@1.0", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.output;
  // Last good PT_CLUTCH_FAST at 0.999 s; lost after its 10 ms timeout.
  ExpectSafeStateAfter(
      dir, 0.999, kFastTimeout_s + kTaskPeriod_s,
      can::FrameDiagnostic(can::kDiagnosticPtClutchFastBase, can::FrameFault::kTimeout));
  EXPECT_GT(Metrics(dir)["faults"]["dropped_frames"], 3000);
}

TEST(SilProcess, CorruptedCrcPutsTheFirmwareInItsSafeState) {
  const std::string dir = test::OutDir("corrupt_engine");
  const test::Result r =
      RunProgram({Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--inproc",
                  "--fault", "corrupt:ENGINE_STATUS@0.998", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.output;
  // ENGINE_STATUS goes out at ticks k with k % 10 == 8: the corrupted one is at 0.998 s and is
  // rejected in the same 1 ms run (MAC valid, E2E CRC wrong).
  ExpectSafeStateAfter(
      dir, 0.998, 0.0,
      can::FrameDiagnostic(can::kDiagnosticEngineStatusBase, can::FrameFault::kWrongCrc));
  EXPECT_EQ(Metrics(dir)["faults"]["corrupted_frames"], 1);
}

TEST(SilProcess, CorruptedCalibrationIsTheSafeStateFromTheStart) {
  const std::string dir = test::OutDir("bad_calibration");
  const test::Result r = RunProgram({Bin("dct-sil"), "--scenario", ShortScenario(), "--inproc",
                                     "--corrupt-calibration", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<TraceRow> rows = Trace(dir);
  for (const TraceRow& row : rows) ASSERT_EQ(row.solenoid1_current_A, 0.0);
  EXPECT_EQ(rows.back().tcu_diagnostic, static_cast<int>(can::Diagnostic::kCalibrationCrc));
  EXPECT_EQ(Metrics(dir)["tcu"]["calibration_ok"], false);
}

TEST(SilProcess, LostFramesAreResentAndChangeNothing) {
  const std::string clean = test::OutDir("lose_clean");
  const std::string lossy = test::OutDir("lose_lossy");
  ASSERT_EQ(
      RunProgram({Bin("dct-sil"), "--scenario", ShortScenario(), "--inproc", "--out", clean}).code,
      0);
  const test::Result r =
      RunProgram({Bin("dct-sil"), "--scenario", ShortScenario(), "--inproc", "--fault",
                  "lose:PT_CLUTCH_FAST@0.5", "--fault", "lose:VEHICLE_STATUS@0.7", "--fault",
                  "lose:SIL_SYNC@0.6", "--out", lossy});
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(FileBytes(clean + "/trace.csv"), FileBytes(lossy + "/trace.csv"));
  const nlohmann::json m = Metrics(lossy);
  EXPECT_EQ(m["run"]["lockstep"]["injected_losses"], 3);
  // A lost frame costs at least one resend, a lost SIL_SYNC two (docs/sil.md).
  EXPECT_GE(m["run"]["lockstep"]["resends"], 4);
}

TEST(SilProcess, RealTimeRunReportsPacing) {
  const std::string dir = test::OutDir("realtime");
  const test::Result r = RunProgram(
      {Bin("dct-sil"), "--scenario", ShortScenario(), "--inproc", "--realtime", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json m = Metrics(dir);
  EXPECT_EQ(m["run"]["mode"], "realtime");
  EXPECT_EQ(m["run"]["pacing"]["periods"], 1000);
  EXPECT_TRUE(m["run"]["pacing"]["wakeup_late_us"]["median"].is_number());
  EXPECT_TRUE(m["run"]["pacing"].contains("overruns"));
  EXPECT_TRUE(m["tcu"]["pacing"]["work_us"]["p99"].is_number());
  // Every 1 ms clutch task run sends TCU_SOLENOID_CMD and the in-process bus loses nothing, so
  // the plant received at least one frame per run (plus the 10 ms frames). How many runs there
  // were depends on the machine's load (a starved TCU skips periods, even into its safe state:
  // 695 of 1000 at load 16 here), so no count is asserted: no wall-clock bound.
  const auto clutch_runs = m["tcu"]["board"]["clutch_task_runs"].get<std::int64_t>();
  EXPECT_GT(clutch_runs, 0);
  EXPECT_GE(m["run"]["frames_received"].get<std::int64_t>(), clutch_runs);
  // Paced on CLOCK_MONOTONIC, 1000 periods cannot take less than 1 s of wall time; no upper
  // bound (a loaded machine is slower; bench_sil measures speed).
  EXPECT_GT(m["run"]["wall_time_s"], 0.9);
}

// ---------------------------------------------------------------------------------------
// Bad input: a message that names the problem and a non-zero exit, never a crash or a hang.
// ---------------------------------------------------------------------------------------

struct BadCase {
  std::vector<std::string> args;
  const char* message;
};

TEST(SilProcess, BadArgumentsAndFilesAreRejected) {
  const std::string out = test::OutDir("bad");
  const std::string bad_field = test::WriteScenario(
      "bad_field",
      "[scenario]\nname = \"bad_field\"\nduration_s = 1.0\nlaunch_mode = \"three\"\n"
      "[driver]\npedal = 0.5\n");
  const std::string bad_plant = test::WriteScenario(
      "bad_plant",
      "[scenario]\nname = \"bad_plant\"\nduration_s = 1.0\n[driver]\npedal = 0.5\n"
      "[plant.hydraulics]\nline_pressure_Pa = -1.0\n");
  const std::string bad_cal = test::WriteScenario(
      "bad_cal",
      "[scenario]\nname = \"bad_cal\"\nduration_s = 1.0\n[driver]\npedal = 0.5\n"
      "[tcu.overrides]\nNoSuchParam = 1.0\n");
  const BadCase cases[] = {
      {{Bin("dct-sil")}, "--scenario is required"},
      {{Bin("dct-sil"), "--scenario", "/nonexistent.toml"}, "no such file"},
      {{Bin("dct-sil"), "--scenario", bad_field, "--inproc", "--out", out},
       "scenario.launch_mode: 'three' is not one of"},
      {{Bin("dct-sil"), "--scenario", bad_plant, "--inproc", "--out", out}, "line_pressure_Pa"},
      {{Bin("dct-sil"), "--scenario", bad_cal, "--inproc", "--out", out},
       "tcu.overrides.NoSuchParam: not a calibration parameter"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault", "drop:0x999@1"},
       "is not a frame the plant sends"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault", "drop:SIL_SYNC@1"},
       "SIL_SYNC can only be lost once (lose:SIL_SYNC@T)"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault", "lose:SIL_ACK@1"},
       "is not a frame the plant sends"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault", "drop:FOO@1"},
       "'FOO' is not a catalogue message name or 0xID"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault",
        "drop:PT_CLUTCH_FAST@-1"},
       "is not a number of seconds >= 0"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--fault", "boom"},
       "expected KIND:ID@TIME_S"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--bus", "udp:1.2.3"}, "udp"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--arithmetic", "double"},
       "--arithmetic"},
      {{Bin("dct-sil"), "--scenario", Scenario("launch_50_flat_one"), "--out", "/proc/nope/out"},
       "cannot create output folder"},
      {{Bin("dct-tcu"), "--bus", "socketcan:nosuchcan0"}, "nosuchcan0"},
      {{Bin("dct-tcu"), "--calibration", "racing.bin"},
       "racing.bin: cannot read the calibration image"},
      {{Bin("dct-plant"), "--scenario", Scenario("launch_50_flat_one")}, "--out is required"},
      {{Bin("dct-plant"), "--scenario", bad_field, "--out", out}, "scenario.launch_mode"},
  };
  for (const BadCase& c : cases) {
    const test::Result r = RunProgram(c.args);
    std::string cmd;
    for (const std::string& a : c.args) cmd += a + " ";
    EXPECT_NE(r.code, 0) << cmd;
    EXPECT_LT(r.code, 128) << cmd << " crashed: " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << cmd << "\n" << r.output;
  }
}

TEST(SilProcess, EveryProgramHasHelp) {
  for (const char* program : {"dct-sil", "dct-plant", "dct-tcu"}) {
    const test::Result r = RunProgram({Bin(program), "--help"});
    EXPECT_EQ(r.code, 0) << program;
    EXPECT_NE(r.output.find("--bus"), std::string::npos) << program;
  }
}

TEST(SilProcess, PlantWithoutTcuTimesOutClearly) {
  const std::string dir = test::OutDir("no_tcu");
  const test::Result r = RunProgram({Bin("dct-plant"), "--scenario", ShortScenario(), "--bus",
                                     "inproc:lonely", "--out", dir, "--startup-timeout", "0.2",
                                     "--ack-timeout-ms", "20", "--key-file", test::TestKeyFile()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("no answer from a TCU"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace dct::sil
