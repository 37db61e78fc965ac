#pragma once
// Reads a fuzz input front to back as the values a target needs; past the end every read is
// zero, so a target never indexes outside the input. (clang's FuzzedDataProvider does the
// same, but only clang ships it and the corpus replay is built with GCC too.)

#include <cstddef>
#include <cstdint>

namespace dct::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return at_ >= size_; }
  [[nodiscard]] std::size_t remaining() const { return at_ < size_ ? size_ - at_ : 0; }

  std::uint8_t Byte() { return at_ < size_ ? data_[at_++] : std::uint8_t{0}; }

  std::uint16_t U16() {
    const std::uint16_t lo = Byte();
    return static_cast<std::uint16_t>(lo | (Byte() << 8U));
  }

  std::uint32_t U32() {
    const std::uint32_t lo = U16();
    return lo | (std::uint32_t{U16()} << 16U);
  }

  // Fills the first n bytes of dst (at most N; zeros past the end of the input).
  template <std::size_t N>
  void Bytes(std::uint8_t (&dst)[N], std::size_t n) {
    for (std::size_t i = 0; i < n && i < N; ++i) dst[i] = Byte();
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace dct::fuzz
