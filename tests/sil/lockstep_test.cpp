// The lockstep protocol over the in-process bus: every tick is answered exactly once, in
// order; lost frames in either direction are detected and recovered by resending, counted,
// and the TCU never sees a tick twice; a missing TCU is a clear timeout, not a hang.
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "dct/can/bench_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/hal_host/inproc_bus.hpp"
#include "dct/sil/lockstep.hpp"
#include "dct/sil/tcu_runner.hpp"
#include "forwarding_transport.hpp"

namespace dct::sil {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

// A stand-in firmware: answers every tick with one TCU_STATUS frame carrying the tick and the
// number of frames it got; remembers every tick it was stepped at.
class EchoTcu final : public TcuStepper {
 public:
  void Step(std::uint64_t now_us, std::span<const hal::CanFrame> rx,
            std::vector<hal::CanFrame>& tx) override {
    stepped_us.push_back(now_us);
    hal::CanFrame f;
    f.id = can::kTcuStatus.id;
    f.dlc = can::kTcuStatus.dlc;
    f.data[2] = static_cast<std::uint8_t>(now_us / 1000);
    f.data[3] = static_cast<std::uint8_t>(rx.size());
    tx.push_back(f);
  }
  nlohmann::json Stats() const override { return {{"steps", stepped_us.size()}}; }
  std::vector<std::uint64_t> stepped_us;
};

// Drops the n-th frame with a given id that passes through Send (0-based), once.
class LossyTransport final : public test::ForwardingTransport {
 public:
  LossyTransport(hal_host::CanTransport& inner, std::uint32_t id, int nth)
      : ForwardingTransport(inner), id_(id), nth_(nth) {}
  hal::Status Send(const hal::CanFrame& f) override {
    if (f.id == id_ && seen_++ == nth_) return hal::Status::kOk;  // lost on the wire
    return inner_.Send(f);
  }

 private:
  std::uint32_t id_;
  int nth_;
  int seen_ = 0;
};

std::vector<hal::CanFrame> SensorFrames(std::uint64_t tick) {
  hal::CanFrame f;
  f.id = can::kPtClutchFast.id;
  f.dlc = can::kPtClutchFast.dlc;
  f.data[2] = static_cast<std::uint8_t>(tick);
  std::vector<hal::CanFrame> v{f};
  if (tick % 10 == 0) {
    hal::CanFrame e;
    e.id = can::kEngineStatus.id;
    e.dlc = can::kEngineStatus.dlc;
    v.push_back(e);
  }
  return v;
}

struct Harness {
  std::shared_ptr<hal_host::InprocBus> bus = hal_host::InprocBus::Create();
  std::unique_ptr<hal_host::InprocEndpoint> plant_end = bus->Connect("plant");
  std::unique_ptr<hal_host::InprocEndpoint> tcu_end = bus->Connect("tcu");
};

// Runs `ticks` ticks single-threaded (in-process pump) and checks every answer.
void RunInProcess(hal_host::CanTransport& tcu_bus, EchoTcu& tcu, LockstepPlantLink& link,
                  std::uint64_t ticks) {
  LockstepTcuLink tcu_link(tcu_bus);
  const LockstepPlantLink::Pump pump = [&] { ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu)); };
  std::vector<hal::CanFrame> answer;
  for (std::uint64_t t = 0; t < ticks; ++t) {
    const auto frames = SensorFrames(t);
    ASSERT_EQ(link.ExchangeTick(t, frames, answer, pump), LinkResult::kOk) << link.error();
    ASSERT_EQ(answer.size(), 1U) << "tick " << t;
    EXPECT_EQ(answer[0].data[2], static_cast<std::uint8_t>(t));
    EXPECT_EQ(answer[0].data[3], frames.size());
  }
  EXPECT_EQ(tcu_link.counters().ticks, ticks);
}

