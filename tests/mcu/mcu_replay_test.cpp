// The firmware itself on the emulated cores: a closed-loop launch (plant + bridge + firmware,
// one process, the bench's I/O recorder, sil/record) is recorded on the host in each arithmetic,
// then replayed on the target images, which compare every output with the recording:
//   float build on the Cortex-M4F (mps2-an386): bit-identical (both sides -ffp-contract=off)
//   fixed build on the Cortex-M3 (lm3s6965evb): bit-identical
//   the fixed build's image also on the M4 (mps2-an386), for its instruction counts
// and the instructions per Poll() step (QEMU TCG plugin) stay within the build's budget (float
// 4000, fixed 4600; issue 15's targets 2000 / 3000 are not reached: docs/porting.md), also with
// a scripted UDS session running during the launch (docs/diagnostics.md), and on a one-clutch
// launch that adapts: the kiss-point and friction fit at its lock-up and the write of the
// adapted NV record are in the measured steps (the two-clutch launch adapts nothing).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dct/replay/replay_board.hpp"
#include "dct/replay_host/record_file.hpp"
#include "dct/sil/record/record_launch.hpp"
#include "dct/tcu/adaptation_nv.hpp"
#include "dct/tcu/application.hpp"
#include "qemu_run.hpp"
#include "scratch_dir.hpp"

namespace dct::mcu_test {
namespace {

// Worst instructions per 1 ms step, by build. The rule (docs/porting.md, "Budgets in the
// build"): issue 15's target (2000 float, 3000 fixed) where the worst step meets it; where not,
// the worst step of the four replays at the commit that set the bound (float 3444, fixed 3978,
// both in the UDS session) plus at least 15 %, rounded up to 100, never above the previous
// 5000 (issue 6); re-checked with the adapting launch's two replays added (worst of six: float
// 3458, fixed 4067, still the UDS session): unchanged. The build fails above them
// (dct_mcu_instruction_budget).
constexpr std::uint64_t kFloatInstructionBudget = 4000;  // target 2000: not met
constexpr std::uint64_t kFixedInstructionBudget = 4600;  // target 3000: not met
constexpr std::uint64_t kFloatInstructionTarget = 2000;  // issue 15
constexpr std::uint64_t kFixedInstructionTarget = 3000;  // issue 15
constexpr const char* kScenario = DCT_MCU_SCENARIO;      // the standard 50 % two-clutch launch
// The 50 % one-clutch launch from blank adaptation: clutch 1 carries the launch alone, so its
// lock-up fits kiss point and friction and the TCU writes the adapted record.
constexpr const char* kAdaptingScenario = DCT_MCU_ADAPTING_SCENARIO;

constexpr std::uint64_t BudgetOf(replay::Arithmetic a) {
  return a == replay::Arithmetic::kFloat ? kFloatInstructionBudget : kFixedInstructionBudget;
}
constexpr std::uint64_t TargetOf(replay::Arithmetic a) {
  return a == replay::Arithmetic::kFloat ? kFloatInstructionTarget : kFixedInstructionTarget;
}

struct Stats {
  std::uint64_t min = 0, median = 0, max = 0;
  std::size_t steps = 0, over_budget = 0, over_target = 0;
  std::uint64_t budget = 0, target = 0;
};

// Window 0 is the empty marker pair; the others are one Poll() each, markers included.
Stats StepStats(const std::vector<std::uint64_t>& windows, replay::Arithmetic a) {
  Stats s;
  s.budget = BudgetOf(a);
  s.target = TargetOf(a);
  if (windows.size() < 2) return s;
  const std::uint64_t overhead = windows[0];
  std::vector<std::uint64_t> v;
  for (std::size_t i = 1; i < windows.size(); ++i) v.push_back(windows[i] - overhead);
  std::sort(v.begin(), v.end());
  s.steps = v.size();
  s.min = v.front();
  s.median = v[v.size() / 2];
  s.max = v.back();
  s.over_budget =
      static_cast<std::size_t>(v.end() - std::upper_bound(v.begin(), v.end(), s.budget));
  s.over_target =
      static_cast<std::size_t>(v.end() - std::upper_bound(v.begin(), v.end(), s.target));
  return s;
}

// A tester's UDS session in the middle of the launch (slip phase from about 0.45 s): the VIN
// (segmented), the extended session, all 40 DTCs (163 bytes, 23 CFs), five live DIDs in one
// segmented request and a segmented answer, an ECUReset refused while launching, a seed.
// Each flow control comes 2 ms after the TCU's first frame, as a fast tester's would.
std::vector<sil::TesterFrame> DiagnosticSession() {
  struct Scripted {
    std::uint64_t tick;
    std::uint32_t id;
    std::vector<std::uint8_t> bytes;
  };
  const std::vector<Scripted> script = {
      // Served in runs without the strategy, a SecOC MAC, the plausibility checks or the fault
      // memory record, frames taken in and sent in runs without the strategy or a MAC
      // (docs/diagnostics.md): a request at 500 (strategy) is answered at 506.
      {500, 0x7E1, {0x03, 0x22, 0xF1, 0x90}},
      {508, 0x7E1, {0x30, 0x00, 0x00}},
      {520, 0x7E1, {0x02, 0x10, 0x03}},
      {531, 0x7E1, {0x02, 0x19, 0x0A}},  // FF at 536, the 23 CFs until 585
      {538, 0x7E1, {0x30, 0x00, 0x00}},
      {590, 0x7E1, {0x10, 0x0B, 0x22, 0x01, 0x00, 0x01, 0x01, 0x01}},
      {591, 0x7E1, {0x21, 0x04, 0x01, 0x05, 0x01, 0x06}},  // answered at 596
      {598, 0x7E1, {0x30, 0x00, 0x00}},
      {610, 0x7E1, {0x02, 0x11, 0x01}},
      {620, 0x7DF, {0x02, 0x3E, 0x80}},
      {631, 0x7E1, {0x02, 0x27, 0x01}},
  };
  std::vector<sil::TesterFrame> frames;
  for (const Scripted& s : script) {
    sil::TesterFrame f;
    f.tick = s.tick;
    f.frame.id = s.id;
    f.frame.dlc = 8;
    for (std::size_t i = 0; i < 8; ++i) f.frame.data[i] = i < s.bytes.size() ? s.bytes[i] : 0xCC;
    frames.push_back(f);
  }
  return frames;
}

class McuReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (auto a : {replay::Arithmetic::kFloat, replay::Arithmetic::kFixed}) {
      sil::RecordOptions o;
      o.scenario_path = kScenario;
      o.arithmetic = a;
      o.out_path = RecordPath(a);
      const sil::RecordResult r = sil::RecordLaunch(o);
      (a == replay::Arithmetic::kFloat ? float_error_ : fixed_error_) = r.ok ? "" : r.error;
      o.out_path = RecordPath(a, true);
      o.tester = DiagnosticSession();
      const sil::RecordResult d = sil::RecordLaunch(o);
      (a == replay::Arithmetic::kFloat ? float_diag_error_ : fixed_diag_error_) =
          d.ok ? "" : d.error;
      if (r.ok) {
        std::printf("recorded %s: %u steps, clutch 1 locked at %.3f s, final phase %u\n",
                    o.out_path.c_str(), r.steps, r.clutch1_lock_time_s, r.final_phase);
      }
      sil::RecordOptions adapting;
      adapting.scenario_path = kAdaptingScenario;
      adapting.arithmetic = a;
      adapting.out_path = AdaptingRecordPath(a);
      const sil::RecordResult ad = sil::RecordLaunch(adapting);
      (a == replay::Arithmetic::kFloat ? float_adapt_error_ : fixed_adapt_error_) =
          ad.ok ? "" : ad.error;
    }
  }

