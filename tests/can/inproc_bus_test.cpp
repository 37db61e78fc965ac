// The in-process bus: every endpoint sees the others' frames in send order, never its own;
// bounded queues count overflow; acceptance filters; blocking receive across threads.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "dct/hal_host/address.hpp"
#include "dct/hal_host/inproc_bus.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

using std::chrono::microseconds;

hal::CanFrame Frame(std::uint32_t id, std::uint8_t first_byte = 0) {
  hal::CanFrame f{};
  f.id = id;
  f.dlc = 2;
  f.data[0] = first_byte;
  f.timestamp_us = 1000U + id;
  return f;
}

TEST(InprocBus, EachEndpointSeesTheOthersInOrderButNotItself) {
  auto bus = InprocBus::Create();
  auto a = bus->Connect("a");
  auto b = bus->Connect("b");
  auto c = bus->Connect("c");
  ASSERT_EQ(a->Send(Frame(0x100)), Status::kOk);
  ASSERT_EQ(b->Send(Frame(0x200)), Status::kOk);
  ASSERT_EQ(a->Send(Frame(0x101)), Status::kOk);
  hal::CanFrame f;
  std::vector<std::uint32_t> at_c;
  while (c->TryReceive(f) == Status::kOk) at_c.push_back(f.id);
  EXPECT_EQ(at_c, (std::vector<std::uint32_t>{0x100, 0x200, 0x101}));
  std::vector<std::uint32_t> at_a;
  while (a->TryReceive(f) == Status::kOk) at_a.push_back(f.id);
  EXPECT_EQ(at_a, (std::vector<std::uint32_t>{0x200}));
  ASSERT_EQ(b->TryReceive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_EQ(f.timestamp_us, 1000U + 0x100U);  // passed through unchanged
  EXPECT_EQ(a->stats().sent, 2U);
  EXPECT_EQ(c->stats().received, 3U);
  EXPECT_EQ(bus->frames_carried(), 3U);
  EXPECT_EQ(bus->endpoint_count(), 3U);
  c.reset();
  EXPECT_EQ(bus->endpoint_count(), 2U);
}

TEST(InprocBus, OverflowIsCountedAndLosesTheNewestFrames) {
  auto bus = InprocBus::Create();
  auto tx = bus->Connect("tx");
  auto rx = bus->Connect("rx", 4);
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_EQ(tx->Send(Frame(0x10, i)), Status::kOk);
  EXPECT_EQ(rx->stats().overflow, 6U);
  hal::CanFrame f;
  for (std::uint8_t i = 0; i < 4; ++i) {
    ASSERT_EQ(rx->TryReceive(f), Status::kOk);
    EXPECT_EQ(f.data[0], i);
  }
  EXPECT_EQ(rx->TryReceive(f), Status::kNotFound);
}

TEST(InprocBus, AcceptanceFilters) {
  auto bus = InprocBus::Create();
  auto tx = bus->Connect("tx");
  auto rx = bus->Connect("rx");
  const AcceptanceFilter filters[] = {{0x100, 0x7F0}, {0x6F0, 0x7FF}};  // 0x100..0x10F, 0x6F0
  ASSERT_EQ(rx->SetFilters(filters), Status::kOk);
  for (std::uint32_t id : {0x100U, 0x10FU, 0x110U, 0x6F0U, 0x6F8U, 0x0A0U}) {
    ASSERT_EQ(tx->Send(Frame(id)), Status::kOk);
  }
  hal::CanFrame f;
  std::vector<std::uint32_t> got;
  while (rx->TryReceive(f) == Status::kOk) got.push_back(f.id);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0x100, 0x10F, 0x6F0}));
  EXPECT_EQ(rx->stats().filtered, 3U);
  const AcceptanceFilter bad[] = {{0x800, 0x7FF}};
  EXPECT_EQ(rx->SetFilters(bad), Status::kInvalidArgument);
  EXPECT_NE(rx->last_error().find("11-bit"), std::string::npos) << rx->last_error();
  ASSERT_EQ(rx->SetFilters({}), Status::kOk);  // accept all again
  ASSERT_EQ(tx->Send(Frame(0x0A0)), Status::kOk);
  EXPECT_EQ(rx->TryReceive(f), Status::kOk);
}

TEST(InprocBus, RejectsMalformedFrames) {
  auto bus = InprocBus::Create();
  auto tx = bus->Connect("tx");
  auto rx = bus->Connect("rx");
  hal::CanFrame f = Frame(0x800);
  EXPECT_EQ(tx->Send(f), Status::kInvalidArgument);
  f = Frame(0x100);
  f.dlc = 9;
  EXPECT_EQ(tx->Send(f), Status::kInvalidArgument);
  EXPECT_NE(tx->last_error().find("dlc 9"), std::string::npos) << tx->last_error();
  EXPECT_EQ(tx->stats().sent, 0U);
  EXPECT_EQ(rx->TryReceive(f), Status::kNotFound);
}

TEST(InprocBus, BlockingReceiveTimesOutAndWakesAcrossThreads) {
  auto bus = InprocBus::Create();
  auto tx = bus->Connect("tx");
  auto rx = bus->Connect("rx");
  hal::CanFrame f;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx->Receive(f, microseconds{20'000}), Status::kNotFound);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds{19});
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds{5});
    (void)tx->Send(Frame(0x321));
  });
  EXPECT_EQ(rx->Receive(f, microseconds{5'000'000}), Status::kOk);
  EXPECT_EQ(f.id, 0x321U);
  sender.join();
}

TEST(InprocBus, NamedBusesAreSharedByNameAndIsolatedFromEachOther) {
  OpenedTransport p = OpenTransport("inproc:bench", "plant");
  OpenedTransport t = OpenTransport("inproc:bench", "tcu");
  OpenedTransport other = OpenTransport("inproc:other");
  ASSERT_TRUE(p.transport && t.transport && other.transport) << p.error << t.error;
  EXPECT_EQ(p.transport->name(), "inproc:bench/plant");
  ASSERT_EQ(p.transport->Send(Frame(0x100)), Status::kOk);
  hal::CanFrame f;
  EXPECT_EQ(t.transport->TryReceive(f), Status::kOk);
  EXPECT_EQ(other.transport->TryReceive(f), Status::kNotFound);
}

}  // namespace
}  // namespace dct::hal_host