TEST(Lockstep, EveryTickSteppedOnceInOrder) {
  Harness h;
  EchoTcu tcu;
  LockstepPlantLink link(*h.plant_end, {});
  RunInProcess(*h.tcu_end, tcu, link, 70'000);  // wraps the 16-bit tick
  ASSERT_EQ(tcu.stepped_us.size(), 70'000U);
  for (std::size_t i = 0; i < tcu.stepped_us.size(); ++i) ASSERT_EQ(tcu.stepped_us[i], i * 1000);
  EXPECT_EQ(link.counters().resends, 0U);
}

TEST(Lockstep, LostSensorFrameIsResent) {
  Harness h;
  EchoTcu tcu;
  LockstepPlantLink link(*h.plant_end, {});
  link.LoseOnce(can::kEngineStatus.id, 20);
  RunInProcess(*h.tcu_end, tcu, link, 50);
  EXPECT_EQ(link.counters().injected_losses, 1U);
  EXPECT_EQ(link.counters().resends, 1U);
  EXPECT_EQ(tcu.stepped_us.size(), 50U);  // the incomplete tick was not stepped
}

TEST(Lockstep, LostSyncIsResent) {
  Harness h;
  EchoTcu tcu;
  LossyTransport lossy(*h.plant_end, can::bench::kSilSync.id, 7);
  LockstepPlantLink link(lossy, {});
  RunInProcess(*h.tcu_end, tcu, link, 30);
  // First resend: the TCU still holds the first copy of the frames, so its count does not
  // match and it discards the tick (never guesses); the second resend is stepped.
  EXPECT_EQ(link.counters().resends, 2U);
  EXPECT_EQ(tcu.stepped_us.size(), 30U);
}

TEST(Lockstep, LostAnswerIsResentByTheTcuWithoutSteppingAgain) {
  Harness h;
  EchoTcu tcu;
  LossyTransport lossy_tcu(*h.tcu_end, can::bench::kSilAck.id, 12);
  LockstepPlantLink link(*h.plant_end, {});
  LockstepTcuLink tcu_link(lossy_tcu);
  const LockstepPlantLink::Pump pump = [&] { ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu)); };
  std::vector<hal::CanFrame> answer;
  for (std::uint64_t t = 0; t < 30; ++t) {
    ASSERT_EQ(link.ExchangeTick(t, SensorFrames(t), answer, pump), LinkResult::kOk);
    ASSERT_EQ(answer.size(), 1U);
    EXPECT_EQ(answer[0].data[2], static_cast<std::uint8_t>(t));
  }
  EXPECT_EQ(tcu.stepped_us.size(), 30U);
  EXPECT_EQ(tcu_link.counters().duplicate_ticks, 1U);
  EXPECT_EQ(link.counters().resends, 1U);
}

TEST(Lockstep, TwoThreadsWithLossesRecoverByTimeout) {
  Harness h;
  EchoTcu tcu;
  std::atomic<bool> stop{false};
  LossyTransport lossy_tcu(*h.tcu_end, can::bench::kSilAck.id, 100);
  std::thread tcu_thread([&] {
    const TcuRunResult r = RunTcuLockstep(lossy_tcu, tcu, stop, milliseconds{0});
    EXPECT_TRUE(r.ok) << r.error;
  });
  LockstepOptions opt;
  opt.ack_timeout = microseconds{20'000};
  LossyTransport lossy_plant(*h.plant_end, can::kPtClutchFast.id, 300);
  LockstepPlantLink link(lossy_plant, opt);
  std::vector<hal::CanFrame> answer;
  for (std::uint64_t t = 0; t < 1000; ++t) {
    ASSERT_EQ(link.ExchangeTick(t, SensorFrames(t), answer), LinkResult::kOk) << link.error();
    ASSERT_EQ(answer.size(), 1U);
    ASSERT_EQ(answer[0].data[2], static_cast<std::uint8_t>(t));
  }
  stop = true;
  tcu_thread.join();
  EXPECT_EQ(tcu.stepped_us.size(), 1000U);
  EXPECT_GE(link.counters().resends, 2U);
}

static_assert(can::bench::kSilAck.signal_count >= 2,
              "SIL_ACK carries FramesInTick, which the test needs");

TEST(Lockstep, LostTcuFrameIsDetectedByTheAckCount) {
  Harness h;
  EchoTcu tcu;
  LossyTransport lossy_tcu(*h.tcu_end, can::kTcuStatus.id, 9);
  LockstepPlantLink link(*h.plant_end, {});
  LockstepTcuLink tcu_link(lossy_tcu);
  const LockstepPlantLink::Pump pump = [&] { ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu)); };
  std::vector<hal::CanFrame> answer;
  for (std::uint64_t t = 0; t < 20; ++t) {
    ASSERT_EQ(link.ExchangeTick(t, SensorFrames(t), answer, pump), LinkResult::kOk);
    ASSERT_EQ(answer.size(), 1U) << "tick " << t;
  }
  EXPECT_EQ(link.counters().count_mismatches, 1U);
  EXPECT_EQ(tcu.stepped_us.size(), 20U);
}

