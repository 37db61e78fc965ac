#include "console.hpp"

#include "board_runtime.hpp"
#include "semihosting.hpp"

namespace dct::board {

void Line::Put(char c) {
  if (length_ < kCapacity) buffer_[length_++] = c;
}

Line& Line::Text(const char* s) {
  for (unsigned i = 0; s[i] != '\0' && i < kCapacity; ++i) Put(s[i]);
  return *this;
}

Line& Line::Dec(std::uint64_t v) {
  char digits[20] = {};
  unsigned n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10U);
    v /= 10U;
  } while (v != 0 && n < sizeof(digits));
  while (n > 0) Put(digits[--n]);
  return *this;
}

Line& Line::SignedDec(std::int64_t v) {
  if (v < 0) {
    Put('-');
    return Dec(static_cast<std::uint64_t>(-(v + 1)) + 1U);
  }
  return Dec(static_cast<std::uint64_t>(v));
}

Line& Line::Hex(std::uint32_t v) {
  constexpr char kDigits[] = "0123456789abcdef";
  Put('0');
  Put('x');
  for (int shift = 28; shift >= 0; shift -= 4) Put(kDigits[(v >> shift) & 0xFU]);
  return *this;
}

void Line::End() {
  buffer_[length_++] = '\n';
  buffer_[length_] = '\0';
  semihosting::Write0(buffer_);
  length_ = 0;
}

void PrintStackHighWater() {
  Line()
      .Text("stack high-water ")
      .Dec(StackHighWaterBytes())
      .Text(" of ")
      .Dec(StackReservedBytes())
      .End();
}

}  // namespace dct::board
