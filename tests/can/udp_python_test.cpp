// The UDP bus against a real python-can 4.1 peer (Debian's python3-can, /usr/bin/python3),
// inside a private network namespace this process creates (so nothing reaches a network):
// python-can receives our frames with the fields we sent, we receive python-can's, the raw
// datagrams are what python-can itself would send, junk datagrams are counted and skipped,
// and python-can's own logger records our frames.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dct/hal_host/candump_log.hpp"
#include "dct/hal_host/udp_transport.hpp"
#include "dct/hal_host/udp_wire.hpp"
#include "support/child_process.hpp"
#include "support/netns.hpp"
#include "support/socket_watch.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

using std::chrono::milliseconds;
using test::ChildProcess;

constexpr const char* kPython = "/usr/bin/python3";
constexpr milliseconds kPeerTimeout{15000};  // generous: ASan builds and a busy 2-core host

class UdpPythonTest : public testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!test::EnterPrivateNetworkNamespace(why)) GTEST_SKIP() << "no private netns: " << why;
    std::string out;
    if (test::RunProcess({kPython, "-c", "import can, msgpack; print(can.__version__)"}, out,
                         kPeerTimeout) != 0) {
      GTEST_SKIP() << "python-can not usable via " << kPython
                   << " (tools/install-deps sil): " << out;
    }
  }

  // Starts a python peer running `script` and waits for its "READY" line.
  void StartPeer(ChildProcess& peer, const std::string& script) {
    std::string why;
    ASSERT_TRUE(peer.Start({kPython, "-c", script}, why)) << why;
    std::string line;
    ASSERT_TRUE(peer.ReadLine(line, kPeerTimeout)) << "python peer never became ready";
    ASSERT_EQ(line, "READY") << line << peer.ReadAll(milliseconds{2000});
  }
};

hal::CanFrame TestFrame(int i) {
  hal::CanFrame f{};
  f.id = static_cast<std::uint32_t>((0x0A0 + 37 * i) & 0x7FF);
  f.dlc = static_cast<std::uint8_t>(i % 9);
  for (std::uint8_t b = 0; b < f.dlc; ++b) f.data[b] = static_cast<std::uint8_t>(i * 16 + b);
  f.timestamp_us = 1000U * static_cast<std::uint64_t>(i);
  return f;
}

std::string Hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char two[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(two, sizeof two, "%02x", p[i]);
    s += two;
  }
  return s;
}

// What python-can's Message says about a frame we sent, one line per frame.
std::string Describe(const hal::CanFrame& f) {
  std::ostringstream s;
  s << f.id << " False False False None " << int{f.dlc} << " " << Hex(f.data, f.dlc)
    << " False False False";
  return s.str();
}

constexpr int kFrames = 60;

TEST_F(UdpPythonTest, PythonCanReceivesOurFramesWithIdenticalFields) {
  ChildProcess peer;
  StartPeer(peer, R"(
import can
bus = can.Bus(interface="udp_multicast", channel="239.74.163.2", port=43113)
print("READY", flush=True)
n = 0
while n < 60:
    m = bus.recv(timeout=10)
    if m is None:
        break
    n += 1
    print(m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.is_error_frame, m.channel,
          m.dlc, m.data.hex(), m.is_fd, m.bitrate_switch, m.error_state_indicator, flush=True)
extra = bus.recv(timeout=0.3)  # a duplicate (loopback delivered twice) would show here
print("EXTRA" if extra is not None else "END", flush=True)
bus.shutdown()
)");
  UdpTransport udp{UdpOptions{}};
  ASSERT_EQ(udp.open_status(), Status::kOk) << udp.last_error();
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(udp.Send(TestFrame(i)), Status::kOk) << udp.last_error();
    std::this_thread::sleep_for(std::chrono::microseconds{200});  // python's receive pace
  }
  for (int i = 0; i < kFrames; ++i) {
    std::string line;
    ASSERT_TRUE(peer.ReadLine(line, kPeerTimeout)) << "python-can got only " << i << " frames";
    EXPECT_EQ(line, Describe(TestFrame(i)));
  }
  std::string last;
  ASSERT_TRUE(peer.ReadLine(last, kPeerTimeout));
  EXPECT_EQ(last, "END");
  EXPECT_EQ(peer.Wait(kPeerTimeout), 0);
  EXPECT_EQ(udp.stats().sent, static_cast<std::uint64_t>(kFrames));
}

