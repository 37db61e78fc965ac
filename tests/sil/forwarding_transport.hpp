#pragma once
// A CanTransport that hands every call to an inner transport: the base of the tests' fault
// injectors, which override only Send to lose frames on the way out.
#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "dct/hal_host/transport.hpp"

namespace dct::sil::test {

class ForwardingTransport : public hal_host::CanTransport {
 public:
  explicit ForwardingTransport(hal_host::CanTransport& inner) : inner_(inner) {}

  hal::Status Send(const hal::CanFrame& frame) override { return inner_.Send(frame); }
  hal::Status Receive(hal::CanFrame& out, std::chrono::microseconds timeout) override {
    return inner_.Receive(out, timeout);
  }
  hal::Status SetFilters(std::span<const hal_host::AcceptanceFilter> filters) override {
    return inner_.SetFilters(filters);
  }
  const hal_host::TransportStats& stats() const override { return inner_.stats(); }
  const std::string& last_error() const override { return inner_.last_error(); }
  const std::string& name() const override { return inner_.name(); }
  std::uint64_t last_source() const override { return inner_.last_source(); }

 protected:
  hal_host::CanTransport& inner_;
};

}  // namespace dct::sil::test
