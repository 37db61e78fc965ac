#pragma once
// Waiting on a file descriptor with a microsecond timeout (ppoll), and the receive loop built
// on it, shared by the socket backends. Internal to dct_hal_host.

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>

#include "dct/hal_host/transport.hpp"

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

// The kernel receive time (SO_TIMESTAMP control message) of a recvmsg() result, microseconds
// since the epoch; CLOCK_REALTIME now when the kernel gave none.
inline std::uint64_t KernelTimestamp_us(msghdr& msg) {
  constexpr std::uint64_t kMicrosPerSecond = 1'000'000;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      return static_cast<std::uint64_t>(tv.tv_sec) * kMicrosPerSecond +
             static_cast<std::uint64_t>(tv.tv_usec);
    }
  }
  return RealtimeNow_us();
}

// A flood of skipped input (own datagrams, junk, filtered frames) may hold a caller past its
// deadline by at most this many items.
inline constexpr int kMaxSkipsPastDeadline = 256;

// The socket backends' receive loop. read_one(skipped) reads one queued item without
// blocking: kOk with skipped == false is a frame for the caller, kOk with skipped == true was
// dropped, kNotFound means nothing is queued, anything else is an error and is returned. Waits
// on fd for more until the deadline. A ppoll failure returns kUnavailable with wait_errno set.
template <typename ReadOne>
hal::Status ReceiveUntilDeadline(int fd, std::chrono::microseconds timeout, ReadOne&& read_one,
                                 int& wait_errno) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + timeout;
  int skipped_count = 0;
  for (;;) {
    bool skipped = false;
    const hal::Status s = read_one(skipped);
    if (s == hal::Status::kOk && !skipped) return hal::Status::kOk;
    if (s == hal::Status::kOk) {  // the next may be queued already
      if (++skipped_count >= kMaxSkipsPastDeadline && Clock::now() >= deadline) {
        return hal::Status::kNotFound;
      }
      continue;
    }
    if (s != hal::Status::kNotFound) return s;
    const auto left =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (left.count() <= 0) return hal::Status::kNotFound;
    const WaitResult w = WaitReadable(fd, left, wait_errno);
    if (w == WaitResult::kTimeout) return hal::Status::kNotFound;
    if (w == WaitResult::kError) return hal::Status::kUnavailable;
  }
}

}  // namespace dct::hal_host::detail
