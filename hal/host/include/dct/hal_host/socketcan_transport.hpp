#pragma once
// Linux SocketCAN (CAN_RAW) transport: non-blocking socket, kernel receive timestamps
// (SO_TIMESTAMP), acceptance filters in the kernel (CAN_RAW_FILTER), error frames off.
// Where the kernel has no AF_CAN (EAFNOSUPPORT, e.g. this project's CI) opening fails with
// hal::Status::kUnavailable and a message saying so; a missing interface gives kNotFound.

#include <string>

#include "dct/hal_host/transport.hpp"

namespace dct::hal_host {

// True when socket(PF_CAN, SOCK_RAW, CAN_RAW) works on this kernel.
[[nodiscard]] bool SocketCanAvailable();
// True when AF_CAN works and the interface exists.
[[nodiscard]] bool SocketCanInterfaceExists(const std::string& interface);

class SocketCanTransport final : public TransportBase {
 public:
  explicit SocketCanTransport(std::string interface);
  ~SocketCanTransport() override;

  [[nodiscard]] hal::Status open_status() const { return open_status_; }
  [[nodiscard]] hal::Status Send(const hal::CanFrame& frame) override;
  [[nodiscard]] hal::Status Receive(hal::CanFrame& out, std::chrono::microseconds timeout) override;
  [[nodiscard]] hal::Status SetFilters(std::span<const AcceptanceFilter> filters) override;

  [[nodiscard]] const std::string& interface() const { return interface_; }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  hal::Status Open();
  hal::Status ReadOne(hal::CanFrame& out, bool& skipped);

  std::string interface_;
  hal::Status open_status_ = hal::Status::kFailedPrecondition;
  int fd_ = -1;
};

}  // namespace dct::hal_host
