// The replay record on the host: recorder -> file -> reader round trip, the CRC-32 check
// value, rejection of damaged files, and ReplaySession catching every kind of difference.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "dct/replay/format.hpp"
#include "dct/replay/replay_board.hpp"
#include "dct/replay_host/record_file.hpp"
#include "dct/replay_host/recorder.hpp"

namespace dct::replay {
namespace {

hal::CanFrame Frame(std::uint32_t id, std::uint8_t seed, std::uint64_t t_us) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i);
  f.timestamp_us = t_us;
  return f;
}

// A fake firmware step: reads all frames, answers with one frame and two currents.
struct FakeFirmware {
  template <class Board>
  void Poll(Board& b, std::uint32_t bias) {
    hal::CanFrame in;
    std::uint32_t sum = 0;
    while (b.can.Receive(in) == hal::Status::kOk) sum += in.data[0];
    hal::CanFrame out = Frame(0x0A0, static_cast<std::uint8_t>(sum + bias), b.tick.NowUs());
    hal::IgnoreError(b.can.Send(out));
    hal::IgnoreError(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch1, sum * 1000U));
    hal::IgnoreError(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch2, 5U + bias));
    b.watchdog.Kick();
  }
};

// A trivially simple host Board to record against.
struct HostBoard {
  struct Can {
    std::vector<hal::CanFrame> rx;
    std::size_t next = 0;
    hal::Status Send(const hal::CanFrame&) { return hal::Status::kOk; }
    hal::Status Receive(hal::CanFrame& f) {
      if (next >= rx.size()) return hal::Status::kNotFound;
      f = rx[next++];
      return hal::Status::kOk;
    }
    hal::Status SetAcceptanceFilter(std::uint8_t, std::uint32_t, std::uint32_t) {
      return hal::Status::kOk;
    }
  } can;
  struct Tick {
    std::uint64_t now = 0;
    std::uint64_t NowUs() const { return now; }
  } tick;
  struct Sol {
    hal::Status SetCurrentCommand(hal::SolenoidChannel, std::uint32_t uA) {
      return uA > hal::kSolenoidCurrentMax_uA ? hal::Status::kOutOfRange : hal::Status::kOk;
    }
  } solenoids;
  struct Wd {
    void Kick() {}
    hal::ResetCause LastResetCause() const { return hal::ResetCause::kPowerOn; }
  } watchdog;
  struct Nv {
    std::size_t size() const { return 4; }
    hal::Status Read(std::size_t, std::uint8_t*, std::size_t) const { return hal::Status::kOk; }
    hal::Status Write(std::size_t, const std::uint8_t*, std::size_t) { return hal::Status::kOk; }
  } nv;
};

constexpr std::uint32_t kSteps = 50;

std::string RecordFake(const std::string& name) {
  HostBoard host;
  Recorder rec;
  RecordingBoard<HostBoard> board(host, rec);
  const std::uint8_t nv[4] = {1, 2, 3, 4};
  rec.Open(Arithmetic::kFixed, nv, sizeof(nv));
  FakeFirmware fw;
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    host.tick.now = 1000U * k;
    host.can.rx.push_back(Frame(0x100, static_cast<std::uint8_t>(k), host.tick.now));
    if (k % 10 == 0) host.can.rx.push_back(Frame(0x110, 7, host.tick.now));
    rec.BeginStep(host.tick.now);
    fw.Poll(board, 0);
    rec.EndStep();
  }
  const std::string path = ::testing::TempDir() + name;
  EXPECT_TRUE(rec.Close(path)) << rec.error();
  return path;
}

std::vector<std::uint8_t> Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ReplayFormat, Crc32CheckValue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(Crc32Of(check, sizeof(check)), 0xCBF43926U);
}

