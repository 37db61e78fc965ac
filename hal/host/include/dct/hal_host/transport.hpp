#pragma once
// Host-side CAN transports: one interface, three backends, one address syntax.
//
// API summary (library dct_hal_host, namespace dct::hal_host)
//   CanTransport                 the interface every backend implements (this file)
//     Send(frame)                -> hal::Status::kOk, or an error; never blocks for long
//     Receive(frame, timeout)    -> kOk (frame filled), kNotFound (nothing within timeout;
//                                   timeout 0 = non-blocking poll), or an error
//   The status is hal::Status (dct/hal/status.hpp), the firmware's, one type on both sides of
//   the HAL; what each code means on the host (last_error() names the cause):
//     kInvalidArgument           Send: id > 0x7FF, dlc > 8, or an FD frame on socketcan;
//                                a bad option, filter or address
//     kNotFound                  Receive: no frame within the timeout (none pending, for a
//                                poll), as hal::CanController's "none is waiting"; Open: the
//                                named network interface does not exist or is not CAN
//     kUnavailable               the kernel lacks the protocol (AF_CAN: EAFNOSUPPORT), or a
//                                system call failed (errno text in last_error())
//     kFailedPrecondition        used before a successful open or after Close
//     TryReceive(frame)          -> Receive(frame, 0us)
//     SetFilters(filters)        -> acceptance filters (id/mask list; empty = accept all)
//     stats()                    -> counters: sent, received, filtered, junk, overflow, errors
//     last_error()               -> text of the last error (names the cause), "" if none
//     name()                     -> the address it was opened with, e.g. "udp:239.74.163.2:43113"
//   OpenTransport(address)       address.hpp: "socketcan:IFACE" | "udp" | "udp:GROUP:PORT"
//                                (+ ",ttl=N" ",iface=NAME") | "inproc:NAME" | "default"
//   DefaultAddress()             "socketcan:vcan0" when AF_CAN works and vcan0 exists, else "udp"
//   InprocBus / InprocEndpoint   inproc_bus.hpp: N endpoints, deterministic order, bounded queues
//   UdpTransport                 udp_transport.hpp: python-can 4.1 udp_multicast wire format
//   SocketCanTransport           socketcan_transport.hpp: Linux CAN_RAW
//   CandumpWriter / ParseCandumpLine / ReadCandumpFile   candump_log.hpp
//
// Common semantics, all backends:
//   - A transport never receives its own frames (as a CAN controller: no self reception).
//   - Only classic CAN frames with 11-bit ids reach the caller; anything else on the medium
//     (extended, FD, RTR, error frames, undecodable datagrams) is counted in stats().junk
//     and skipped.
//   - Receive timestamps (CanFrame::timestamp_us): socketcan and udp give the kernel receive
//     time (CLOCK_REALTIME, microseconds since the epoch); inproc passes the sender's
//     timestamp_us through unchanged (deterministic). Lockstep code must not depend on them.
//   - No exceptions escape; every failure is a hal::Status plus last_error() text.
//   - A transport object is used from one thread; InprocBus itself is thread-safe, so
//     endpoints of one bus may live on different threads.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal_host {

// Accepts a frame when (frame.id & mask) == (id & mask), as CAN_RAW_FILTER does.
struct AcceptanceFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

// True when filters is empty or any filter accepts id.
[[nodiscard]] bool Accepts(std::span<const AcceptanceFilter> filters, std::uint32_t id);

struct TransportStats {
  std::uint64_t sent = 0;      // frames handed to the medium
  std::uint64_t received = 0;  // frames returned by Receive
  std::uint64_t filtered = 0;  // valid frames rejected by the acceptance filters (user space)
  std::uint64_t own = 0;       // own frames seen and dropped (udp: echo by source port)
  std::uint64_t junk = 0;      // undecodable or non-classic frames skipped
  std::uint64_t overflow = 0;  // frames lost because a receive queue was full (inproc)
  std::uint64_t errors = 0;    // failed system calls / sends
};

class CanTransport {
 public:
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  virtual ~CanTransport() = default;

  [[nodiscard]] virtual hal::Status Send(const hal::CanFrame& frame) = 0;
  [[nodiscard]] virtual hal::Status Receive(hal::CanFrame& out,
                                            std::chrono::microseconds timeout) = 0;
  [[nodiscard]] hal::Status TryReceive(hal::CanFrame& out) {
    return Receive(out, std::chrono::microseconds{0});
  }
  [[nodiscard]] virtual hal::Status SetFilters(std::span<const AcceptanceFilter> filters) = 0;

  [[nodiscard]] virtual const TransportStats& stats() const = 0;
  [[nodiscard]] virtual const std::string& last_error() const = 0;
  [[nodiscard]] virtual const std::string& name() const = 0;

  // Who sent the frame Receive returned last, where the medium tells: udp the datagram's
  // source (IPv4 address << 16 | port); 0 when it cannot (CAN has no sender field, inproc).
  // Lets the lockstep bench tell a second sender of an id from its peer.
  [[nodiscard]] virtual std::uint64_t last_source() const { return 0; }
};

// "127.0.0.1:40312" for a last_source() value; "unknown" for 0.
[[nodiscard]] std::string DescribeSource(std::uint64_t source);

// Shared state and helpers for the backends (stats, error text, user-space filters).
class TransportBase : public CanTransport {
 public:
  explicit TransportBase(std::string name) : name_(std::move(name)) {}

  [[nodiscard]] hal::Status SetFilters(std::span<const AcceptanceFilter> filters) override;
  [[nodiscard]] const TransportStats& stats() const override { return stats_; }
  [[nodiscard]] const std::string& last_error() const override { return last_error_; }
  [[nodiscard]] const std::string& name() const override { return name_; }

 protected:
  // Records the error text and counts it; returns status for `return Fail(...)`.
  hal::Status Fail(hal::Status status, std::string message);
  // Records errno text: "<what>: <strerror(err)>".
  hal::Status FailErrno(hal::Status status, const std::string& what, int err);
  [[nodiscard]] bool PassesFilters(std::uint32_t id) const { return Accepts(filters_, id); }

  TransportStats stats_;
  std::vector<AcceptanceFilter> filters_;

 private:
  std::string name_;
  std::string last_error_;
};

// The frame checks every backend applies before sending.
[[nodiscard]] inline bool IsSendable(const hal::CanFrame& frame) {
  return hal::IsWellFormed(frame);
}

}  // namespace dct::hal_host