  static std::string Scratch(const std::string& name) { return ScratchPath(name); }
  static std::string RecordPath(replay::Arithmetic a, bool diagnostics = false) {
    return Scratch(std::string("launch_") + replay::ArithmeticName(a) +
                   (diagnostics ? "_uds" : "") + ".rec");
  }

  static std::string AdaptingRecordPath(replay::Arithmetic a) {
    return Scratch(std::string("launch_") + replay::ArithmeticName(a) + "_adapting.rec");
  }

  // Replays `record` on `machine`; checks bit-exactness and returns per-step instructions.
  static Stats ReplayBitExact(const std::string& machine, const std::string& elf,
                              replay::Arithmetic a, const char* label, bool diagnostics = false,
                              bool adapting = false) {
    Stats stats;
    const bool is_float = a == replay::Arithmetic::kFloat;
    const std::string& error = adapting      ? (is_float ? float_adapt_error_ : fixed_adapt_error_)
                               : diagnostics ? (is_float ? float_diag_error_ : fixed_diag_error_)
                                             : (is_float ? float_error_ : fixed_error_);
    EXPECT_TRUE(error.empty()) << "recording failed: " << error;
    if (!error.empty()) return stats;
    replay::Record record;
    std::string read_error;
    const std::string path = adapting ? AdaptingRecordPath(a) : RecordPath(a, diagnostics);
    EXPECT_TRUE(replay::ReadRecordFile(path, record, read_error)) << read_error;
    // The adapting launch really adapted: its lock-up moved an estimate, so the TCU wrote the
    // adaptation record, once; the standard launch writes none.
    std::size_t record_writes = 0;
    for (const replay::Step& step : record.steps) {
      for (std::size_t i = 0; i < step.output_count; ++i) {
        const replay::Output& o = step.outputs[i];
        if (o.tag == replay::Tag::kNvWrite && o.value == tcu::kAdaptationNvOffset &&
            o.length == tcu::kAdaptationBlockBytes) {
          ++record_writes;
        }
      }
    }
    EXPECT_EQ(record_writes, adapting ? 1U : 0U) << "writes of the adaptation record in " << path;
    if (diagnostics) {  // the record holds the TCU's answers: the session really ran
      std::size_t answers = 0;
      for (const replay::Step& step : record.steps) {
        for (std::size_t i = 0; i < step.output_count; ++i) {
          if (step.outputs[i].tag == replay::Tag::kSent && step.outputs[i].frame.id == 0x7E9) {
            ++answers;
          }
        }
      }
      // VIN 3, session 1, DTCs 24 (40 DTCs: a 163-byte report), our FC + 33-byte answer 6,
      // NRC 1, seed 1.
      EXPECT_EQ(answers, 36U) << "the scripted session's frames are in the record";
    }
    const std::string counts = Scratch(std::string("counts_") + label + ".txt");
    const CountedRun r = RunCounted({machine, elf, {path}, ""}, counts);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.run.exit_code, 0) << r.run.output;
    const std::string expect = "replay steps " + std::to_string(record.steps.size()) + " outputs ";
    EXPECT_NE(r.run.output.find(expect), std::string::npos) << r.run.output;
    EXPECT_NE(r.run.output.find("mismatches 0 init ok"), std::string::npos) << r.run.output;
    EXPECT_EQ(r.windows.size(), record.steps.size()) << "one window per Poll() plus the empty one";
    stats = StepStats(r.windows, a);
    std::printf(
        "mcu figure: %s: %zu steps, instructions per step min %llu median %llu max %llu "
        "(%zu steps over the budget %llu; issue 15 target %llu %s, %zu steps over it)\n",
        label, stats.steps, static_cast<unsigned long long>(stats.min),
        static_cast<unsigned long long>(stats.median), static_cast<unsigned long long>(stats.max),
        stats.over_budget, static_cast<unsigned long long>(stats.budget),
        static_cast<unsigned long long>(stats.target),
        stats.max <= stats.target ? "met" : "NOT met", stats.over_target);
    return stats;
  }

  static inline std::string float_error_ = "not recorded";
  static inline std::string fixed_error_ = "not recorded";
  static inline std::string float_diag_error_ = "not recorded";
  static inline std::string fixed_diag_error_ = "not recorded";
  static inline std::string float_adapt_error_ = "not recorded";
  static inline std::string fixed_adapt_error_ = "not recorded";
};

