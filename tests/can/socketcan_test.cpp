// SocketCAN (CAN_RAW) transport against a real kernel: runs where AF_CAN exists and the
// interface is up (the VM check: DCT_VCAN=vcan0 socketcan_test), and skips with the reason
// where it does not (this project's CI kernels have no CONFIG_CAN). Self-contained: needs no
// file, interpreter or second interface at run time.
#include <gtest/gtest.h>

#include <sys/time.h>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "dct/hal_host/address.hpp"
#include "dct/hal_host/socketcan_transport.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

using std::chrono::microseconds;

std::string Interface() {
  const char* env = std::getenv("DCT_VCAN");
  return env != nullptr && env[0] != '\0' ? env : "vcan0";
}

// Why SocketCAN cannot be tested here, or "" when it can.
std::string Unavailable() {
  if (!SocketCanAvailable()) {
    return "this kernel has no AF_CAN (socket(PF_CAN, SOCK_RAW, CAN_RAW) fails: EAFNOSUPPORT); "
           "run in the VM check (tests/vm) or on a kernel with can, can-raw and vcan";
  }
  if (!SocketCanInterfaceExists(Interface())) {
    return "interface '" + Interface() + "' does not exist (ip link add dev " + Interface() +
           " type vcan && ip link set up " + Interface() + "; or set DCT_VCAN)";
  }
  return "";
}

#define SKIP_WITHOUT_SOCKETCAN()                            \
  do {                                                      \
    const std::string why = Unavailable();                  \
    if (!why.empty()) GTEST_SKIP() << "SocketCAN: " << why; \
  } while (0)

std::uint64_t WallNow_us() {
  timeval tv{};
  gettimeofday(&tv, nullptr);
  return static_cast<std::uint64_t>(tv.tv_sec) * 1'000'000U +
         static_cast<std::uint64_t>(tv.tv_usec);
}

hal::CanFrame Frame(std::uint32_t id, std::vector<std::uint8_t> data) {
  hal::CanFrame f{};
  f.id = id;
  for (std::uint8_t b : data) f.data[f.dlc++] = b;
  return f;
}

// Reads until nothing arrives for `quiet`.
std::vector<hal::CanFrame> Drain(CanTransport& t, microseconds quiet = microseconds{100'000}) {
  std::vector<hal::CanFrame> got;
  hal::CanFrame f;
  while (t.Receive(f, quiet) == Status::kOk) got.push_back(f);
  return got;
}

// Runs everywhere: without AF_CAN the error says so; with it, a missing interface is named.
TEST(SocketCan, OpenErrorsAreClear) {
  SocketCanTransport t("dctnosuch9");
  if (!SocketCanAvailable()) {
    EXPECT_EQ(t.open_status(), Status::kUnavailable);
    EXPECT_NE(t.last_error().find("no SocketCAN"), std::string::npos) << t.last_error();
    EXPECT_NE(t.last_error().find("Address family not supported"), std::string::npos)
        << t.last_error();
  } else {
    EXPECT_EQ(t.open_status(), Status::kNotFound);
    EXPECT_NE(t.last_error().find("'dctnosuch9' does not exist"), std::string::npos)
        << t.last_error();
  }
  hal::CanFrame f = Frame(0x100, {1});
  EXPECT_NE(t.Send(f), Status::kOk);
  EXPECT_NE(t.Receive(f, microseconds{0}), Status::kOk);
  const OpenedTransport opened = OpenTransport("socketcan:dctnosuch9");
  EXPECT_EQ(opened.transport, nullptr);
  EXPECT_EQ(opened.status, t.open_status());
}

TEST(SocketCan, NotACanInterface) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport t("lo");
  EXPECT_EQ(t.open_status(), Status::kNotFound);
  EXPECT_NE(t.last_error().find("not a CAN interface"), std::string::npos) << t.last_error();
}

