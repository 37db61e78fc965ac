#include "dct/hal_host/candump_log.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>

namespace dct::hal_host {

using hal::Status;

namespace {

constexpr std::uint64_t kMicrosPerSecond = 1'000'000;
constexpr std::size_t kMicrosDigits = 6;
constexpr std::size_t kMaxSecondsDigits = 12;
constexpr char kHex[] = "0123456789ABCDEF";

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

ParsedCandumpLine Bad(std::string why) {
  ParsedCandumpLine r;
  r.error = std::move(why);
  return r;
}

bool AllDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// "SECONDS.MICROS" (exactly 6 fraction digits, as candump writes).
bool ParseTimestamp(std::string_view t, std::uint64_t& us) {
  const std::size_t dot = t.find('.');
  if (dot == std::string_view::npos) return false;
  const std::string_view sec = t.substr(0, dot);
  const std::string_view frac = t.substr(dot + 1);
  if (!AllDigits(sec) || sec.size() > kMaxSecondsDigits || !AllDigits(frac) ||
      frac.size() != kMicrosDigits) {
    return false;
  }
  std::uint64_t s = 0;
  std::uint64_t f = 0;
  std::from_chars(sec.data(), sec.data() + sec.size(), s);
  std::from_chars(frac.data(), frac.data() + frac.size(), f);
  us = s * kMicrosPerSecond + f;
  return true;
}

// Writes `value` in decimal, zero-padded to at least `width` digits (printf's %0*llu), at p;
// returns the end. At most max(20, width) characters.
char* PutDecimal(char* p, std::uint64_t value, std::size_t width) {
  char digits[20];  // 2^64 - 1 has 20 digits
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  for (std::size_t i = n; i < width; ++i) *p++ = '0';
  while (n > 0) *p++ = digits[--n];
  return p;
}

}  // namespace

void AppendCandumpLine(std::string& out, std::uint64_t timestamp_us, std::string_view iface,
                       const hal::CanFrame& frame) {
  char stamp[2 + 20 + 1 + 6 + 2];  // "(" seconds "." micros ") "
  char* p = stamp;
  *p++ = '(';
  p = PutDecimal(p, timestamp_us / kMicrosPerSecond, 10);
  *p++ = '.';
  p = PutDecimal(p, timestamp_us % kMicrosPerSecond, 6);
  *p++ = ')';
  *p++ = ' ';
  out.append(stamp, p);
  out += iface;
  char body[1 + 3 + 1 + 2 + 2 * hal::kCanFdMaxLength];  // " ID#" "#1" data
  char* q = body;
  *q++ = ' ';
  *q++ = kHex[(frame.id >> 8) & 0xFU];
  *q++ = kHex[(frame.id >> 4) & 0xFU];
  *q++ = kHex[frame.id & 0xFU];
  *q++ = '#';
  // CAN FD: "ID##F" + data, F the flags nibble (can-utils lib.c; 1 = bit-rate switch).
  if (frame.fd) {
    *q++ = '#';
    *q++ = '1';
  }
  const std::uint8_t limit = frame.fd ? hal::kCanFdMaxLength : hal::kCanMaxDlc;
  const std::uint8_t dlc = frame.dlc <= limit ? frame.dlc : limit;
  for (std::uint8_t i = 0; i < dlc; ++i) {
    *q++ = kHex[frame.data[i] >> 4];
    *q++ = kHex[frame.data[i] & 0xFU];
  }
  out.append(body, q);
}

std::string FormatCandumpLine(std::uint64_t timestamp_us, std::string_view iface,
                              const hal::CanFrame& frame) {
  std::string line;
  AppendCandumpLine(line, timestamp_us, iface, frame);
  return line;
}

ParsedCandumpLine ParseCandumpLine(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.size() < 2 || line.front() != '(') return Bad("expected '(SECONDS.MICROS)' first");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return Bad("no ')' after the timestamp");
  ParsedCandumpLine r;
  if (!ParseTimestamp(line.substr(1, close - 1), r.record.timestamp_us)) {
    return Bad("timestamp '" + std::string(line.substr(1, close - 1)) +
               "' is not SECONDS.MICROS with 6 fraction digits");
  }
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return Bad("expected ' IFACE' after the timestamp");
  rest.remove_prefix(1);
  const std::size_t sp = rest.find(' ');
  if (sp == std::string_view::npos || sp == 0) return Bad("expected 'IFACE ID#DATA'");
  r.record.iface = std::string(rest.substr(0, sp));
  std::string_view frame = rest.substr(sp + 1);
  const std::size_t sp2 = frame.find(' ');
  if (sp2 != std::string_view::npos) {
    const std::string_view token = frame.substr(sp2 + 1);
    if (token != "R" && token != "T") {
      return Bad("unexpected text '" + std::string(token) + "' after the frame");
    }
    frame = frame.substr(0, sp2);
  }
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return Bad("frame '" + std::string(frame) + "' has no '#'");
  const std::string_view id_text = frame.substr(0, hash);
  std::string_view data = frame.substr(hash + 1);
  if (id_text.size() != 3 && id_text.size() != 8) {
    return Bad("id '" + std::string(id_text) +
               "' must have 3 (standard) or 8 (extended) hex digits");
  }
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = HexValue(c);
    if (v < 0) return Bad("id '" + std::string(id_text) + "' is not hex");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  if (id_text.size() == 8 && id > hal::kCanStandardIdMax) {
    return Bad("extended frame " + std::string(id_text) + " (this bus uses 11-bit ids only)");
  }
  if (id > hal::kCanStandardIdMax) {  // 3 hex digits reach 0xFFF
    return Bad("id '" + std::string(id_text) + "' is above 7FF, the largest 11-bit id");
  }
  const bool fd = !data.empty() && data.front() == '#';
  if (fd) {  // "##F" + data: one hex digit of flags (BRS 1, ESI 2), then the payload
    if (data.size() < 2 || HexValue(data[1]) < 0 || HexValue(data[1]) > 3) {
      return Bad("CAN FD frame '" + std::string(frame) + "' lacks its flags digit (0..3)");
    }
    data.remove_prefix(2);
    if (data.size() % 2 != 0 || !hal::IsCanFdLength(static_cast<std::uint32_t>(data.size() / 2))) {
      return Bad("CAN FD data '" + std::string(data) +
                 "' is not 0..8, 12 or 16 hex byte pairs (longer FD frames are not carried)");
    }
  }
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    return Bad("remote frame (not used on this bus)");
  }
  if (!fd && (data.size() % 2 != 0 || data.size() > 2U * hal::kCanMaxDlc)) {
    return Bad("data '" + std::string(data) + "' is not 0..8 hex byte pairs");
  }
  r.record.frame.id = id;
  r.record.frame.fd = fd;
  r.record.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = HexValue(data[i]);
    const int lo = HexValue(data[i + 1]);
    if (hi < 0 || lo < 0) return Bad("data '" + std::string(data) + "' is not hex");
    r.record.frame.data[i / 2] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  r.record.frame.timestamp_us = r.record.timestamp_us;
  r.ok = true;
  return r;
}