TEST_F(UdpPythonTest, OurDatagramsAreByteIdenticalToPythonCansOwnPacking) {
  ChildProcess peer;
  StartPeer(peer, R"(
import socket, struct
from can.interfaces.udp_multicast.utils import pack_message, unpack_message
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(("", 43113))
s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
             socket.inet_aton("239.74.163.2") + struct.pack("@I", socket.INADDR_ANY))
s.settimeout(10)
print("READY", flush=True)
for _ in range(20):
    raw = s.recv(4096)
    m = unpack_message(raw, check=True)
    print(raw.hex(), pack_message(m).hex(), flush=True)
)");
  UdpTransport udp{UdpOptions{}};
  ASSERT_EQ(udp.open_status(), Status::kOk) << udp.last_error();
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(udp.Send(TestFrame(i)), Status::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds{200});
  }
  for (int i = 0; i < 20; ++i) {
    std::string line;
    ASSERT_TRUE(peer.ReadLine(line, kPeerTimeout)) << i;
    const std::size_t sp = line.find(' ');
    ASSERT_NE(sp, std::string::npos) << line;
    const std::string ours = line.substr(0, sp);
    EXPECT_EQ(ours, line.substr(sp + 1)) << "python-can re-packs our datagram differently";
    const hal::CanFrame f = TestFrame(i);
    const EncodedDatagram d = EncodeDatagram(f, static_cast<double>(f.timestamp_us) * 1e-6);
    EXPECT_EQ(ours, Hex(d.bytes, d.size));
  }
  EXPECT_EQ(peer.Wait(kPeerTimeout), 0);
}

TEST_F(UdpPythonTest, WeReceivePythonCansFramesAndSkipNonClassicOnes) {
  UdpTransport udp{UdpOptions{}};
  ASSERT_EQ(udp.open_status(), Status::kOk) << udp.last_error();
  ChildProcess peer;
  StartPeer(peer, R"(
import can, time
bus = can.Bus(interface="udp_multicast", channel="239.74.163.2", port=43113)
print("READY", flush=True)
for i in range(40):
    bus.send(can.Message(arbitration_id=(0x100 + i) & 0x7FF, is_extended_id=False,
                         data=bytes([i, 255 - i, 0x55][: i % 4])))
    if i % 10 == 0:  # frames this bus does not carry, between the good ones
        bus.send(can.Message(arbitration_id=0x1ABCDE, is_extended_id=True, data=b"\x01"))
        bus.send(can.Message(arbitration_id=0x123, is_extended_id=False, is_remote_frame=True, dlc=2))
        bus.send(can.Message(arbitration_id=0x124, is_extended_id=False, is_fd=True, data=bytes(20)))
        bus.send(can.Message(arbitration_id=0x125, is_extended_id=False, is_error_frame=True))
    time.sleep(0.0005)
bus.send(can.Message(arbitration_id=0x7FF, is_extended_id=False, data=b"END"))
print("SENT", flush=True)
time.sleep(0.2)
bus.shutdown()
)");
  std::vector<hal::CanFrame> got;
  hal::CanFrame f;
  while (udp.Receive(f, std::chrono::microseconds{5'000'000}) == Status::kOk) {
    got.push_back(f);
    if (f.id == 0x7FF) break;
  }
  ASSERT_EQ(got.size(), 41U) << "junk " << udp.stats().junk;
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_EQ(got[i].id, 0x100U + i);
    ASSERT_EQ(got[i].dlc, i % 4);
    if (i % 4 >= 1) {
      EXPECT_EQ(got[i].data[0], i);
    }
    if (i % 4 >= 2) {
      EXPECT_EQ(got[i].data[1], 255 - i);
    }
    EXPECT_GT(got[i].timestamp_us, 1'600'000'000'000'000ULL);  // kernel wall-clock stamp
  }
  EXPECT_EQ(udp.stats().junk, 16U);  // 4 kinds x 4 rounds
  EXPECT_EQ(udp.stats().received, 41U);
  EXPECT_EQ(peer.Wait(kPeerTimeout), 0) << peer.ReadAll(milliseconds{1000});
}

