#pragma once
// The UDP multicast bus, byte-compatible with python-can 4.1's `udp_multicast` interface
// (see docs/can-bus.md and udp_wire.hpp for the datagram format). IPv4 only.
//
// Host-local by default: multicast goes out on the loopback interface with TTL 0 and loops
// back to every socket on this host that joined the group on loopback. Own datagrams are
// recognised by their source port (one socket sends, another receives) and dropped.
// Junk datagrams (not python-can's map, extended/FD/RTR/error frames, bad lengths) are
// counted in stats().junk and skipped; they never end the receive loop.

#include <cstdint>
#include <string>

#include "dct/hal_host/transport.hpp"

namespace dct::hal_host {

struct UdpOptions {
  static constexpr const char* kDefaultGroup = "239.74.163.2";  // python-can DEFAULT_GROUP_IPv4
  static constexpr std::uint16_t kDefaultPort = 43113;          // python-can default port

  std::string group = kDefaultGroup;  // IPv4 multicast group, 224.0.0.0/4
  std::uint16_t port = kDefaultPort;
  int ttl = 0;                   // 0 = never leaves this host; python-can's own default is 1
  std::string interface = "lo";  // IP_MULTICAST_IF and the membership's interface
};

class UdpTransport final : public TransportBase {
 public:
  // Opens the two sockets; on failure status() says why and every call fails with it.
  explicit UdpTransport(UdpOptions options);
  ~UdpTransport() override;

  [[nodiscard]] hal::Status open_status() const { return open_status_; }
  [[nodiscard]] hal::Status Send(const hal::CanFrame& frame) override;
  [[nodiscard]] hal::Status Receive(hal::CanFrame& out, std::chrono::microseconds timeout) override;

  [[nodiscard]] const UdpOptions& options() const { return options_; }
  // The local port the sender socket is bound to (its datagrams' source port).
  [[nodiscard]] std::uint16_t send_port() const { return send_port_; }
  // File descriptor to poll for readability (the receive socket), -1 when not open.
  [[nodiscard]] int receive_fd() const { return recv_fd_; }
  [[nodiscard]] std::uint64_t last_source() const override { return last_source_; }

 private:
  hal::Status Open();
  // One datagram: kOk with a frame, kNotFound when nothing, or kUnavailable. `skipped` is set
  // when a datagram arrived but was not a frame for the caller (own, junk, filtered).
  hal::Status ReadOne(hal::CanFrame& out, bool& skipped);

  UdpOptions options_;
  hal::Status open_status_ = hal::Status::kFailedPrecondition;
  int send_fd_ = -1;
  int recv_fd_ = -1;
  std::uint16_t send_port_ = 0;
  std::uint64_t last_source_ = 0;
};

}  // namespace dct::hal_host