TEST(Lockstep, NoTcuIsAClearTimeout) {
  Harness h;
  LockstepOptions opt;
  opt.ack_timeout = microseconds{5'000};
  opt.startup_timeout = microseconds{50'000};
  LockstepPlantLink link(*h.plant_end, opt);
  std::vector<hal::CanFrame> answer;
  // A hang would be caught by ctest's TIMEOUT; no wall-clock bound here (a busy machine).
  EXPECT_EQ(link.ExchangeTick(0, SensorFrames(0), answer), LinkResult::kTimeout);
  EXPECT_NE(link.error().find("no answer from a TCU"), std::string::npos) << link.error();
}

// Frames no peer sent are named, not silently mixed in (docs/sil.md, "Frames that are not the
// peer's"). On a medium without sender addresses (CAN, inproc) a frame of an id this side
// sends itself is a second sender; a SIL_ACK of a tick not yet sent and an unknown id are
// named too. The run still completes, every tick stepped once.
TEST(Lockstep, FramesOfAnotherSenderAreCountedAndKeptForTheLog) {
  Harness h;
  auto intruder = h.bus->Connect("intruder");
  EchoTcu tcu;
  LockstepPlantLink link(*h.plant_end, {});
  LockstepTcuLink tcu_link(*h.tcu_end);
  const LockstepPlantLink::Pump pump = [&] { ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu)); };
  std::vector<hal::CanFrame> answer;
  std::size_t logged = 0;
  for (std::uint64_t t = 0; t < 20; ++t) {
    if (t == 5) {
      hal::CanFrame forged = SensorFrames(t).front();  // PT_CLUTCH_FAST, the plant's id
      ASSERT_EQ(intruder->Send(forged), hal::Status::kOk);
      ASSERT_EQ(intruder->Send(MakeAck(t + 1000, 0)), hal::Status::kOk);
      hal::CanFrame unknown;
      unknown.id = 0x555;
      unknown.dlc = 1;
      ASSERT_EQ(intruder->Send(unknown), hal::Status::kOk);
    }
    ASSERT_EQ(link.ExchangeTick(t, SensorFrames(t), answer, pump), LinkResult::kOk) << link.error();
    logged += link.intrusions().TakeTickFrames().size();
  }
  EXPECT_EQ(link.counters().second_senders, 1U);
  EXPECT_EQ(link.counters().out_of_sequence_acks, 1U);
  EXPECT_EQ(link.counters().foreign_frames, 1U);
  EXPECT_EQ(link.intrusions().total(), 3U);
  EXPECT_EQ(logged, 3U);
  ASSERT_FALSE(link.intrusions().first().empty());
  EXPECT_NE(DescribeIntrusion(link.intrusions().first().front()).find("0x100 PT_CLUTCH_FAST"),
            std::string::npos);
  // The TCU: SIL_ACK is its own id (second sender); the forged sensor frame cannot be told
  // from the plant's without sender addresses, so the tick's count did not match and the
  // plant resent it.
  EXPECT_EQ(tcu_link.counters().second_senders, 1U);
  EXPECT_EQ(tcu_link.counters().foreign_frames, 1U);
  EXPECT_EQ(tcu.stepped_us.size(), 20U);
}

