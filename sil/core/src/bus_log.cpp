#include "dct/sil/bus_log.hpp"

namespace dct::sil {

bool BusLog::Open(const std::string& path, std::string channel) {
  if (channel.empty() || channel.find_first_of(" \t()#") != std::string::npos) {
    error_ = path + ": cannot create bus log: candump interface column '" + channel +
             "' must be one word without ()#";
    return false;
  }
  if (!file_.Open(path)) {
    error_ = path + ": cannot create bus log: " + file_.error();
    return false;
  }
  channel_ = std::move(channel);
  lines_ = 0;
  return true;
}

void BusLog::Write(const hal::CanFrame& frame, std::uint64_t time_us) {
  if (!file_.is_open()) return;
  if (!hal::IsWellFormed(frame)) {
    if (error_.empty()) error_ = "bus log: frame id " + std::to_string(frame.id) + " is malformed";
    return;
  }
  line_.clear();
  hal_host::AppendCandumpLine(line_, time_us, channel_, frame);
  line_ += '\n';
  file_.Append(line_);
  ++lines_;
}

bool BusLog::Close() {
  if (file_.is_open() && !file_.Close() && error_.empty()) error_ = "bus log: " + file_.error();
  if (error_.empty() && !file_.error().empty()) error_ = "bus log: " + file_.error();
  return error_.empty();
}

}  // namespace dct::sil
