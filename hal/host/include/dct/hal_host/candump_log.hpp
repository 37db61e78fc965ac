#pragma once
// candump log files, the format `candump -l` writes and python-can's CanutilsLogReader,
// can-utils log2asc / log2long and tshark ("Linux candump file") read:
//
//   (1797157401.625127) vcan0 123#DEADBEEF
//   (0000000000.001000) vcan0 0A0#1C03A00F0000
//
// One frame a line: "(SECONDS.MICROSECONDS) IFACE ID#DATA", seconds zero-padded to 10 digits
// as candump does, 3 upper-case hex digits for an 11-bit id, data as upper-case hex pairs,
// no trailing direction token (tshark rejects " R"/" T"). The reader also accepts what
// python-can's can.logger writes (a trailing " R" or " T") and 8-digit ids of value <= 0x7FF;
// it rejects extended, remote and FD frames with a message, since this bus has none.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "dct/hal/can_frame.hpp"
#include "dct/hal_host/transport.hpp"

namespace dct::hal_host {

// "(0000000001.000250) vcan0 100#0102" without a newline. Invalid frames (id > 0x7FF or
// dlc > 8) are clamped nowhere: the caller must pass a well-formed frame.
[[nodiscard]] std::string FormatCandumpLine(std::uint64_t timestamp_us, std::string_view iface,
                                            const hal::CanFrame& frame);
// The same line appended to `out`: the writers' path, one reused buffer and no printf (a SIL
// run logs some 25 000 frames; snprintf was half the cost of logging them).
void AppendCandumpLine(std::string& out, std::uint64_t timestamp_us, std::string_view iface,
                       const hal::CanFrame& frame);

struct CandumpRecord {
  std::uint64_t timestamp_us = 0;
  std::string iface;
  hal::CanFrame frame;  // frame.timestamp_us == timestamp_us
};

struct ParsedCandumpLine {
  bool ok = false;
  CandumpRecord record;
  std::string error;  // why the line is not a classic 11-bit frame in candump -l format
};

[[nodiscard]] ParsedCandumpLine ParseCandumpLine(std::string_view line);

struct CandumpFile {
  bool ok = false;
  std::vector<CandumpRecord> records;
  std::string error;  // "PATH:LINE: reason" or the open error
};

// Reads a whole log; blank lines are skipped, any other bad line fails the read.
[[nodiscard]] CandumpFile ReadCandumpFile(const std::string& path);

// Writes a candump log; buffered, flushed by Flush()/Close()/destructor.
class CandumpWriter {
 public:
  CandumpWriter() = default;
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  ~CandumpWriter();

  // Creates (truncates) path; iface is the interface column, e.g. "vcan0" or "sil".
  [[nodiscard]] hal::Status Open(const std::string& path, std::string iface);
  [[nodiscard]] hal::Status Write(const hal::CanFrame& frame, std::uint64_t timestamp_us);
  // Uses frame.timestamp_us.
  [[nodiscard]] hal::Status Write(const hal::CanFrame& frame) {
    return Write(frame, frame.timestamp_us);
  }
  [[nodiscard]] hal::Status Flush();
  [[nodiscard]] hal::Status Close();

  [[nodiscard]] bool is_open() const { return file_ != nullptr; }
  [[nodiscard]] std::uint64_t lines_written() const { return lines_; }
  [[nodiscard]] const std::string& last_error() const { return error_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string iface_;
  std::string error_;
  std::string line_;  // reused for every line
  std::uint64_t lines_ = 0;
};

}  // namespace dct::hal_host