// A TCU that stops answering is named as such, with the tick: the peer went silent.
// An in-process TCU that answers until Silence(): then it takes no part in the bus.
struct SilencedTcu {
  explicit SilencedTcu(LockstepOptions options = {})
      : link(*harness.plant_end, options), tcu_link(*harness.tcu_end) {}
  // Runs ticks 0 .. ticks-1 with the TCU answering, then silences it.
  void AnswerThenSilence(std::uint64_t ticks) {
    for (std::uint64_t t = 0; t < ticks; ++t) {
      ASSERT_EQ(link.ExchangeTick(t, SensorFrames(t), answer, pump), LinkResult::kOk);
    }
    alive = false;
  }
  Harness harness;
  EchoTcu tcu;
  LockstepPlantLink link;
  LockstepTcuLink tcu_link;
  bool alive = true;
  const LockstepPlantLink::Pump pump = [this] {
    if (alive) {
      ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu));
    }
  };
  std::vector<hal::CanFrame> answer;
};

TEST(Lockstep, ASilentTcuIsNamed) {
  SilencedTcu s;
  s.AnswerThenSilence(10);
  EXPECT_EQ(s.link.ExchangeTick(10, SensorFrames(10), s.answer, s.pump), LinkResult::kTimeout);
  EXPECT_NE(s.link.error().find("the TCU went silent at tick 10"), std::string::npos)
      << s.link.error();
  EXPECT_EQ(s.link.error().find("still running"), std::string::npos) << s.link.error();
}

// A TCU stopped in the middle of a tick (SIGSTOP after it sent some of its frames, before
// its SIL_ACK) answered none of the resends: it went silent, it is not stuck.
TEST(Lockstep, ATcuStoppedMidTickWentSilent) {
  LockstepOptions opt;
  opt.ack_timeout = microseconds{2'000};
  opt.max_resends = 3;
  SilencedTcu s(opt);
  s.AnswerThenSilence(5);
  hal::CanFrame part;  // one frame of the TCU's answer to tick 5, then nothing
  part.id = can::kTcuSolenoidCmd.id;
  part.dlc = can::kTcuSolenoidCmd.dlc;
  ASSERT_EQ(s.harness.tcu_end->Send(part), hal::Status::kOk);
  EXPECT_EQ(s.link.ExchangeTick(5, SensorFrames(5), s.answer, s.pump), LinkResult::kTimeout);
  EXPECT_NE(s.link.error().find("the TCU went silent at tick 5"), std::string::npos)
      << s.link.error();
}

// Loses every frame of one id once `on` is set.
class DropAll final : public test::ForwardingTransport {
 public:
  DropAll(hal_host::CanTransport& inner, std::uint32_t id) : ForwardingTransport(inner), id_(id) {}
  hal::Status Send(const hal::CanFrame& f) override {
    return on && f.id == id_ ? hal::Status::kOk : inner_.Send(f);
  }
  bool on = false;

 private:
  std::uint32_t id_;
};

// A tick that never completes although the TCU answers (here: its frame never arrives, so
// every SIL_ACK's count differs) is a stuck run, named with what went wrong, not a lost TCU.
TEST(Lockstep, ATickThatCannotCompleteSaysWhy) {
  Harness h;
  EchoTcu tcu;
  DropAll lossy_tcu(*h.tcu_end, can::kTcuStatus.id);
  LockstepOptions opt;
  opt.max_resends = 5;
  LockstepPlantLink link(*h.plant_end, opt);
  LockstepTcuLink tcu_link(lossy_tcu);
  const LockstepPlantLink::Pump pump = [&] { ASSERT_TRUE(ServiceTcuOnce(tcu_link, tcu)); };
  std::vector<hal::CanFrame> answer;
  ASSERT_EQ(link.ExchangeTick(0, SensorFrames(0), answer, pump), LinkResult::kOk);
  lossy_tcu.on = true;  // from tick 1 no answer matches, but the TCU's SIL_ACKs arrive
  EXPECT_EQ(link.ExchangeTick(1, SensorFrames(1), answer, pump), LinkResult::kStuck);
  EXPECT_NE(link.error().find("could not complete"), std::string::npos) << link.error();
  EXPECT_NE(link.error().find("although the TCU answered"), std::string::npos) << link.error();
}

}  // namespace
}  // namespace dct::sil
