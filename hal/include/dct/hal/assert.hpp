#pragma once
// DCT_ASSERT(condition): the one check for programmer errors (an index out of range, a broken
// invariant, a literal that does not fit its fixed-point format). A failed check is never
// mapped to a plausible value: it calls the build's handler, chosen at link time (Pigweed's
// pw_assert facade and backend):
//   host builds (tests, SIL, tools)  hal/host/src/assert_abort.cpp: file, line and condition
//                                    on stderr, then abort() (a test sees it as a death)
//   the emulated Cortex-M boards     firmware/boards/common/assert_handler.cpp: the same text
//                                    over semihosting, exit status 3
// A production board's handler sets the solenoid outputs to 0 A, writes the reason to its NV
// (retained for the next start's INTERNAL diagnostic) and stops kicking the watchdog, so the
// core resets into the safe state (docs/porting.md).
//
// Bad input from outside (frames, calibration blocks) is never a DCT_ASSERT: that is a status
// code or a diagnostic.

extern "C" [[noreturn]] void dct_assert_failed(const char* file, int line, const char* condition);

#define DCT_ASSERT(condition) \
  ((condition) ? static_cast<void>(0) : dct_assert_failed(__FILE__, __LINE__, #condition))