// CAN FD frames of the lengths this project carries arrive as FD frames, both ways.
TEST_F(UdpPythonTest, CanFdFramesBothWays) {
  UdpTransport udp{UdpOptions{}};
  ASSERT_EQ(udp.open_status(), Status::kOk) << udp.last_error();
  ChildProcess peer;
  StartPeer(peer, R"(
import can, time
bus = can.Bus(interface="udp_multicast", channel="239.74.163.2", port=43113)
print("READY", flush=True)
bus.send(can.Message(arbitration_id=0x120, is_extended_id=False, is_fd=True,
                     bitrate_switch=True, data=bytes(range(0xA0, 0xAC))))
m, end = None, time.time() + 5.0
while m is None and time.time() < end:  # skip our own frame if the bus loops it back
    m = bus.recv(0.5)
    if m is not None and m.arbitration_id != 0x0A0:
        m = None
print("GOT", m is not None and m.is_fd, m is not None and m.bitrate_switch,
      m.arbitration_id if m else -1, m.data.hex() if m else "", flush=True)
bus.shutdown()
)");
  hal::CanFrame f;
  ASSERT_EQ(udp.Receive(f, std::chrono::microseconds{5'000'000}), Status::kOk);
  EXPECT_TRUE(f.fd);
  ASSERT_EQ(f.dlc, 12);
  EXPECT_EQ(f.data[0], 0xA0);
  EXPECT_EQ(f.data[11], 0xAB);
  hal::CanFrame out{};
  out.id = 0x0A0;
  out.fd = true;
  out.dlc = 16;
  for (std::uint8_t i = 0; i < 16; ++i) out.data[i] = static_cast<std::uint8_t>(0x10 + i);
  ASSERT_EQ(udp.Send(out), Status::kOk) << udp.last_error();
  std::string line;
  ASSERT_TRUE(peer.ReadLine(line, kPeerTimeout));
  EXPECT_EQ(line, "GOT True True 160 101112131415161718191a1b1c1d1e1f");
  EXPECT_EQ(peer.Wait(kPeerTimeout), 0);
}

TEST_F(UdpPythonTest, JunkDatagramsAreCountedAndSkipped) {
  UdpTransport udp{UdpOptions{}};
  ASSERT_EQ(udp.open_status(), Status::kOk) << udp.last_error();
  ChildProcess peer;
  StartPeer(peer, R"(
import socket, msgpack, can
from can.interfaces.udp_multicast.utils import pack_message
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
dst = ("239.74.163.2", 43113)
good = dict(timestamp=0.0, arbitration_id=0x321, is_extended_id=False, is_remote_frame=False,
            is_error_frame=False, channel=None, dlc=2, data=b"\x01\x02", is_fd=False,
            bitrate_switch=False, error_state_indicator=False)
def variant(**kw):
    d = dict(good); d.update(kw); return msgpack.packb(d, use_bin_type=True)
junk = [
    b"", b"\x00", b"hello, bus", bytes(range(256)),
    msgpack.packb([1, 2, 3]), msgpack.packb(42), msgpack.packb("str"),
    variant(unknown_key=1), variant(dlc=3), variant(arbitration_id=0x800),
    variant(arbitration_id=-1), variant(is_extended_id=True),
    variant(is_fd=True, dlc=20, data=b"\x00" * 20), variant(is_fd=True, dlc=9, data=b"\x00" * 9),
    variant(is_remote_frame=True), variant(is_error_frame=True), variant(data=b"\x00" * 9, dlc=9),
    variant(data="text"), variant(is_extended_id=1), variant(timestamp="noon"),
    pack_message(can.Message(arbitration_id=0x321, is_extended_id=False, data=b"12"))[:-5],
    msgpack.packb({1: 2}), variant() + b"\x00",
]
print("READY", flush=True)
for j in junk:
    s.sendto(j, dst)
s.sendto(variant(), dst)
print(len(junk), flush=True)
)");
  std::string count_line;
  ASSERT_TRUE(peer.ReadLine(count_line, kPeerTimeout));
  const std::uint64_t junk_sent = std::stoull(count_line);
  hal::CanFrame f;
  ASSERT_EQ(udp.Receive(f, std::chrono::microseconds{5'000'000}), Status::kOk)
      << "the good frame after the junk never arrived; junk counted " << udp.stats().junk;
  EXPECT_EQ(f.id, 0x321U);
  EXPECT_EQ(f.dlc, 2);
  EXPECT_EQ(f.data[1], 0x02);
  EXPECT_EQ(udp.stats().junk, junk_sent);
  EXPECT_EQ(udp.stats().received, 1U);
  EXPECT_EQ(udp.stats().errors, 0U);
  EXPECT_EQ(udp.TryReceive(f), Status::kNotFound);
  EXPECT_EQ(peer.Wait(kPeerTimeout), 0);
}

