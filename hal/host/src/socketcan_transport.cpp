#include "dct/hal_host/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>
#include <vector>

#include "fd_wait.hpp"

namespace dct::hal_host {

using hal::Status;

namespace {

// A full transmit queue (ENOBUFS/EAGAIN) is retried this often, this far apart, before the
// send is reported as failed: at most 2 ms of waiting, about 2 frame times at 1 Mbit/s x 16.
constexpr int kSendRetries = 100;
constexpr std::chrono::microseconds kSendRetryPause{20};

int OpenRawSocket(int& err) {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  err = fd < 0 ? errno : 0;
  return fd;
}

}  // namespace

bool SocketCanAvailable() {
  int err = 0;
  const int fd = OpenRawSocket(err);
  if (fd < 0) return false;
  close(fd);
  return true;
}

bool SocketCanInterfaceExists(const std::string& interface) {
  return SocketCanAvailable() && if_nametoindex(interface.c_str()) != 0;
}

SocketCanTransport::SocketCanTransport(std::string interface)
    : TransportBase("socketcan:" + interface), interface_(std::move(interface)) {
  open_status_ = Open();
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) close(fd_);
}

Status SocketCanTransport::Open() {
  int err = 0;
  fd_ = OpenRawSocket(err);
  if (fd_ < 0) {
    if (err == EAFNOSUPPORT) {
      return Fail(Status::kUnavailable,
                  "this kernel has no SocketCAN (socket(PF_CAN, SOCK_RAW, CAN_RAW): " +
                      std::string(std::strerror(err)) +
                      "); load the can and can-raw modules, or use the udp transport");
    }
    return FailErrno(Status::kUnavailable, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", err);
  }
  const unsigned index = if_nametoindex(interface_.c_str());
  if (index == 0) {
    close(fd_);
    fd_ = -1;
    return Fail(Status::kNotFound,
                "CAN interface '" + interface_ + "' does not exist (create it: ip link add dev " +
                    interface_ + " type vcan && ip link set up " + interface_ + ")");
  }
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
    return FailErrno(Status::kUnavailable, "setsockopt(SO_TIMESTAMP)", errno);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int bind_err = errno;
    close(fd_);
    fd_ = -1;
    if (bind_err == ENODEV) {
      return Fail(Status::kNotFound, "'" + interface_ + "' is not a CAN interface");
    }
    return FailErrno(Status::kUnavailable, "bind to '" + interface_ + "'", bind_err);
  }
  // CAN FD frames too (the secured vehicle frames, docs/secoc.md); the kernel then hands
  // classic frames as CAN_MTU and FD frames as CANFD_MTU bytes.
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
    return FailErrno(Status::kUnavailable, "setsockopt(CAN_RAW_FD_FRAMES)", errno);
  }
  return Status::kOk;
}

Status SocketCanTransport::Send(const hal::CanFrame& frame) {
  if (fd_ < 0) return Fail(Status::kFailedPrecondition, "not open");
  if (!IsSendable(frame)) {
    return Fail(Status::kInvalidArgument, "frame id " + std::to_string(frame.id) + " dlc " +
                                              std::to_string(frame.dlc) +
                                              " is not an 11-bit CAN frame");
  }
  // A classic frame is a can_frame (CAN_MTU), an FD frame a canfd_frame (CANFD_MTU) sent
  // with bit-rate switching.
  canfd_frame f{};
  f.can_id = frame.id;
  f.len = frame.dlc;
  if (frame.fd) f.flags = CANFD_BRS;
  std::memcpy(f.data, frame.data, frame.dlc);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  for (int attempt = 0; attempt <= kSendRetries; ++attempt) {
    const ssize_t n = write(fd_, &f, size);
    if (n == static_cast<ssize_t>(size)) {
      ++stats_.sent;
      return Status::kOk;
    }
    if (n >= 0) return Fail(Status::kUnavailable, "short write to " + interface_);
    if (errno == EINTR) continue;
    if (frame.fd && errno == EINVAL) {
      return Fail(Status::kInvalidArgument,
                  "CAN FD frame id " + std::to_string(frame.id) + ": '" + interface_ +
                      "' takes classic frames only (its MTU is 16; for CAN FD: ip link set " +
                      interface_ + " mtu 72)");
    }
    if (errno != ENOBUFS && errno != EAGAIN) {
      return FailErrno(Status::kUnavailable, "write to " + interface_, errno);
    }
    std::this_thread::sleep_for(kSendRetryPause);
  }
  return Fail(Status::kUnavailable, "transmit queue of " + interface_ + " stayed full");
}

Status SocketCanTransport::ReadOne(hal::CanFrame& out, bool& skipped) {
  skipped = false;
  canfd_frame f{};
  iovec iov{&f, sizeof f};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Status::kNotFound;
    return FailErrno(Status::kUnavailable, "recvmsg on " + interface_, errno);
  }
  skipped = true;
  const bool classic = n == static_cast<ssize_t>(CAN_MTU);
  const bool fd = n == static_cast<ssize_t>(CANFD_MTU);
  if ((!classic && !fd) || (msg.msg_flags & MSG_TRUNC) != 0 ||
      (f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 ||
      (classic ? f.len > hal::kCanMaxDlc : !hal::IsCanFdLength(f.len))) {
    ++stats_.junk;
    return Status::kOk;
  }
  if (!PassesFilters(f.can_id)) {
    ++stats_.filtered;
    return Status::kOk;
  }
  skipped = false;
  out = hal::CanFrame{};
  out.id = f.can_id & CAN_SFF_MASK;
  out.dlc = f.len;
  out.fd = fd;
  std::memcpy(out.data, f.data, f.len);
  out.timestamp_us = detail::KernelTimestamp_us(msg);
  return Status::kOk;
}

Status SocketCanTransport::Receive(hal::CanFrame& out, std::chrono::microseconds timeout) {
  if (fd_ < 0) return Fail(Status::kFailedPrecondition, "not open");
  int wait_errno = 0;
  const Status s = detail::ReceiveUntilDeadline(
      fd_, timeout, [&](bool& skipped) { return ReadOne(out, skipped); }, wait_errno);
  if (s == Status::kOk) ++stats_.received;
  if (wait_errno != 0) return FailErrno(Status::kUnavailable, "ppoll", wait_errno);
  return s;
}

Status SocketCanTransport::SetFilters(std::span<const AcceptanceFilter> filters) {
  const Status status = TransportBase::SetFilters(filters);
  if (status != Status::kOk) return status;
  if (fd_ < 0) return Status::kOk;  // kept for the user-space check; nothing to configure
  // Kernel filters also reject extended and remote frames (EFF/RTR bits in the mask).
  std::vector<can_filter> k;
  if (filters_.empty()) k.push_back({0, 0});
  for (const AcceptanceFilter& f : filters_) {
    k.push_back({f.id, f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.data(),
                 static_cast<socklen_t>(k.size() * sizeof(can_filter))) != 0) {
    return FailErrno(Status::kUnavailable, "setsockopt(CAN_RAW_FILTER)", errno);
  }
  return Status::kOk;
}

}  // namespace dct::hal_host
