#pragma once
// An in-process CAN bus: N endpoints, each receives every frame the others send, in the
// one global order the sends happened in (deterministic for a single-threaded run; across
// threads the order is the order the bus lock was taken). Each endpoint has a bounded
// receive queue; a frame that does not fit is dropped and counted in that endpoint's
// stats().overflow, as a CAN controller's full FIFO would lose it. Thread-safe.
//
//   auto bus = InprocBus::Create();              // or InprocBus::Named("sil")
//   auto plant = bus->Connect("inproc:sil/plant");
//   auto tcu = bus->Connect("inproc:sil/tcu");

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dct/hal_host/transport.hpp"

namespace dct::hal_host {

class InprocEndpoint;

class InprocBus : public std::enable_shared_from_this<InprocBus> {
 public:
  static constexpr std::size_t kDefaultQueueCapacity = 4096;  // frames per endpoint

  static std::shared_ptr<InprocBus> Create();
  // The process-wide bus of that name, created on first use; it lives while any endpoint
  // (or other holder) keeps it, so two Named("x") calls share one bus.
  static std::shared_ptr<InprocBus> Named(const std::string& bus_name);

  // A new endpoint; name is what the endpoint's name() reports.
  std::unique_ptr<InprocEndpoint> Connect(std::string name,
                                          std::size_t queue_capacity = kDefaultQueueCapacity);

  [[nodiscard]] std::size_t endpoint_count() const;
  [[nodiscard]] std::uint64_t frames_carried() const;  // total sends, all endpoints

  // Private use by InprocEndpoint.
  struct Port {
    std::deque<hal::CanFrame> queue;
    std::size_t capacity = 0;
    std::uint64_t overflow = 0;
    std::vector<AcceptanceFilter> filters;
    std::uint64_t filtered = 0;
    std::condition_variable ready;
  };
  void Attach(Port* port);
  void Broadcast(const Port* from, const hal::CanFrame& frame);
  bool Pop(Port& port, hal::CanFrame& out, std::chrono::microseconds timeout);
  void Detach(Port* port);
  void SetPortFilters(Port& port, std::vector<AcceptanceFilter> filters);
  void ReadCounters(const Port& port, std::uint64_t& overflow, std::uint64_t& filtered) const;

 private:
  InprocBus() = default;

  mutable std::mutex mutex_;
  std::vector<Port*> ports_;  // in connection order: the delivery order
  std::uint64_t frames_carried_ = 0;
};

class InprocEndpoint final : public TransportBase {
 public:
  InprocEndpoint(std::shared_ptr<InprocBus> bus, std::string name, std::size_t capacity);
  ~InprocEndpoint() override;

  [[nodiscard]] hal::Status Send(const hal::CanFrame& frame) override;
  [[nodiscard]] hal::Status Receive(hal::CanFrame& out, std::chrono::microseconds timeout) override;
  [[nodiscard]] hal::Status SetFilters(std::span<const AcceptanceFilter> filters) override;
  [[nodiscard]] const TransportStats& stats() const override;

  [[nodiscard]] const std::shared_ptr<InprocBus>& bus() const { return bus_; }

 private:
  std::shared_ptr<InprocBus> bus_;
  InprocBus::Port port_;
  mutable TransportStats view_;
};

}  // namespace dct::hal_host
