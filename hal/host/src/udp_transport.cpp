#include "dct/hal_host/udp_transport.hpp"

#include <arpa/inet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "dct/hal_host/udp_wire.hpp"
#include "fd_wait.hpp"

namespace dct::hal_host {

using hal::Status;

namespace {

// Asked for, not guaranteed: the kernel caps it at net.core.rmem_max. Bursts of a lockstep
// tick are a handful of frames; this covers the unpaced benchmark bursts too.
constexpr int kReceiveBufferBytes = 4 * 1024 * 1024;
constexpr double kMicrosToSeconds = 1e-6;

}  // namespace

UdpTransport::UdpTransport(UdpOptions options)
    : TransportBase("udp:" + options.group + ":" + std::to_string(options.port)),
      options_(std::move(options)) {
  open_status_ = Open();
  if (open_status_ != Status::kOk) {
    if (send_fd_ >= 0) close(send_fd_);
    if (recv_fd_ >= 0) close(recv_fd_);
    send_fd_ = recv_fd_ = -1;
  }
}

UdpTransport::~UdpTransport() {
  if (send_fd_ >= 0) close(send_fd_);
  if (recv_fd_ >= 0) close(recv_fd_);
}

Status UdpTransport::Open() {
  in_addr group{};
  if (inet_pton(AF_INET, options_.group.c_str(), &group) != 1) {
    return Fail(Status::kInvalidArgument, "'" + options_.group + "' is not an IPv4 address");
  }
  if (options_.ttl < 0 || options_.ttl > 255) {
    return Fail(Status::kInvalidArgument, "ttl " + std::to_string(options_.ttl) + " not in 0..255");
  }
  const unsigned ifindex = if_nametoindex(options_.interface.c_str());
  if (ifindex == 0) {
    return Fail(Status::kNotFound, "network interface '" + options_.interface + "' does not exist");
  }
  ip_mreqn mreq{};
  mreq.imr_multiaddr = group;
  mreq.imr_address.s_addr = htonl(INADDR_ANY);
  mreq.imr_ifindex = static_cast<int>(ifindex);
  const int on = 1;
  const int off = 0;

  // Receive socket: shares the port with every other bus member (python-can binds ""),
  // bound to the group so other groups on the port are not delivered.
  recv_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (recv_fd_ < 0) return FailErrno(Status::kUnavailable, "socket(AF_INET, SOCK_DGRAM)", errno);
  if (setsockopt(recv_fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) != 0 ||
      setsockopt(recv_fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0 ||
      setsockopt(recv_fd_, IPPROTO_IP, IP_MULTICAST_ALL, &off, sizeof off) != 0) {
    return FailErrno(Status::kUnavailable, "setsockopt on the receive socket", errno);
  }
  // Best effort: a smaller buffer still works, it only loses unpaced bursts sooner.
  (void)setsockopt(recv_fd_, SOL_SOCKET, SO_RCVBUF, &kReceiveBufferBytes,
                   sizeof kReceiveBufferBytes);
  sockaddr_in bind_addr{};
  bind_addr.sin_family = AF_INET;
  bind_addr.sin_port = htons(options_.port);
  bind_addr.sin_addr = group;
  if (bind(recv_fd_, reinterpret_cast<const sockaddr*>(&bind_addr), sizeof bind_addr) != 0) {
    return FailErrno(Status::kUnavailable,
                     "bind " + options_.group + ":" + std::to_string(options_.port), errno);
  }
  if (setsockopt(recv_fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
    const int err = errno;
    return FailErrno(Status::kUnavailable,
                     "joining " + options_.group + " on " + options_.interface +
                         (err == ENODEV ? " (no multicast route: ip route add 224.0.0.0/4 dev " +
                                              options_.interface + ")"
                                        : std::string()),
                     err);
  }

  // Send socket: its own ephemeral port identifies our datagrams when they loop back.
  send_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (send_fd_ < 0) return FailErrno(Status::kUnavailable, "socket(AF_INET, SOCK_DGRAM)", errno);
  const unsigned char ttl = static_cast<unsigned char>(options_.ttl);
  const unsigned char loop = 1;
  if (setsockopt(send_fd_, IPPROTO_IP, IP_MULTICAST_IF, &mreq, sizeof mreq) != 0 ||
      setsockopt(send_fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0 ||
      setsockopt(send_fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0) {
    return FailErrno(Status::kUnavailable, "setsockopt on the send socket", errno);
  }
  sockaddr_in any{};
  any.sin_family = AF_INET;
  any.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(send_fd_, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) {
    return FailErrno(Status::kUnavailable, "bind the send socket", errno);
  }
  sockaddr_in local{};
  socklen_t local_len = sizeof local;
  if (getsockname(send_fd_, reinterpret_cast<sockaddr*>(&local), &local_len) != 0) {
    return FailErrno(Status::kUnavailable, "getsockname", errno);
  }
  send_port_ = ntohs(local.sin_port);
  return Status::kOk;
}

Status UdpTransport::Send(const hal::CanFrame& frame) {
  if (send_fd_ < 0) return Fail(Status::kFailedPrecondition, "not open");
  if (!IsSendable(frame)) {
    return Fail(Status::kInvalidArgument,
                "frame id " + std::to_string(frame.id) + " dlc " + std::to_string(frame.dlc) +
                    " is not an 11-bit CAN frame (classic 0..8 bytes, FD 0..8, 12 or 16)");
  }
  const EncodedDatagram d =
      EncodeDatagram(frame, static_cast<double>(frame.timestamp_us) * kMicrosToSeconds);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(options_.port);
  inet_pton(AF_INET, options_.group.c_str(), &to.sin_addr);
  for (;;) {
    const ssize_t n =
        sendto(send_fd_, d.bytes, d.size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (n == static_cast<ssize_t>(d.size)) break;
    if (n < 0 && errno == EINTR) continue;
    return FailErrno(Status::kUnavailable, "sendto " + options_.group, n < 0 ? errno : EMSGSIZE);
  }
  ++stats_.sent;
  return Status::kOk;
}

Status UdpTransport::ReadOne(hal::CanFrame& out, bool& skipped) {
  skipped = false;
  std::uint8_t buffer[kMaxReceivedDatagram];
  sockaddr_in from{};
  iovec iov{buffer, sizeof buffer};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  msg.msg_name = &from;
  msg.msg_namelen = sizeof from;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(recv_fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Status::kNotFound;
    return FailErrno(Status::kUnavailable, "recvmsg", errno);
  }
  skipped = true;
  if (ntohs(from.sin_port) == send_port_) {
    ++stats_.own;
    return Status::kOk;
  }
  if ((msg.msg_flags & MSG_TRUNC) != 0) {
    ++stats_.junk;
    return Status::kOk;
  }
  const DecodedDatagram d =
      DecodeDatagram(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
  if (d.error != WireError::kNone) {
    ++stats_.junk;
    return Status::kOk;
  }
  if (!PassesFilters(d.frame.id)) {
    ++stats_.filtered;
    return Status::kOk;
  }
  skipped = false;
  out = d.frame;
  out.timestamp_us = detail::KernelTimestamp_us(msg);
  last_source_ = (std::uint64_t{ntohl(from.sin_addr.s_addr)} << 16U) | ntohs(from.sin_port);
  return Status::kOk;
}

Status UdpTransport::Receive(hal::CanFrame& out, std::chrono::microseconds timeout) {
  if (recv_fd_ < 0) return Fail(Status::kFailedPrecondition, "not open");
  int wait_errno = 0;
  const Status s = detail::ReceiveUntilDeadline(
      recv_fd_, timeout, [&](bool& skipped) { return ReadOne(out, skipped); }, wait_errno);
  if (s == Status::kOk) ++stats_.received;
  if (wait_errno != 0) return FailErrno(Status::kUnavailable, "ppoll", wait_errno);
  return s;
}

}  // namespace dct::hal_host