TEST(ReplayFormat, RoundTripKeepsEveryEvent) {
  Record r;
  std::string error;
  ASSERT_TRUE(ReadRecordFile(RecordFake("roundtrip.rec"), r, error)) << error;
  EXPECT_EQ(r.header.arithmetic, Arithmetic::kFixed);
  ASSERT_EQ(r.steps.size(), kSteps);
  ASSERT_EQ(r.nv.size(), 4U);
  EXPECT_EQ(r.nv[3], 4);
  EXPECT_EQ(r.steps[10].now_us, 10000U);
  EXPECT_EQ(r.steps[10].input_count, 2U);
  EXPECT_EQ(r.steps[11].input_count, 1U);
  ASSERT_EQ(r.steps[10].output_count, 4U);  // frame, two currents, kick
  EXPECT_EQ(r.steps[10].outputs[0].tag, Tag::kSent);
  EXPECT_EQ(r.steps[10].outputs[1].value, (10U + 7U) * 1000U);
  EXPECT_EQ(r.steps[10].outputs[3].tag, Tag::kWatchdogKick);
}

TEST(ReplayFormat, RejectsDamagedFiles) {
  const std::vector<std::uint8_t> good = Slurp(RecordFake("damaged.rec"));
  Record r;
  std::string error;
  ASSERT_TRUE(ParseRecord(good, r, error)) << error;

  std::vector<std::uint8_t> flipped = good;
  flipped[200] ^= 0x01U;
  EXPECT_FALSE(ParseRecord(flipped, r, error));
  EXPECT_NE(error.find("record"), std::string::npos) << error;

  std::vector<std::uint8_t> truncated(good.begin(), good.end() - 7);
  EXPECT_FALSE(ParseRecord(truncated, r, error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;

  std::vector<std::uint8_t> magic = good;
  magic[0] = 'X';
  EXPECT_FALSE(ParseRecord(magic, r, error));
  EXPECT_NE(error.find("magic"), std::string::npos) << error;

  std::vector<std::uint8_t> version = good;
  version[8] = 9;
  EXPECT_FALSE(ParseRecord(version, r, error));
  EXPECT_NE(error.find("version"), std::string::npos) << error;

  std::vector<std::uint8_t> huge = good;
  PutU32(&huge[16], 0xFFFFFFFFU);  // a header claiming 2^32 - 1 steps: refused, not allocated
  EXPECT_FALSE(ParseRecord(huge, r, error));
  EXPECT_NE(error.find("step count"), std::string::npos) << error;

  EXPECT_FALSE(ReadRecordFile(::testing::TempDir() + "does-not-exist.rec", r, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

// Replays the record through a ReplayBoard; `bias` changes the fake firmware's outputs.
std::uint32_t ReplayMismatches(const Record& r, std::uint32_t bias, Mismatch* first) {
  ReplaySession session;
  session.LoadNv(r.nv.data(), r.nv.size());
  ReplayBoard board(session);
  FakeFirmware fw;
  for (const Step& step : r.steps) {
    session.Begin(step);
    fw.Poll(board, bias);
    session.End();
  }
  if (first != nullptr) *first = session.first_mismatch();
  return session.mismatch_count();
}

TEST(ReplaySession, SameFirmwareReplaysWithoutMismatch) {
  Record r;
  std::string error;
  ASSERT_TRUE(ReadRecordFile(RecordFake("same.rec"), r, error)) << error;
  EXPECT_EQ(ReplayMismatches(r, 0, nullptr), 0U);
}

TEST(ReplaySession, ChangedOutputIsCaughtAtItsStepAndIndex) {
  Record r;
  std::string error;
  ASSERT_TRUE(ReadRecordFile(RecordFake("changed.rec"), r, error)) << error;
  Mismatch m;
  EXPECT_GT(ReplayMismatches(r, 1, &m), 0U);
  EXPECT_EQ(m.kind, MismatchKind::kDifferent);
  EXPECT_EQ(m.step_index, 0U);
  EXPECT_EQ(m.output_index, 0U);  // the frame, compared first
  EXPECT_EQ(m.expected.tag, Tag::kSent);
}

TEST(ReplaySession, MissingAndExtraOutputsAreCaught) {
  Record r;
  std::string error;
  ASSERT_TRUE(ReadRecordFile(RecordFake("extra.rec"), r, error)) << error;
  {
    ReplaySession session;
    ReplayBoard board(session);
    session.Begin(r.steps[0]);
    hal::CanFrame f;
    while (board.can.Receive(f) == hal::Status::kOk) {
    }
    session.End();  // nothing produced
    EXPECT_EQ(session.first_mismatch().kind, MismatchKind::kMissingOutput);
  }
  {
    ReplaySession session;
    ReplayBoard board(session);
    session.Begin(r.steps[0]);
    FakeFirmware fw;
    fw.Poll(board, 0);
    board.watchdog.Kick();  // one more than recorded
    session.End();
    EXPECT_EQ(session.first_mismatch().kind, MismatchKind::kExtraOutput);
  }
  {
    ReplaySession session;
    ReplayBoard board(session);
    session.Begin(r.steps[0]);  // never reads its frame
    session.End();
    EXPECT_EQ(session.mismatch_count(), 1U);
  }
}

// NV writes are compared by offset, length and the CRC-32 of their bytes, which the Board
// computes after the step (outside the measured window) from its NV image: two writes over the
// same bytes in one step are each compared with what they wrote, a changed byte is caught, and
// a write recorded as failed is not applied to the image and is compared by the caller's bytes.
TEST(ReplaySession, NvWritesAreComparedByTheirBytes) {
  const std::uint8_t first[4] = {1, 2, 3, 4};
  const std::uint8_t second[4] = {5, 6, 7, 8};
  Step step;
  step.output_count = 3;
  for (std::size_t i = 0; i < 3; ++i) {
    Output& o = step.outputs[i];
    o.tag = Tag::kNvWrite;
    o.value = i < 2 ? 16U : 32U;
    o.length = 4;
    o.crc = Crc32Of(i == 1 ? second : first, 4);
    o.status = i < 2 ? hal::Status::kOk : hal::Status::kUnavailable;
  }
  const std::uint8_t nv[64] = {};
  for (const std::size_t changed :
       {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    ReplaySession session;
    session.LoadNv(nv, sizeof nv);
    ReplayBoard board(session);
    session.Begin(step);
    std::uint8_t bytes[3][4] = {{1, 2, 3, 4}, {5, 6, 7, 8}, {1, 2, 3, 4}};
    if (changed < 3) bytes[changed][2] ^= 0x10U;
    EXPECT_EQ(board.nv.Write(16, bytes[0], 4), hal::Status::kOk);
    EXPECT_EQ(board.nv.Write(16, bytes[1], 4), hal::Status::kOk);
    EXPECT_EQ(board.nv.Write(32, bytes[2], 4), hal::Status::kUnavailable);
    session.End();
    EXPECT_EQ(session.mismatch_count(), changed < 3 ? 1U : 0U) << changed;
    if (changed < 3) {
      EXPECT_EQ(session.first_mismatch().kind, MismatchKind::kDifferent);
      EXPECT_EQ(session.first_mismatch().output_index, changed);
    }
    EXPECT_EQ(session.nv()[16], bytes[1][0]);  // the second write's bytes in the image
    EXPECT_EQ(session.nv()[32], 0U) << "a failed write is not applied";
  }
}

TEST(Recorder, RefusesStepsBeyondTheTargetCapacity) {
  HostBoard host;
  Recorder rec;
  RecordingBoard<HostBoard> board(host, rec);
  rec.Open(Arithmetic::kFloat, nullptr, 0);
  rec.BeginStep(0);
  for (std::size_t i = 0; i <= kMaxOutputsPerStep; ++i) board.watchdog.Kick();
  rec.EndStep();
  EXPECT_FALSE(rec.ok());
  EXPECT_NE(rec.error().find("per-step capacity"), std::string::npos) << rec.error();
  EXPECT_FALSE(rec.Close(::testing::TempDir() + "refused.rec"));
}

TEST(Recorder, RefusesTimeThatMovesInsideAStep) {
  HostBoard host;
  Recorder rec;
  RecordingBoard<HostBoard> board(host, rec);
  rec.Open(Arithmetic::kFloat, nullptr, 0);
  rec.BeginStep(0);
  host.tick.now = 5;
  (void)board.tick.NowUs();
  rec.EndStep();
  EXPECT_FALSE(rec.ok());
  EXPECT_NE(rec.error().find("NowUs() changed"), std::string::npos) << rec.error();
}

}  // namespace
}  // namespace dct::replay
