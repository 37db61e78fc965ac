// CAN transport costs (Google Benchmark; not a ctest test):
//   bench_can --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// UDP runs inside a private network namespace this process creates (nothing leaves it);
// the echo peer is a second UdpTransport on its own thread, blocking on its socket.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/hal_host/inproc_bus.hpp"
#include "dct/hal_host/udp_transport.hpp"
#include "dct/hal_host/udp_wire.hpp"
#include "support/netns.hpp"

namespace dct::hal_host {

using hal::Status;
namespace {

using std::chrono::microseconds;

hal::CanFrame SampleFrame() {
  hal::CanFrame f{};
  f.id = 0x100;
  f.dlc = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(i * 31);
  return f;
}

// One frame from one endpoint to another and read back: the in-process bus's per-frame cost.
void BM_InprocFrame(benchmark::State& state) {
  auto bus = InprocBus::Create();
  auto tx = bus->Connect("tx");
  auto rx = bus->Connect("rx");
  hal::CanFrame f = SampleFrame();
  hal::CanFrame got;
  for (auto _ : state) {
    (void)tx->Send(f);
    (void)rx->TryReceive(got);
    benchmark::DoNotOptimize(got);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_InprocFrame);

void BM_UdpEncode(benchmark::State& state) {
  const hal::CanFrame f = SampleFrame();
  for (auto _ : state) {
    EncodedDatagram d = EncodeDatagram(f, 1.0);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_UdpEncode);

void BM_UdpDecode(benchmark::State& state) {
  const EncodedDatagram d = EncodeDatagram(SampleFrame(), 1.0);
  for (auto _ : state) {
    DecodedDatagram r = DecodeDatagram({d.bytes, d.size});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_UdpDecode);

void BM_E2eProtectAndCheck(benchmark::State& state) {
  can::E2eSender sender;
  can::E2eReceiver receiver;
  hal::CanFrame f = SampleFrame();
  for (auto _ : state) {
    sender.Protect(can::kPtClutchFast, f);
    benchmark::DoNotOptimize(receiver.Check(can::kPtClutchFast, f));
  }
}
BENCHMARK(BM_E2eProtectAndCheck);

// Round trip: send one frame, the peer answers with one, receive it (blocking).
void BM_UdpPingPong(benchmark::State& state) {
  std::string why;
  if (!test::EnterPrivateNetworkNamespace(why)) {
    state.SkipWithError(("no private network namespace: " + why).c_str());
    return;
  }
  UdpOptions options;
  options.port = 43114;  // not python-can's default: a bench must not meet a real bus
  UdpTransport ping(options);
  UdpTransport pong(options);
  if (ping.open_status() != Status::kOk || pong.open_status() != Status::kOk) {
    state.SkipWithError((ping.last_error() + pong.last_error()).c_str());
    return;
  }
  const AcceptanceFilter only_requests[] = {{0x100, 0x7FF}};
  const AcceptanceFilter only_answers[] = {{0x200, 0x7FF}};
  (void)pong.SetFilters(only_requests);
  (void)ping.SetFilters(only_answers);
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    hal::CanFrame f;
    while (!stop.load(std::memory_order_relaxed)) {
      if (pong.Receive(f, microseconds{20'000}) != Status::kOk) continue;
      f.id = 0x200;
      (void)pong.Send(f);
    }
  });
  hal::CanFrame request = SampleFrame();
  hal::CanFrame answer;
  std::int64_t lost = 0;
  for (auto _ : state) {
    (void)ping.Send(request);
    if (ping.Receive(answer, microseconds{100'000}) != Status::kOk) ++lost;
  }
  stop = true;
  echo.join();
  state.counters["lost"] = static_cast<double>(lost);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_UdpPingPong)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace dct::hal_host

BENCHMARK_MAIN();
