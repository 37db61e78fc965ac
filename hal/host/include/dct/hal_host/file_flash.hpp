#pragma once
// A flash device (dct/hal/nv_flash.hpp) kept in a file: the host backend under RedundantNv,
// so NV contents outlive the process as they outlive a reset on a board. Erase writes
// kNvErased over the sector, Program refuses bytes that are not erased (as NOR flash does);
// both fsync before returning, so a completed operation survives a crash of the process.

#include <cstddef>
#include <cstdint>
#include <string>

#include "dct/hal/nv_flash.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal_host {

class FileFlash {
 public:
  FileFlash() = default;
  FileFlash(const FileFlash&) = delete;
  FileFlash& operator=(const FileFlash&) = delete;
  ~FileFlash();

  // Opens path, creating it erased when missing. kInvalidArgument for a geometry whose sector
  // is not a multiple of the program unit, kFailedPrecondition when an existing file has
  // another size, kUnavailable when it cannot be opened (last_error() says why).
  [[nodiscard]] hal::Status Open(const std::string& path, std::size_t sector_size,
                                 std::size_t sector_count, std::size_t program_size = 8);

  [[nodiscard]] std::size_t sector_size() const { return sector_size_; }
  [[nodiscard]] std::size_t sector_count() const { return sector_count_; }
  [[nodiscard]] std::size_t program_size() const { return program_size_; }
  [[nodiscard]] hal::Status Erase(std::size_t sector);
  [[nodiscard]] hal::Status Program(std::size_t offset, const std::uint8_t* src,
                                    std::size_t length);
  [[nodiscard]] hal::Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const;

  [[nodiscard]] const std::string& last_error() const { return error_; }

 private:
  [[nodiscard]] bool InRange(std::size_t offset, std::size_t length) const;

  int fd_ = -1;
  std::size_t sector_size_ = 0;
  std::size_t sector_count_ = 0;
  std::size_t program_size_ = 1;
  std::string error_;
};

static_assert(hal::IsNvFlash<FileFlash>, "FileFlash is a flash device");

}  // namespace dct::hal_host
