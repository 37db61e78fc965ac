#pragma once
// A flash device in memory (dct/hal/nv_flash.hpp) for tests, with power loss on demand:
// PowerLossAfter(n) lets n more bytes be erased or programmed, then the device stops in the
// middle of that operation (the bytes before it done, the rest untouched) and fails every
// operation until PowerOn(). Programming a byte that is not erased fails, as on NOR flash.

#include <cstddef>
#include <cstdint>

#include "dct/hal/nv_flash.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal::memory {

template <std::size_t kSectorBytes, std::size_t kSectors, std::size_t kProgramBytes = 8>
class MemoryFlash {
 public:
  static constexpr std::size_t kBytes = kSectorBytes * kSectors;

  MemoryFlash() {
    for (std::uint8_t& b : bytes_) b = kNvErased;
  }

  [[nodiscard]] std::size_t sector_size() const { return kSectorBytes; }
  [[nodiscard]] std::size_t sector_count() const { return kSectors; }
  [[nodiscard]] std::size_t program_size() const { return kProgramBytes; }

  [[nodiscard]] Status Erase(std::size_t sector) {
    if (off_) return Status::kUnavailable;
    if (sector >= kSectors) return Status::kOutOfRange;
    ++erases_;
    for (std::size_t i = 0; i < kSectorBytes; ++i) {
      if (!Spend()) return Status::kUnavailable;
      bytes_[sector * kSectorBytes + i] = kNvErased;
    }
    return Status::kOk;
  }

  [[nodiscard]] Status Program(std::size_t offset, const std::uint8_t* src, std::size_t length) {
    if (off_) return Status::kUnavailable;
    if (offset > kBytes || length > kBytes - offset) return Status::kOutOfRange;
    if (offset % kProgramBytes != 0 || length % kProgramBytes != 0) {
      return Status::kInvalidArgument;
    }
    for (std::size_t i = 0; i < length; ++i) {
      if (bytes_[offset + i] != kNvErased) return Status::kFailedPrecondition;
    }
    for (std::size_t i = 0; i < length; ++i) {
      if (!Spend()) return Status::kUnavailable;
      bytes_[offset + i] = src[i];
    }
    return Status::kOk;
  }

  [[nodiscard]] Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
    if (off_) return Status::kUnavailable;
    if (offset > kBytes || length > kBytes - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < length; ++i) dst[i] = bytes_[offset + i];
    return Status::kOk;
  }

  // Power is lost after `bytes` more erased or programmed bytes.
  void PowerLossAfter(std::size_t bytes) {
    budget_ = bytes;
    limited_ = true;
  }
  void PowerOn() {
    off_ = false;
    limited_ = false;
  }
  [[nodiscard]] bool powered() const { return !off_; }
  [[nodiscard]] std::size_t erases() const { return erases_; }
  [[nodiscard]] std::uint8_t* data() { return bytes_; }

 private:
  bool Spend() {
    if (!limited_) return true;
    if (budget_ == 0) {
      off_ = true;
      return false;
    }
    --budget_;
    return true;
  }

  std::uint8_t bytes_[kBytes];
  std::size_t budget_ = 0;
  bool limited_ = false;
  bool off_ = false;
  std::size_t erases_ = 0;
};

}  // namespace dct::hal::memory
