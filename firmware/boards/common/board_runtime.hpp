#pragma once
// What the example targets' startup code offers the images built on it.

#include <cstddef>
#include <cstdint>

namespace dct::board {

// Exit statuses of every image (qemu passes them through SYS_EXIT_EXTENDED).
inline constexpr int kExitPass = 0;
inline constexpr int kExitMismatch = 1;         // a comparison failed
inline constexpr int kExitBadInput = 2;         // the record or the command line is unusable
inline constexpr std::uint32_t kExitFault = 3;  // a CPU fault or a failed firmware assert

// Prints "FATAL: what" and ends the emulation with kExitFault.
[[noreturn]] void Fail(const char* what);

// Peak stack use since reset (stack painted before main), and the reserved stack size.
[[nodiscard]] std::size_t StackHighWaterBytes();
[[nodiscard]] std::size_t StackReservedBytes();

// Prints "stack high-water <peak> of <reserved>", the line the mcu tests read from every image.
void PrintStackHighWater();

}  // namespace dct::board

// Every image defines its entry point here; Reset_Handler passes its return value to
// semihosting::Exit as the emulator's exit status.
extern "C" int dct_image_main();

// Instruction-count window markers (see startup.cpp): begin before the measured code,
// end right after it.
extern "C" void dct_mark_begin();
extern "C" void dct_mark_end();
