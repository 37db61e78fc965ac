#include "sil/bus_log.hpp"

namespace dct::sil {
namespace {
constexpr std::uint64_t kUsPerS = 1'000'000;
constexpr char kHex[] = "0123456789ABCDEF";
}  // namespace

std::string CandumpLine(const hal::CanFrame& frame, std::uint64_t time_us,
                        const std::string& channel) {
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "(%llu.%06llu) ",
                static_cast<unsigned long long>(time_us / kUsPerS),
                static_cast<unsigned long long>(time_us % kUsPerS));
  std::string line = stamp;
  line += channel;
  line += ' ';
  for (int shift = 8; shift >= 0; shift -= 4) line += kHex[(frame.id >> shift) & 0xFU];
  line += '#';
  for (unsigned i = 0; i < frame.dlc && i < hal::kCanMaxDlc; ++i) {
    line += kHex[frame.data[i] >> 4];
    line += kHex[frame.data[i] & 0xFU];
  }
  line += '\n';
  return line;
}

BusLog::~BusLog() {
  if (file_ != nullptr) std::fclose(file_);
}

bool BusLog::Open(const std::string& path, std::string channel) {
  path_ = path;
  channel_ = std::move(channel);
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    error_ = path + ": cannot create bus log";
    return false;
  }
  return true;
}

void BusLog::Write(const hal::CanFrame& frame, std::uint64_t time_us) {
  if (file_ == nullptr) return;
  const std::string line = CandumpLine(frame, time_us, channel_);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) error_ = path_ + ": write failed";
  ++lines_;
}

bool BusLog::Close() {
  if (file_ == nullptr) return error_.empty();
  if (std::fclose(file_) != 0) error_ = path_ + ": close failed";
  file_ = nullptr;
  return error_.empty();
}

}  // namespace dct::sil
