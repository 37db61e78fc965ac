#pragma once
// bus.log: every frame of the run, both directions, in candump -l format
//   (SECONDS.MICROS) CHANNEL ID#DATA
// which python-can's CanutilsLogReader, can-utils log2asc / log2long and tshark read.
// Lockstep runs stamp simulated time (deterministic); real-time runs stamp wall time.

#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/can_frame.hpp"

namespace dct::sil {

// One candump -l line (with '\n') for a frame at time_us.
[[nodiscard]] std::string CandumpLine(const hal::CanFrame& frame, std::uint64_t time_us,
                                      const std::string& channel);

class BusLog {
 public:
  BusLog() = default;
  BusLog(const BusLog&) = delete;
  BusLog& operator=(const BusLog&) = delete;
  ~BusLog();

  // channel: a valid interface-like name (candump's IFACE column), e.g. "vcan0" or "can0".
  [[nodiscard]] bool Open(const std::string& path, std::string channel);
  void Write(const hal::CanFrame& frame, std::uint64_t time_us);
  [[nodiscard]] bool Close();
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::uint64_t lines() const { return lines_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string channel_;
  std::string error_;
  std::uint64_t lines_ = 0;
};

}  // namespace dct::sil