TEST_F(UdpPythonTest, TwoOfOurTransportsSeeEachOtherButNotThemselves) {
  UdpTransport a{UdpOptions{}};
  UdpTransport b{UdpOptions{}};
  ASSERT_EQ(a.open_status(), Status::kOk) << a.last_error();
  ASSERT_EQ(b.open_status(), Status::kOk) << b.last_error();
  const AcceptanceFilter only_0x1xx[] = {{0x100, 0x700}};
  ASSERT_EQ(b.SetFilters(only_0x1xx), Status::kOk);
  for (int i = 0; i < 10; ++i) {
    hal::CanFrame f = TestFrame(i);
    f.id = static_cast<std::uint32_t>(i % 2 == 0 ? 0x100 + i : 0x200 + i);
    ASSERT_EQ(a.Send(f), Status::kOk);
  }
  hal::CanFrame f;
  std::vector<std::uint32_t> ids;
  while (b.Receive(f, std::chrono::microseconds{300'000}) == Status::kOk) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x100, 0x102, 0x104, 0x106, 0x108}));
  EXPECT_EQ(b.stats().filtered, 5U);
  EXPECT_EQ(a.Receive(f, std::chrono::microseconds{100'000}), Status::kNotFound);
  EXPECT_EQ(a.stats().own, 10U);  // its own ten, looped back and dropped by source port
  EXPECT_EQ(a.stats().received, 0U);
}

TEST_F(UdpPythonTest, PythonCanLoggerRecordsOurFrames) {
  const std::string log =
      testing::TempDir() + "/dct_can_logger_" + std::to_string(getpid()) + ".log";
  std::remove(log.c_str());
  // Sends through its own socket, closed before the drain check: port 43113 then has only
  // the logger's socket.
  auto udp = std::make_unique<UdpTransport>(UdpOptions{});
  ASSERT_EQ(udp->open_status(), Status::kOk) << udp->last_error();
  ChildProcess logger;
  std::string why;
  ASSERT_TRUE(logger.Start(
      {kPython, "-m", "can.logger", "-i", "udp_multicast", "-c", "239.74.163.2", "-f", log}, why))
      << why;
  // can.logger prints its "Connected to ..." banner once the bus is open.
  std::string line;
  bool connected = false;
  while (!connected && logger.ReadLine(line, kPeerTimeout)) {
    connected = line.find("Connected to") != std::string::npos;
  }
  ASSERT_TRUE(connected) << "can.logger did not start: " << line;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(udp->Send(TestFrame(i)), Status::kOk);
    std::this_thread::sleep_for(std::chrono::microseconds{500});
  }
  udp.reset();
  // A datagram sent on loopback is queued for every member when Send returns; the logger has
  // logged them all once its queue is empty and it sleeps in recv (SIGINT drops what it has
  // not read yet).
  EXPECT_TRUE(test::WaitUntilDrained(logger.pid(), 43113, kPeerTimeout))
      << "can.logger did not read its queue";
  logger.Signal(SIGINT);
  EXPECT_EQ(logger.Wait(kPeerTimeout), 0) << logger.ReadAll(milliseconds{1000});
  const CandumpFile file = ReadCandumpFile(log);
  ASSERT_TRUE(file.ok) << file.error;
  ASSERT_EQ(file.records.size(), 20U);
  for (std::size_t i = 0; i < 20; ++i) {
    const hal::CanFrame want = TestFrame(static_cast<int>(i));
    const hal::CanFrame& got = file.records[i].frame;
    EXPECT_EQ(got.id, want.id);
    ASSERT_EQ(got.dlc, want.dlc);
    for (std::size_t b = 0; b < want.dlc; ++b) EXPECT_EQ(got.data[b], want.data[b]);
  }
  std::remove(log.c_str());
}

}  // namespace
}  // namespace dct::hal_host
