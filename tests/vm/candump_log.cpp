#include "candump_log.hpp"

#include <cctype>
#include <cstdio>
#include <fstream>

namespace dct::vmcheck {
namespace {

constexpr std::size_t kStandardIdDigits = 3;  // 11-bit identifier
constexpr std::size_t kExtendedIdDigits = 8;  // 29-bit identifier
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::size_t kMaxClassicPayloadBytes = 8;
constexpr std::size_t kMaxFdPayloadBytes = 64;

std::optional<std::uint32_t> hex_value(std::string_view digits) {
  if (digits.empty()) {
    return std::nullopt;
  }
  std::uint32_t value = 0;
  for (const char c : digits) {
    const int uc = static_cast<unsigned char>(c);
    if (std::isxdigit(uc) == 0) {
      return std::nullopt;
    }
    const int digit = std::isdigit(uc) != 0 ? uc - '0' : std::tolower(uc) - 'a' + 10;
    value = (value << 4U) | static_cast<std::uint32_t>(digit);
  }
  return value;
}

bool valid_timestamp(std::string_view ts) {
  if (ts.size() < 3 || ts.front() != '(' || ts.back() != ')') {
    return false;
  }
  const std::string_view inner = ts.substr(1, ts.size() - 2);
  const std::size_t dot = inner.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == inner.size()) {
    return false;
  }
  for (std::size_t i = 0; i < inner.size(); ++i) {
    if (i != dot && std::isdigit(static_cast<unsigned char>(inner[i])) == 0) {
      return false;
    }
  }
  return true;
}

// Splits on single spaces; returns false unless there are exactly `count` fields.
bool split_fields(std::string_view line, std::string_view* fields, std::size_t count) {
  std::size_t n = 0;
  while (!line.empty()) {
    const std::size_t space = line.find(' ');
    const std::string_view field = line.substr(0, space);
    if (field.empty() || n == count) {
      return false;
    }
    fields[n++] = field;
    if (space == std::string_view::npos) {
      break;
    }
    line.remove_prefix(space + 1);
  }
  return n == count;
}

}  // namespace

std::optional<LoggedFrame> parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) {
    line.remove_suffix(1);
  }
  constexpr std::size_t kFields = 3;  // (time) iface frame
  std::string_view fields[kFields];
  if (!split_fields(line, fields, kFields) || !valid_timestamp(fields[0])) {
    return std::nullopt;
  }
  const std::string_view frame = fields[2];
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) {
    return std::nullopt;
  }
  LoggedFrame out;
  out.timestamp = std::string(fields[0].substr(1, fields[0].size() - 2));
  out.iface = std::string(fields[1]);
  const std::string_view id_digits = frame.substr(0, hash);
  const auto id = hex_value(id_digits);
  if (!id || (id_digits.size() != kStandardIdDigits && id_digits.size() != kExtendedIdDigits)) {
    return std::nullopt;
  }
  out.extended = id_digits.size() == kExtendedIdDigits;
  if (*id > (out.extended ? kMaxExtendedId : kMaxStandardId)) {
    return std::nullopt;
  }
  out.id = *id;
  std::string_view payload = frame.substr(hash + 1);
  if (!payload.empty() && (payload.front() == 'R' || payload.front() == 'r')) {
    out.remote = true;  // `ID#R` with an optional length digit
    return payload.size() <= 2 ? std::optional<LoggedFrame>(out) : std::nullopt;
  }
  std::size_t max_bytes = kMaxClassicPayloadBytes;
  if (!payload.empty() && payload.front() == '#') {  // CAN FD: `ID##<flags nibble><data>`
    const auto flags = payload.size() >= 2 ? hex_value(payload.substr(1, 1)) : std::nullopt;
    if (!flags) return std::nullopt;
    out.fd = true;
    out.fd_flags = static_cast<std::uint8_t>(*flags);
    payload.remove_prefix(2);
    max_bytes = kMaxFdPayloadBytes;
  }
  if (payload.size() % 2 != 0 || payload.size() / 2 > max_bytes) {
    return std::nullopt;
  }
  for (std::size_t i = 0; i < payload.size(); i += 2) {
    const auto byte = hex_value(payload.substr(i, 2));
    if (!byte) {
      return std::nullopt;
    }
    out.data.push_back(static_cast<std::uint8_t>(*byte));
  }
  return out;
}

CandumpLog read_candump_log(const std::string& path) {
  CandumpLog log;
  std::ifstream in(path);
  log.opened = in.is_open();
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    if (auto frame = parse_candump_line(line)) {
      log.frames.push_back(std::move(*frame));
    } else {
      log.bad_lines.push_back(line);
    }
  }
  return log;
}

std::string to_string(const LoggedFrame& frame) {
  char id[16];
  std::snprintf(id, sizeof id, frame.extended ? "%08X#" : "%03X#", frame.id);
  std::string out = id;
  if (frame.remote) {
    return out + "R";
  }
  for (const std::uint8_t b : frame.data) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", b);
    out += hex;
  }
  return out;
}

}  // namespace dct::vmcheck