TEST_F(McuReplay, RecordingIsALaunchThatTheHostReplaysExactly) {
  ASSERT_TRUE(float_error_.empty()) << float_error_;
  replay::Record record;
  std::string error;
  ASSERT_TRUE(replay::ReadRecordFile(RecordPath(replay::Arithmetic::kFloat), record, error))
      << error;
  EXPECT_EQ(record.header.arithmetic, replay::Arithmetic::kFloat);
  EXPECT_GE(record.steps.size(), 1000U);
  // The same firmware on the host, through the replay Board: the determinism the target
  // comparison rests on.
  replay::ReplaySession session;
  session.LoadNv(record.nv.data(), record.nv.size());
  replay::ReplayBoard board(session);
  tcu::Application<replay::ReplayBoard, tcu::FloatArith> app(board);
  session.Begin(record.steps[0]);
  EXPECT_TRUE(hal::IsOk(app.Init()));
  session.End();
  for (std::size_t k = 1; k < record.steps.size(); ++k) {
    session.Begin(record.steps[k]);
    app.Poll();
    session.End();
  }
  EXPECT_EQ(session.mismatch_count(), 0U);
  EXPECT_GT(session.outputs_compared(), record.steps.size());
}

TEST_F(McuReplay, FloatBuildOnCortexM4fIsBitIdenticalAndWithinBudget) {
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s = ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFloat, "float-m4f");
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FixedBuildOnCortexM3IsBitIdentical) {
  const std::string elf = M3Image("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s = ReplayBitExact("lm3s6965evb", elf, replay::Arithmetic::kFixed, "fixed-m3");
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FixedBuildOnCortexM4IsBitIdenticalAndWithinBudget) {
  const std::string elf = M3Image("dct-replay");  // ARMv7-M code, runs on the M4 unchanged
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s = ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFixed, "fixed-m4");
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FloatBuildWithAUdsSessionOnCortexM4fIsBitIdenticalAndWithinBudget) {
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s =
      ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFloat, "float-m4f-uds", true);
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FixedBuildWithAUdsSessionOnCortexM4IsBitIdenticalAndWithinBudget) {
  const std::string elf = M3Image("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s =
      ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFixed, "fixed-m4-uds", true);
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FloatBuildOnAnAdaptingLaunchOnCortexM4fIsBitIdenticalAndWithinBudget) {
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s = ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFloat,
                                 "float-m4f-adapting", false, true);
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

