// The host builds' DCT_ASSERT handler (hal/include/dct/hal/assert.hpp): say where, then abort.
#include <cstdio>
#include <cstdlib>

#include "dct/hal/assert.hpp"

extern "C" void dct_assert_failed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "DCT_ASSERT failed at %s:%d: %s\n", file, line, condition);
  std::fflush(stderr);
  std::abort();
}
