// The CAN controller's error handling and receive hand-over (docs/porting.md, "CAN
// controller"): ISO 11898-1 fault confinement, bus off and its recovery strategy, and the
// lock-free ISR-to-task queue under a real concurrent producer.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "dct/hal/can_bus_off_recovery.hpp"
#include "dct/hal/can_fault_confinement.hpp"
#include "dct/hal/spsc_frame_queue.hpp"

namespace dct::hal {
namespace {

TEST(CanFaultConfinement, TransmitErrorsGoPassiveAt128AndBusOffAt256) {
  CanFaultConfinement fc;
  for (int i = 0; i < 15; ++i) fc.OnTransmitError();  // 120
  EXPECT_EQ(fc.counters().transmit, 120);
  EXPECT_EQ(fc.state(), CanErrorState::kErrorActive);
  fc.OnTransmitError();  // 128
  EXPECT_EQ(fc.state(), CanErrorState::kErrorPassive);
  fc.OnTransmitSuccess();  // 127
  EXPECT_EQ(fc.state(), CanErrorState::kErrorActive);
  fc.OnTransmitError();                               // 135
  for (int i = 0; i < 15; ++i) fc.OnTransmitError();  // 255
  EXPECT_EQ(fc.counters().transmit, 255);
  EXPECT_EQ(fc.state(), CanErrorState::kErrorPassive);
  fc.OnTransmitError();
  EXPECT_EQ(fc.state(), CanErrorState::kBusOff);
  EXPECT_EQ(fc.counters().bus_off_count, 1U);
  // Bus off takes no part in the bus: nothing counts any more.
  fc.OnTransmitSuccess();
  fc.OnReceiveSuccess();
  EXPECT_EQ(fc.state(), CanErrorState::kBusOff);
}

TEST(CanFaultConfinement, ReceiveErrorsGoPassiveAndOneGoodFrameReturnsTo127) {
  CanFaultConfinement fc;
  for (int i = 0; i < 127; ++i) fc.OnReceiveError();
  EXPECT_EQ(fc.state(), CanErrorState::kErrorActive);
  fc.OnReceiveError();
  EXPECT_EQ(fc.counters().receive, 128);
  EXPECT_EQ(fc.state(), CanErrorState::kErrorPassive);
  for (int i = 0; i < 200; ++i) fc.OnReceiveError();
  EXPECT_EQ(fc.counters().receive, 255);  // saturates; receive errors never cause bus off
  EXPECT_EQ(fc.state(), CanErrorState::kErrorPassive);
  fc.OnReceiveSuccess();
  EXPECT_EQ(fc.counters().receive, 127);
  EXPECT_EQ(fc.state(), CanErrorState::kErrorActive);
}

TEST(CanFaultConfinement, BusOffRecoversOnlyWhenAskedAndAfter128RecessiveSequences) {
  CanFaultConfinement fc;
  for (int i = 0; i < 32; ++i) fc.OnTransmitError();
  ASSERT_EQ(fc.state(), CanErrorState::kBusOff);
  for (int i = 0; i < 500; ++i) fc.OnRecessiveSequence();  // not asked: stays off
  EXPECT_EQ(fc.state(), CanErrorState::kBusOff);
  fc.RequestRecovery();
  for (int i = 0; i < 127; ++i) fc.OnRecessiveSequence();
  EXPECT_EQ(fc.state(), CanErrorState::kBusOff);
  fc.OnRecessiveSequence();
  EXPECT_EQ(fc.state(), CanErrorState::kErrorActive);
  EXPECT_EQ(fc.counters().transmit, 0);
  EXPECT_EQ(fc.counters().receive, 0);
  EXPECT_EQ(fc.counters().bus_off_count, 1U);  // kept across the recovery
}

TEST(CanBusOffRecovery, FastThenSlowAndOncePerBusOff) {
  CanBusOffRecovery r;
  CanErrorCounters c;
  EXPECT_FALSE(r.Step(0, c));  // error active: nothing to do
  for (std::uint32_t n = 1; n <= kCanFastRecoveries + 2; ++n) {
    const std::uint64_t t0 = n * 10'000'000ULL;
    c.state = CanErrorState::kBusOff;
    c.bus_off_count = n;
    const std::uint64_t delay = CanBusOffRecovery::DelayFor(n);
    EXPECT_EQ(delay, n <= kCanFastRecoveries ? kCanFastRecoveryDelay_us : kCanSlowRecoveryDelay_us);
    EXPECT_FALSE(r.Step(t0, c)) << n;
    EXPECT_FALSE(r.Step(t0 + delay - 1, c)) << n;
    EXPECT_TRUE(r.Step(t0 + delay, c)) << n;
    EXPECT_FALSE(r.Step(t0 + delay + 1000, c)) << "asked once per bus off";
    c.state = CanErrorState::kErrorActive;  // the controller recovered
    EXPECT_FALSE(r.Step(t0 + delay + 2000, c));
  }
  EXPECT_EQ(r.requests(), kCanFastRecoveries + 2);
}

// Bus off and its reaction on a software controller (what the emulated boards and the memory
// double keep): a shorted bus makes every transmission fail, 32 errors of +8 reach TEC 256, the
// node is off the bus; the strategy asks for recovery 10 ms later, once; the node is back after
// 128 x 11 recessive bits, and the next bus offs are retried fast up to kCanFastRecoveries, then
// slowly.
TEST(CanBusOff, ShortedBusRecoveryThroughTheStrategy) {
  CanFaultConfinement node;
  CanBusOffRecovery strategy;
  std::uint64_t now_us = 0;
  for (std::uint32_t entry = 1; entry <= kCanFastRecoveries + 1; ++entry) {
    int attempts = 0;
    while (node.state() != CanErrorState::kBusOff) {
      node.OnTransmitError();
      ++attempts;
    }
    EXPECT_EQ(attempts, 32) << "from error active with TEC 0";
    EXPECT_EQ(node.counters().bus_off_count, entry);
    const std::uint64_t entered = now_us;
    std::uint64_t asked_at = 0;
    for (int run = 0; run < 1200 && asked_at == 0; ++run, now_us += 1000) {
      if (strategy.Step(now_us, node.counters())) {
        asked_at = now_us;
        node.RequestRecovery();
      }
    }
    EXPECT_EQ(asked_at - entered, CanBusOffRecovery::DelayFor(entry)) << entry;
    node.OnRecessiveSequence();  // the bus is idle after the short is gone
    EXPECT_EQ(node.state(), CanErrorState::kBusOff);
    for (std::uint16_t i = 1; i < kCanRecoverySequences; ++i) node.OnRecessiveSequence();
    EXPECT_EQ(node.state(), CanErrorState::kErrorActive);
    EXPECT_FALSE(strategy.Step(now_us, node.counters()));
  }
  EXPECT_EQ(strategy.requests(), kCanFastRecoveries + 1);
}

// One producer thread (the ISR), one consumer (the task), a queue of 8: every frame arrives once
// and in order, or is counted as an overflow.
TEST(SpscFrameQueue, ConcurrentProducerLosesNothingUncounted) {
  SpscFrameQueue<8> q;
  constexpr std::uint32_t kFrames = 200000;
  std::atomic<bool> done{false};
  std::uint32_t pushed = 0;
  std::thread isr([&] {
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      CanFrame f;
      f.id = i & 0x7FFU;
      f.dlc = 8;
      f.timestamp_us = i;
      if (IsOk(q.Push(f))) ++pushed;
    }
    done.store(true, std::memory_order_release);
  });
  std::uint32_t popped = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  CanFrame out;
  for (;;) {
    if (IsOk(q.Pop(out))) {
      if (popped > 0 && out.timestamp_us <= last) ordered = false;
      if (out.id != (out.timestamp_us & 0x7FFU)) ordered = false;
      last = out.timestamp_us;
      ++popped;
    } else if (done.load(std::memory_order_acquire) && q.size() == 0) {
      break;
    }
  }
  isr.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(popped, pushed);
  EXPECT_EQ(pushed + q.overflows(), kFrames);
}

TEST(SpscFrameQueue, FullRefusesTheNewestAndCounts) {
  SpscFrameQueue<4> q;
  CanFrame f;
  for (std::uint32_t i = 0; i < 4; ++i) {
    f.timestamp_us = i;
    ASSERT_EQ(q.Push(f), Status::kOk);
  }
  f.timestamp_us = 99;
  EXPECT_EQ(q.Push(f), Status::kResourceExhausted);
  EXPECT_EQ(q.overflows(), 1U);
  CanFrame out;
  ASSERT_EQ(q.Pop(out), Status::kOk);
  EXPECT_EQ(out.timestamp_us, 0U);
  EXPECT_EQ(q.size(), 3U);
}

}  // namespace
}  // namespace dct::hal
