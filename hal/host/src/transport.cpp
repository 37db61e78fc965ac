#include "dct/hal_host/transport.hpp"

#include <cstring>

namespace dct::hal_host {

using hal::Status;

namespace {
// CAN_RAW_FILTER accepts up to 512 filters; the bench never needs more than a few.
constexpr std::size_t kMaxFilters = 64;
}  // namespace

bool Accepts(std::span<const AcceptanceFilter> filters, std::uint32_t id) {
  if (filters.empty()) return true;
  for (const AcceptanceFilter& f : filters) {
    if ((id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

Status TransportBase::SetFilters(std::span<const AcceptanceFilter> filters) {
  if (filters.size() > kMaxFilters) {
    return Fail(Status::kInvalidArgument, "too many acceptance filters (" +
                                              std::to_string(filters.size()) + ", at most " +
                                              std::to_string(kMaxFilters) + ")");
  }
  for (const AcceptanceFilter& f : filters) {
    if (f.id > hal::kCanStandardIdMax || f.mask > hal::kCanStandardIdMax) {
      return Fail(Status::kInvalidArgument,
                  "acceptance filter id/mask must be 11-bit (<= 0x7FF), got id " +
                      std::to_string(f.id) + " mask " + std::to_string(f.mask));
    }
  }
  filters_.assign(filters.begin(), filters.end());
  return Status::kOk;
}

Status TransportBase::Fail(Status status, std::string message) {
  last_error_ = name_ + ": " + std::move(message);
  if (status != Status::kInvalidArgument && status != Status::kInvalidArgument) ++stats_.errors;
  return status;
}

Status TransportBase::FailErrno(Status status, const std::string& what, int err) {
  return Fail(status, what + ": " + std::strerror(err));
}

std::string DescribeSource(std::uint64_t source) {
  if (source == 0) return "unknown";
  const auto address = static_cast<std::uint32_t>(source >> 16U);
  const auto port = static_cast<unsigned>(source & 0xFFFFU);
  return std::to_string((address >> 24U) & 0xFFU) + "." + std::to_string((address >> 16U) & 0xFFU) +
         "." + std::to_string((address >> 8U) & 0xFFU) + "." + std::to_string(address & 0xFFU) +
         ":" + std::to_string(port);
}

}  // namespace dct::hal_host
