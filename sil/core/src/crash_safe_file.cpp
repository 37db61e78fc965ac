#include "dct/sil/crash_safe_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace dct::sil {
namespace {

// About 300 trace rows or 1800 bus.log lines: few syscalls per run, little lost to a kill -9.
constexpr std::size_t kFlushBytes = 64U * 1024U;

// Writes all of text to fd (retrying short writes and EINTR); false + errno on failure.
bool WriteAll(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

LineFile::~LineFile() {
  (void)Close();
}

bool LineFile::Open(const std::string& path) {
  (void)Close();
  path_ = path;
  error_.clear();
  buffer_.clear();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error_ = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  buffer_.reserve(kFlushBytes * 2);
  return true;
}

void LineFile::Append(std::string_view lines) {
  if (fd_ < 0) return;
  buffer_.append(lines);
  if (buffer_.size() >= kFlushBytes) Flush();
}

bool LineFile::Flush() {
  if (fd_ < 0 || buffer_.empty()) return error_.empty();
  if (!WriteAll(fd_, buffer_) && error_.empty()) {
    error_ = path_ + ": write failed: " + std::strerror(errno);
  }
  buffer_.clear();
  return error_.empty();
}

bool LineFile::Close() {
  if (fd_ < 0) return error_.empty();
  Flush();
  if (::close(fd_) != 0 && error_.empty()) {
    error_ = path_ + ": close failed: " + std::strerror(errno);
  }
  fd_ = -1;
  return error_.empty();
}

std::uintmax_t TrimToWholeLines(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return 0;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  // Scan back from the end in blocks for the last '\n'.
  constexpr std::size_t kBlock = 4096;
  char block[kBlock];
  std::uintmax_t end = size;  // bytes to keep once found
  bool found = false;
  while (end > 0 && !found) {
    const std::uintmax_t start = end > kBlock ? end - kBlock : 0;
    const auto want = static_cast<std::size_t>(end - start);
    if (::pread(fd, block, want, static_cast<off_t>(start)) != static_cast<ssize_t>(want)) break;
    for (std::size_t i = want; i > 0; --i) {
      if (block[i - 1] == '\n') {
        end = start + i;
        found = true;
        break;
      }
    }
    if (!found) end = start;
  }
  ::close(fd);
  if (end == size) return 0;
  std::filesystem::resize_file(path, end, ec);
  return ec ? 0 : size - end;
}

bool WriteFileAtomically(const std::string& path, std::string_view text, std::string& error) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = path + ": write failed: " + std::strerror(errno);
    return false;
  }
  const bool written = WriteAll(fd, text) && ::fsync(fd) == 0;
  const int saved = errno;
  const bool closed = ::close(fd) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = path + ": write failed: " + std::strerror(written ? errno : saved);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace dct::sil
