// A deliberately independent reader of candump log lines, `(SECONDS.MICROS) IFACE ID#DATA`,
// used to compare real candump's log with the project's bus.log. It shares no code with the
// project's own log writer or reader, so a format bug on either side shows up as a mismatch.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dct::vmcheck {

struct LoggedFrame {
  std::uint32_t id = 0;            // without flag bits
  bool extended = false;           // 29-bit identifier (8 hex digits in the log)
  bool remote = false;             // `ID#R`
  bool fd = false;                 // CAN FD: `ID##<flags><data>`
  std::uint8_t fd_flags = 0;       // the FD flags nibble (1 = bit-rate switch)
  std::vector<std::uint8_t> data;  // payload bytes
  std::string iface;
  std::string timestamp;  // as written, seconds with a fraction

  // Same frame on the bus: identifier, kind and payload; interface and time do not count.
  [[nodiscard]] bool same_frame(const LoggedFrame& other) const {
    return id == other.id && extended == other.extended && remote == other.remote &&
           fd == other.fd && data == other.data;
  }
};

// One parsed line, or nothing for a line that is not a classic CAN frame in candump format
// (CAN FD `##` lines count as unparsed: the project sends classic CAN only).
[[nodiscard]] std::optional<LoggedFrame> parse_candump_line(std::string_view line);

struct CandumpLog {
  std::vector<LoggedFrame> frames;
  std::vector<std::string> bad_lines;  // non-empty lines that did not parse
  bool opened = false;
};

[[nodiscard]] CandumpLog read_candump_log(const std::string& path);

// Printable `ID#DATA` of a frame, for failure messages.
[[nodiscard]] std::string to_string(const LoggedFrame& frame);

}  // namespace dct::vmcheck