TEST_F(McuReplay, FixedBuildOnAnAdaptingLaunchOnCortexM4IsBitIdenticalAndWithinBudget) {
  const std::string elf = M3Image("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const Stats s = ReplayBitExact("mps2-an386", elf, replay::Arithmetic::kFixed, "fixed-m4-adapting",
                                 false, true);
  EXPECT_GT(s.min, 0U);
  EXPECT_LE(s.max, s.budget);
}

// A user's workflow: a SIL run (dct-sil --inproc --record-io) recorded by the SIL's own TCU
// process, replayed on the Cortex-M4F without any other step.
TEST_F(McuReplay, SilRecordIoReplaysBitIdenticalOnCortexM4f) {
#if defined(DCT_MCU_SIL)
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const std::string out = Scratch("sil_out");
  const std::string rec = Scratch("sil_launch.rec");
  const std::string cmd = std::string(DCT_TIMEOUT) + " 120 " + DCT_MCU_SIL + " --scenario " +
                          kScenario + " --inproc --out " + out + " --record-io " + rec +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const QemuRun run = RunQemu({"mps2-an386", elf, {rec}, ""});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("mismatches 0 init ok arithmetic float"), std::string::npos)
      << run.output;
#else
  GTEST_SKIP() << "dct-sil is not part of this build";
#endif
}

TEST_F(McuReplay, TargetReportsAChangedOutputWithItsStep) {
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  ASSERT_TRUE(float_error_.empty()) << float_error_;
  replay::Record record;
  std::string error;
  ASSERT_TRUE(replay::ReadRecordFile(RecordPath(replay::Arithmetic::kFloat), record, error));
  constexpr std::size_t kStep = 700;  // an arbitrary step in the launch
  ASSERT_GT(record.steps.size(), kStep);
  replay::Step& step = record.steps[kStep];
  std::size_t changed = step.output_count;
  for (std::size_t i = 0; i < step.output_count; ++i) {
    if (step.outputs[i].tag == replay::Tag::kSolenoid) {
      step.outputs[i].value += 1;  // one microamp off
      changed = i;
      break;
    }
  }
  ASSERT_LT(changed, step.output_count) << "no solenoid command in step " << kStep;
  const std::string path = Scratch("changed.rec");
  ASSERT_TRUE(replay::WriteRecordFile(record, path, error)) << error;
  const QemuRun run = RunQemu({"mps2-an386", elf, {path}, ""});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("first at step " + std::to_string(kStep) + " output " +
                            std::to_string(changed) + ": different output"),
            std::string::npos)
      << run.output;
}

TEST_F(McuReplay, TargetRejectsARecordOfTheOtherArithmeticOrADamagedOne) {
  const std::string elf = M4fImage("dct-replay");
  const std::string missing = MissingForRun(elf);
  if (!missing.empty()) GTEST_SKIP() << missing;
  ASSERT_TRUE(fixed_error_.empty()) << fixed_error_;
  const QemuRun other = RunQemu({"mps2-an386", elf, {RecordPath(replay::Arithmetic::kFixed)}, ""});
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("other arithmetic"), std::string::npos) << other.output;

  const QemuRun absent = RunQemu({"mps2-an386", elf, {Scratch("none.rec")}, ""});
  EXPECT_EQ(absent.exit_code, 2) << absent.output;
  EXPECT_NE(absent.output.find("cannot open record"), std::string::npos) << absent.output;

  replay::Record record;
  std::string error;
  ASSERT_TRUE(replay::ReadRecordFile(RecordPath(replay::Arithmetic::kFloat), record, error));
  std::vector<std::uint8_t> bytes = replay::EncodeRecord(record);
  bytes[bytes.size() / 2] ^= 0x40U;  // one bit flipped in the middle of the run
  const std::string path = Scratch("damaged.rec");
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
    std::fclose(f);
  }
  const QemuRun damaged = RunQemu({"mps2-an386", elf, {path}, ""});
  EXPECT_NE(damaged.exit_code, 0) << damaged.output;
  EXPECT_TRUE(damaged.output.find("CRC-32 mismatch") != std::string::npos ||
              damaged.output.find("MISMATCH") != std::string::npos)
      << damaged.output;
}

}  // namespace
}  // namespace dct::mcu_test
