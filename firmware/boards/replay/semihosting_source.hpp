#pragma once
// A buffered byte source over a host file read through semihosting: the replay record stays
// on the host (nothing of it in the image), so the flash and RAM figures are the firmware's
// plus a fixed-size harness.

#include <cstddef>
#include <cstdint>

#include "semihosting.hpp"

namespace dct::board {

class SemihostingSource {
 public:
  [[nodiscard]] bool Open(const char* path) {
    handle_ = semihosting::OpenRead(path);
    return handle_ >= 0;
  }
  ~SemihostingSource() {
    if (handle_ >= 0) semihosting::Close(handle_);
  }
  SemihostingSource() = default;
  SemihostingSource(const SemihostingSource&) = delete;
  SemihostingSource& operator=(const SemihostingSource&) = delete;

  // Exactly n bytes, or false at the end of the file.
  [[nodiscard]] bool Read(std::uint8_t* dst, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (pos_ == length_ && !Refill()) return false;
      dst[i] = buffer_[pos_++];
    }
    return true;
  }

 private:
  bool Refill() {
    pos_ = 0;
    length_ = semihosting::Read(handle_, buffer_, kBufferBytes);
    return length_ > 0;
  }

  static constexpr std::size_t kBufferBytes = 512;
  std::int32_t handle_ = -1;
  std::uint8_t buffer_[kBufferBytes] = {};
  std::size_t pos_ = 0;
  std::size_t length_ = 0;
};

}  // namespace dct::board
