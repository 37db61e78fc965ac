#pragma once
// What a fuzz target asserts beyond "no crash and no sanitizer report": a property that every
// input must keep. A broken one prints what broke and aborts, which libFuzzer reports as a
// crash (and saves the input) and the corpus replay test reports as a failure.

#include <cstdio>
#include <cstdlib>

#define DCT_FUZZ_CHECK(condition)                                                                \
  do {                                                                                           \
    if (!(condition)) {                                                                          \
      std::fprintf(stderr, "%s:%d: fuzz property broken: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                              \
    }                                                                                            \
  } while (false)
