#include "dct/hal_host/inproc_bus.hpp"

#include <algorithm>
#include <map>

namespace dct::hal_host {

using hal::Status;

std::shared_ptr<InprocBus> InprocBus::Create() {
  return std::shared_ptr<InprocBus>(new InprocBus());
}

std::shared_ptr<InprocBus> InprocBus::Named(const std::string& bus_name) {
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<InprocBus>> registry;
  const std::lock_guard<std::mutex> lock(registry_mutex);
  std::weak_ptr<InprocBus>& slot = registry[bus_name];
  std::shared_ptr<InprocBus> bus = slot.lock();
  if (!bus) {
    bus = Create();
    slot = bus;
  }
  return bus;
}

std::unique_ptr<InprocEndpoint> InprocBus::Connect(std::string name, std::size_t queue_capacity) {
  return std::make_unique<InprocEndpoint>(shared_from_this(), std::move(name),
                                          std::max<std::size_t>(queue_capacity, 1));
}

std::size_t InprocBus::endpoint_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return ports_.size();
}

std::uint64_t InprocBus::frames_carried() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return frames_carried_;
}

void InprocBus::Broadcast(const Port* from, const hal::CanFrame& frame) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++frames_carried_;
  for (Port* port : ports_) {
    if (port == from) continue;
    if (!Accepts(port->filters, frame.id)) {
      ++port->filtered;
      continue;
    }
    if (port->queue.size() >= port->capacity) {
      ++port->overflow;
      continue;
    }
    port->queue.push_back(frame);
    port->ready.notify_one();
  }
}

bool InprocBus::Pop(Port& port, hal::CanFrame& out, std::chrono::microseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (port.queue.empty() && timeout.count() > 0) {
    port.ready.wait_for(lock, timeout, [&port] { return !port.queue.empty(); });
  }
  if (port.queue.empty()) return false;
  out = port.queue.front();
  port.queue.pop_front();
  return true;
}

void InprocBus::Attach(Port* port) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ports_.push_back(port);
}

void InprocBus::Detach(Port* port) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ports_.erase(std::remove(ports_.begin(), ports_.end(), port), ports_.end());
}

void InprocBus::SetPortFilters(Port& port, std::vector<AcceptanceFilter> filters) {
  const std::lock_guard<std::mutex> lock(mutex_);
  port.filters = std::move(filters);
}

void InprocBus::ReadCounters(const Port& port, std::uint64_t& overflow,
                             std::uint64_t& filtered) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  overflow = port.overflow;
  filtered = port.filtered;
}

InprocEndpoint::InprocEndpoint(std::shared_ptr<InprocBus> bus, std::string name,
                               std::size_t capacity)
    : TransportBase(std::move(name)), bus_(std::move(bus)) {
  port_.capacity = capacity;
  bus_->Attach(&port_);
}

InprocEndpoint::~InprocEndpoint() {
  bus_->Detach(&port_);
}

Status InprocEndpoint::Send(const hal::CanFrame& frame) {
  if (!IsSendable(frame)) {
    return Fail(Status::kInvalidArgument,
                "frame id " + std::to_string(frame.id) + " dlc " + std::to_string(frame.dlc) +
                    " is not an 11-bit CAN frame (classic 0..8 bytes, FD 0..8, 12 or 16)");
  }
  bus_->Broadcast(&port_, frame);
  ++stats_.sent;
  return Status::kOk;
}

Status InprocEndpoint::Receive(hal::CanFrame& out, std::chrono::microseconds timeout) {
  if (!bus_->Pop(port_, out, timeout)) return Status::kNotFound;
  ++stats_.received;
  return Status::kOk;
}

Status InprocEndpoint::SetFilters(std::span<const AcceptanceFilter> filters) {
  const Status status = TransportBase::SetFilters(filters);
  if (status != Status::kOk) return status;
  bus_->SetPortFilters(port_, filters_);
  return Status::kOk;
}

const TransportStats& InprocEndpoint::stats() const {
  view_ = stats_;
  bus_->ReadCounters(port_, view_.overflow, view_.filtered);
  return view_;
}

}  // namespace dct::hal_host