CandumpFile ReadCandumpFile(const std::string& path) {
  CandumpFile result;
  std::ifstream in(path);
  if (!in) {
    result.error = path + ": cannot open: " + std::strerror(errno);
    return result;
  }
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    ParsedCandumpLine p = ParseCandumpLine(line);
    if (!p.ok) {
      result.error = path + ":" + std::to_string(number) + ": " + p.error;
      return result;
    }
    result.records.push_back(std::move(p.record));
  }
  result.ok = true;
  return result;
}

CandumpWriter::~CandumpWriter() {
  (void)Close();
}

Status CandumpWriter::Open(const std::string& path, std::string iface) {
  (void)Close();
  if (iface.empty() || iface.find_first_of(" \t()#") != std::string::npos) {
    error_ = "candump interface column '" + iface + "' must be one word without ()#";
    return Status::kInvalidArgument;
  }
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    error_ = path + ": cannot create: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  path_ = path;
  iface_ = std::move(iface);
  lines_ = 0;
  return Status::kOk;
}

Status CandumpWriter::Write(const hal::CanFrame& frame, std::uint64_t timestamp_us) {
  if (file_ == nullptr) {
    error_ = "candump log is not open";
    return Status::kFailedPrecondition;
  }
  if (!hal::IsWellFormed(frame)) {
    error_ = "frame id " + std::to_string(frame.id) + " dlc " + std::to_string(frame.dlc) +
             " is not a classic 11-bit CAN frame";
    return Status::kInvalidArgument;
  }
  line_.clear();
  AppendCandumpLine(line_, timestamp_us, iface_, frame);
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size()) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  ++lines_;
  return Status::kOk;
}

Status CandumpWriter::Flush() {
  if (file_ != nullptr && std::fflush(file_) != 0) {
    error_ = path_ + ": flush failed: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  return Status::kOk;
}

Status CandumpWriter::Close() {
  if (file_ == nullptr) return Status::kOk;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) {
    error_ = path_ + ": close failed: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  return Status::kOk;
}

}  // namespace dct::hal_host
