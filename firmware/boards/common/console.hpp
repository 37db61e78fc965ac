#pragma once
// Minimal line output over semihosting for the example target: text and integers without
// printf (keeps newlib's formatted I/O, and its heap, out of the image).

#include <cstdint>

namespace dct::board {

class Line {
 public:
  Line& Text(const char* s);
  Line& Dec(std::uint64_t v);
  Line& SignedDec(std::int64_t v);
  Line& Hex(std::uint32_t v);  // 0x%08x
  void End();                  // appends '\n' and writes the line

 private:
  void Put(char c);
  static constexpr unsigned kCapacity = 200;
  char buffer_[kCapacity + 2] = {};
  unsigned length_ = 0;
};

}  // namespace dct::board
