#pragma once
// bus.log: every frame of the run, both directions, in candump -l format
//   (SECONDS.MICROS) CHANNEL ID#DATA
// (hal_host::FormatCandumpLine, in whole lines: LineFile), which python-can's CanutilsLogReader,
// can-utils log2asc / log2long and tshark read. Lockstep runs stamp kLockstepLogEpoch_us +
// simulated time (deterministic); real-time runs stamp wall time (CLOCK_REALTIME).

#include <cstdint>
#include <string>

#include "dct/hal/can_frame.hpp"
#include "dct/hal_host/candump_log.hpp"
#include "dct/sil/crash_safe_file.hpp"

namespace dct::sil {

// The time a lockstep run's bus.log starts at: 2000-01-01T00:00:00Z (946684800 s after the
// Unix epoch). Not 0: can-utils log2asc takes a seconds field of 0 for "no start time yet",
// repeats its header for every frame of the first second and shifts every later frame back
// 1 s. A fixed date keeps the log bit-identical run to run; midnight makes the time of day
// that tshark and log2asc print the simulated time (00:00:02.205 = 2.205 s into the run).
inline constexpr std::uint64_t kLockstepLogEpoch_us = 946'684'800ULL * 1'000'000ULL;

class BusLog {
 public:
  // channel: the candump IFACE column, e.g. "vcan0" or "can0".
  [[nodiscard]] bool Open(const std::string& path, std::string channel);
  void Write(const hal::CanFrame& frame, std::uint64_t time_us);
  [[nodiscard]] bool Close();
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::uint64_t lines() const { return lines_; }

 private:
  LineFile file_;  // whole lines only, whatever ends the process
  std::string channel_;
  std::string line_;
  std::string error_;
  std::uint64_t lines_ = 0;
};

}  // namespace dct::sil