TEST(SocketCan, SendAndReceiveBetweenTwoSockets) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport a(Interface());
  SocketCanTransport b(Interface());
  ASSERT_EQ(a.open_status(), Status::kOk) << a.last_error();
  ASSERT_EQ(b.open_status(), Status::kOk) << b.last_error();
  (void)Drain(b, microseconds{20'000});
  std::vector<hal::CanFrame> sent;
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    std::vector<std::uint8_t> data;
    for (std::uint8_t i = 0; i < dlc; ++i) data.push_back(static_cast<std::uint8_t>(0xA0 + i));
    sent.push_back(Frame(0x7F0U + dlc - (dlc == 8 ? 1U : 0U), data));
  }
  for (const hal::CanFrame& f : sent) ASSERT_EQ(a.Send(f), Status::kOk) << a.last_error();
  const std::vector<hal::CanFrame> got = Drain(b);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].id, sent[i].id);
    ASSERT_EQ(got[i].dlc, sent[i].dlc);
    for (std::uint8_t k = 0; k < sent[i].dlc; ++k) EXPECT_EQ(got[i].data[k], sent[i].data[k]);
  }
  EXPECT_EQ(a.stats().sent, sent.size());
  EXPECT_EQ(b.stats().received, sent.size());
  // The sender does not receive its own frames.
  EXPECT_TRUE(Drain(a, microseconds{20'000}).empty());
}

TEST(SocketCan, NonBlockingPollAndTimeout) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport t(Interface());
  ASSERT_EQ(t.open_status(), Status::kOk) << t.last_error();
  (void)Drain(t, microseconds{20'000});
  hal::CanFrame f;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(t.TryReceive(f), Status::kNotFound);
  EXPECT_EQ(t.Receive(f, microseconds{30'000}), Status::kNotFound);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds{29});  // it waited; no upper bound (TCG in the VM)
}

TEST(SocketCan, KernelReceiveTimestamps) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport a(Interface());
  SocketCanTransport b(Interface());
  ASSERT_EQ(a.open_status(), Status::kOk) << a.last_error();
  ASSERT_EQ(b.open_status(), Status::kOk) << b.last_error();
  (void)Drain(b, microseconds{20'000});
  const std::uint64_t before = WallNow_us();
  ASSERT_EQ(a.Send(Frame(0x123, {1, 2, 3})), Status::kOk);
  hal::CanFrame f;
  ASSERT_EQ(b.Receive(f, microseconds{1'000'000}), Status::kOk);
  const std::uint64_t after = WallNow_us();
  // SO_TIMESTAMP: the kernel's wall-clock receive time, between send and our return.
  EXPECT_GE(f.timestamp_us + 1000U, before);  // 1 ms slack for clock granularity
  EXPECT_LE(f.timestamp_us, after + 1000U);
  // Taken at reception, not at read: a frame read 50 ms later keeps its earlier stamp.
  ASSERT_EQ(a.Send(Frame(0x124, {})), Status::kOk);
  const std::uint64_t sent_at = WallNow_us();
  while (WallNow_us() < sent_at + 50'000U) {
  }
  ASSERT_EQ(b.Receive(f, microseconds{1'000'000}), Status::kOk);
  EXPECT_EQ(f.id, 0x124U);
  EXPECT_LT(f.timestamp_us, sent_at + 25'000U);
}

TEST(SocketCan, KernelAcceptanceFilters) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport tx(Interface());
  SocketCanTransport rx(Interface());
  ASSERT_EQ(tx.open_status(), Status::kOk) << tx.last_error();
  ASSERT_EQ(rx.open_status(), Status::kOk) << rx.last_error();
  const AcceptanceFilter filters[] = {{0x100, 0x7F0}, {0x6F8, 0x7FF}};
  ASSERT_EQ(rx.SetFilters(filters), Status::kOk) << rx.last_error();
  (void)Drain(rx, microseconds{20'000});
  for (std::uint32_t id : {0x100U, 0x10FU, 0x110U, 0x6F0U, 0x6F8U, 0x0A0U}) {
    ASSERT_EQ(tx.Send(Frame(id, {0})), Status::kOk);
  }
  std::vector<std::uint32_t> ids;
  for (const hal::CanFrame& f : Drain(rx)) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x100, 0x10F, 0x6F8}));
  // Back to accept-all.
  ASSERT_EQ(rx.SetFilters({}), Status::kOk);
  ASSERT_EQ(tx.Send(Frame(0x0A0, {1})), Status::kOk);
  EXPECT_EQ(Drain(rx).size(), 1U);
  const AcceptanceFilter bad[] = {{0x1000, 0x7FF}};
  EXPECT_EQ(rx.SetFilters(bad), Status::kInvalidArgument);
}

TEST(SocketCan, RejectsMalformedFramesWithoutSending) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport tx(Interface());
  SocketCanTransport rx(Interface());
  ASSERT_EQ(tx.open_status(), Status::kOk) << tx.last_error();
  ASSERT_EQ(rx.open_status(), Status::kOk) << rx.last_error();
  (void)Drain(rx, microseconds{20'000});
  hal::CanFrame f = Frame(0x800, {1});
  EXPECT_EQ(tx.Send(f), Status::kInvalidArgument);
  f = Frame(0x100, {1});
  f.dlc = 9;
  EXPECT_EQ(tx.Send(f), Status::kInvalidArgument);
  EXPECT_TRUE(Drain(rx, microseconds{30'000}).empty());
}

TEST(SocketCan, DefaultAddressPrefersTheInterface) {
  SKIP_WITHOUT_SOCKETCAN();
  if (Interface() != "vcan0") GTEST_SKIP() << "the default resolver looks for vcan0 only";
  EXPECT_EQ(DefaultAddress(), "socketcan:vcan0");
  const OpenedTransport t = OpenTransport("default");
  ASSERT_NE(t.transport, nullptr) << t.error;
  EXPECT_EQ(t.transport->name(), "socketcan:vcan0");
}

TEST(SocketCan, BurstOf1000FramesArrivesInOrder) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanTransport tx(Interface());
  SocketCanTransport rx(Interface());
  ASSERT_EQ(tx.open_status(), Status::kOk) << tx.last_error();
  ASSERT_EQ(rx.open_status(), Status::kOk) << rx.last_error();
  (void)Drain(rx, microseconds{20'000});
  constexpr int kBurst = 1000;
  int received = 0;
  bool in_order = true;
  hal::CanFrame f;
  for (int i = 0; i < kBurst; ++i) {
    // Request/response pacing, as lockstep traffic is: one frame, then its reception.
    ASSERT_EQ(
        tx.Send(Frame(0x200, {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)})),
        Status::kOk)
        << tx.last_error();
    if (rx.Receive(f, microseconds{1'000'000}) != Status::kOk) break;
    in_order = in_order && (f.data[0] | (f.data[1] << 8)) == i;
    ++received;
  }
  EXPECT_EQ(received, kBurst);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(rx.stats().junk, 0U);
}

}  // namespace
}  // namespace dct::hal_host
