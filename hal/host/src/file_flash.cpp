#include "dct/hal_host/file_flash.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace dct::hal_host {

using hal::Status;

FileFlash::~FileFlash() {
  if (fd_ >= 0) ::close(fd_);
}

Status FileFlash::Open(const std::string& path, std::size_t sector_size, std::size_t sector_count,
                       std::size_t program_size) {
  if (program_size == 0 || sector_size == 0 || sector_count == 0 ||
      sector_size % program_size != 0) {
    error_ = "flash geometry: sector size must be a non-zero multiple of the program unit";
    return Status::kInvalidArgument;
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error_ = path + ": cannot open: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  sector_size_ = sector_size;
  sector_count_ = sector_count;
  program_size_ = program_size;
  struct stat st {};
  const std::size_t bytes = sector_size * sector_count;
  if (::fstat(fd_, &st) != 0) {
    error_ = path + ": cannot stat: " + std::strerror(errno);
    return Status::kUnavailable;
  }
  if (st.st_size == 0) {  // new: every sector erased
    for (std::size_t s = 0; s < sector_count; ++s) {
      const Status e = Erase(s);
      if (!hal::IsOk(e)) return e;
    }
    return Status::kOk;
  }
  if (static_cast<std::size_t>(st.st_size) != bytes) {
    error_ = path + ": " + std::to_string(st.st_size) + " bytes, this flash has " +
             std::to_string(bytes);
    ::close(fd_);
    fd_ = -1;
    return Status::kFailedPrecondition;
  }
  return Status::kOk;
}

bool FileFlash::InRange(std::size_t offset, std::size_t length) const {
  const std::size_t bytes = sector_size_ * sector_count_;
  return fd_ >= 0 && offset <= bytes && length <= bytes - offset;
}

Status FileFlash::Erase(std::size_t sector) {
  if (fd_ < 0) return Status::kUnavailable;
  if (sector >= sector_count_) return Status::kOutOfRange;
  const std::vector<std::uint8_t> erased(sector_size_, hal::kNvErased);
  const auto at = static_cast<off_t>(sector * sector_size_);
  if (::pwrite(fd_, erased.data(), erased.size(), at) != static_cast<ssize_t>(erased.size()) ||
      ::fsync(fd_) != 0) {
    error_ = std::string("flash erase: ") + std::strerror(errno);
    return Status::kUnavailable;
  }
  return Status::kOk;
}

Status FileFlash::Program(std::size_t offset, const std::uint8_t* src, std::size_t length) {
  if (!InRange(offset, length)) return fd_ < 0 ? Status::kUnavailable : Status::kOutOfRange;
  if (offset % program_size_ != 0 || length % program_size_ != 0) return Status::kInvalidArgument;
  std::vector<std::uint8_t> old(length);
  const Status r = Read(offset, old.data(), length);
  if (!hal::IsOk(r)) return r;
  for (const std::uint8_t b : old) {
    if (b != hal::kNvErased) return Status::kFailedPrecondition;
  }
  if (::pwrite(fd_, src, length, static_cast<off_t>(offset)) != static_cast<ssize_t>(length) ||
      ::fsync(fd_) != 0) {
    error_ = std::string("flash program: ") + std::strerror(errno);
    return Status::kUnavailable;
  }
  return Status::kOk;
}

Status FileFlash::Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
  if (!InRange(offset, length)) return fd_ < 0 ? Status::kUnavailable : Status::kOutOfRange;
  if (length == 0) return Status::kOk;
  if (::pread(fd_, dst, length, static_cast<off_t>(offset)) != static_cast<ssize_t>(length)) {
    return Status::kUnavailable;
  }
  return Status::kOk;
}

}  // namespace dct::hal_host
