#pragma once
// Waiting on a file descriptor with a microsecond timeout (ppoll), shared by the socket
// backends. Internal to dct_hal_host.

#include <poll.h>

#include <cerrno>
#include <chrono>
#include <ctime>

namespace dct::hal_host::detail {

enum class WaitResult { kReady, kTimeout, kError };

// Waits until fd is readable or `timeout` passes; EINTR restarts with the time left.
inline WaitResult WaitReadable(int fd, std::chrono::microseconds timeout, int& err) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (left.count() <= 0) return WaitResult::kTimeout;
    constexpr long kMicrosPerSecond = 1'000'000;
    constexpr long kNanosPerMicro = 1'000;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(left.count() / kMicrosPerSecond);
    ts.tv_nsec = static_cast<long>(left.count() % kMicrosPerSecond) * kNanosPerMicro;
    pollfd p{fd, POLLIN, 0};
    const int n = ppoll(&p, 1, &ts, nullptr);
    if (n > 0) return WaitResult::kReady;
    if (n == 0) return WaitResult::kTimeout;
    if (errno != EINTR) {
      err = errno;
      return WaitResult::kError;
    }
  }
}

// CLOCK_REALTIME now, microseconds since the epoch (fallback when the kernel gave none).
inline std::uint64_t RealtimeNow_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  constexpr std::uint64_t kMicrosPerSecond = 1'000'000;
  constexpr std::uint64_t kNanosPerMicro = 1'000;
  return static_cast<std::uint64_t>(ts.tv_sec) * kMicrosPerSecond +
         static_cast<std::uint64_t>(ts.tv_nsec) / kNanosPerMicro;
}

}  // namespace dct::hal_host::detail
