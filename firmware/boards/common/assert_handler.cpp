// The emulated boards' DCT_ASSERT handler (hal/include/dct/hal/assert.hpp): the reason over
// semihosting and exit status 3, so a test harness sees the failure and where it was. A
// production board records the reason in NV, zeroes the solenoids and waits for the watchdog.
#include <cstdint>

#include "dct/hal/assert.hpp"
#include "semihosting.hpp"

namespace {

void WriteDecimal(int value) {
  char digits[12] = {};
  int i = 10;
  unsigned v = value < 0 ? 0U : static_cast<unsigned>(value);
  do {
    digits[i--] = static_cast<char>('0' + v % 10U);
    v /= 10U;
  } while (v != 0U && i >= 0);
  dct::board::semihosting::Write0(&digits[i + 1]);
}

}  // namespace

extern "C" void dct_assert_failed(const char* file, int line, const char* condition) {
  namespace sh = dct::board::semihosting;
  sh::Write0("DCT_ASSERT failed at ");
  sh::Write0(file);
  sh::Write0(":");
  WriteDecimal(line);
  sh::Write0(": ");
  sh::Write0(condition);
  sh::Write0("\n");
  sh::Exit(3);
}
