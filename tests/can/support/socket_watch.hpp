#pragma once
// Readiness waits for tests that talk to another process over UDP multicast: instead of
// sleeping "long enough", a test polls what the kernel says about the peer's socket (group
// joined, receive queue empty) and the peer's scheduling state (asleep in select/recv).

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <functional>

namespace dct::test {

// Polls `ready` every 10 ms until it holds (true) or `timeout` passes (false).
bool WaitFor(const std::function<bool()>& ready, std::chrono::milliseconds timeout);

// A socket of this network namespace has joined multicast `group` (dotted quad).
bool GroupJoined(const char* group);

// The receive queues and kernel drop counts of the UDP sockets bound to `port` here.
struct UdpQueues {
  std::size_t sockets = 0, queued_bytes = 0, drops = 0;
};
UdpQueues QueuesOnPort(unsigned port);

// The process is asleep (blocked in select/recv: state S), not running.
bool Sleeping(pid_t pid);

// The peer `pid` has read everything queued on `port`: every socket's queue there is empty
// and the peer is asleep, twice in a row 10 ms apart. Only sockets the peer owns may be bound
// to `port` (close this process's own first: they hold their looped-back datagrams).
bool WaitUntilDrained(pid_t pid, unsigned port, std::chrono::milliseconds timeout);

}  // namespace dct::test
