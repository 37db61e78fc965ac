// Reset and exception entry for the Cortex-M example targets: the vector table, .data copy,
// .bss clear, FPU enable (hard-float builds), static constructors, then the image's
// dct_image_main(). Faults end the emulation with a message and exit status 3 (kExitFault) instead
// of hanging.

#include <cstddef>
#include <cstdint>

#include "board_runtime.hpp"
#include "console.hpp"
#include "semihosting.hpp"

extern "C" {
// Linker-script symbols (common/sections.ld).
extern std::uint32_t __data_load__;
extern std::uint32_t __data_start__;
extern std::uint32_t __data_end__;
extern std::uint32_t __bss_start__;
extern std::uint32_t __bss_end__;
extern std::uint32_t __stack_limit__;
extern std::uint32_t __stack_top__;
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[];
extern InitFunction __preinit_array_end[];
extern InitFunction __init_array_start[];
extern InitFunction __init_array_end[];

int dct_image_main();  // each image's entry point (C++ forbids calling main)
[[noreturn]] void Reset_Handler();
void NMI_Handler();
void HardFault_Handler();
void MemManage_Handler();
void BusFault_Handler();
void UsageFault_Handler();
void Unexpected_Handler();

// Static objects are never destroyed on a target: registering their destructors is a no-op,
// so nothing pulls newlib's atexit machinery in.
void* __dso_handle = nullptr;
int __cxa_atexit(void (*)(void*), void*, void*) {
  return 0;
}
void __cxa_pure_virtual() {
  dct::board::Fail("pure virtual call");
}
}

namespace {

constexpr std::uintptr_t kCpacr = 0xE000ED88;             // Coprocessor Access Control Register
constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFU << 20;  // CP10 + CP11 full access
constexpr std::uint32_t kStackPaint = 0xC0FFEE00U;        // high-water pattern
constexpr std::size_t kCoreExceptionCount = 15;           // entries after the initial SP

using Handler = void (*)();
struct VectorTable {
  const void* initial_stack_pointer;
  Handler exceptions[kCoreExceptionCount];
};

void EnableFpu() {
#if defined(__ARM_FP)
  // Any FP instruction before this faults (NOCP UsageFault).
  *reinterpret_cast<volatile std::uint32_t*>(kCpacr) |= kCpacrCp10Cp11Full;
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
}

// Fills the unused stack with a pattern so StackHighWaterBytes() can measure the peak.
// Runs before main, with only this function's small frame in use.
__attribute__((noinline)) void PaintStack() {
  std::uint32_t* const sp = reinterpret_cast<std::uint32_t*>(__builtin_frame_address(0));
  constexpr std::size_t kMarginWords = 32;  // stay clear of the live frames
  for (std::uint32_t* p = &__stack_limit__; p + kMarginWords < sp; ++p) *p = kStackPaint;
}

}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable g_vector_table = {
    &__stack_top__,
    {
        Reset_Handler, NMI_Handler, HardFault_Handler, MemManage_Handler, BusFault_Handler,
        UsageFault_Handler, nullptr, nullptr, nullptr, nullptr,  // reserved
        Unexpected_Handler,                                      // SVCall
        Unexpected_Handler,                                      // DebugMonitor
        nullptr,                                                 // reserved
        Unexpected_Handler,                                      // PendSV
        Unexpected_Handler,                                      // SysTick
    }};

extern "C" void Reset_Handler() {
  const std::uint32_t* src = &__data_load__;
  for (std::uint32_t* dst = &__data_start__; dst < &__data_end__;) *dst++ = *src++;
  for (std::uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
  EnableFpu();
  PaintStack();
  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  const int status = dct_image_main();
  dct::board::semihosting::Exit(static_cast<std::uint32_t>(status));
}

extern "C" void NMI_Handler() {
  dct::board::Fail("NMI");
}
extern "C" void HardFault_Handler() {
  dct::board::Fail("HardFault");
}
extern "C" void MemManage_Handler() {
  dct::board::Fail("MemManage fault");
}
extern "C" void BusFault_Handler() {
  dct::board::Fail("BusFault");
}
extern "C" void UsageFault_Handler() {
  dct::board::Fail("UsageFault");
}
extern "C" void Unexpected_Handler() {
  dct::board::Fail("unexpected exception");
}

namespace dct::board {

void Fail(const char* what) {
  Line().Text("FATAL: ").Text(what).End();
  semihosting::Exit(kExitFault);
}

std::size_t StackHighWaterBytes() {
  const std::uint32_t* p = &__stack_limit__;
  while (p < &__stack_top__ && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top__) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

std::size_t StackReservedBytes() {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&__stack_top__) -
                                  reinterpret_cast<std::uintptr_t>(&__stack_limit__));
}

}  // namespace dct::board

// Step markers for the instruction-count plugin (tests/mcu/plugin): it counts the guest
// instructions executed between the entry of dct_mark_begin and the entry of dct_mark_end.
// Distinct bodies so identical-code folding cannot merge them.
extern "C" {
volatile std::uint32_t g_dct_marks_begun = 0;
volatile std::uint32_t g_dct_marks_ended = 0;
__attribute__((noinline, used)) void dct_mark_begin() {
  g_dct_marks_begun = g_dct_marks_begun + 1U;
}
__attribute__((noinline, used)) void dct_mark_end() {
  g_dct_marks_ended = g_dct_marks_ended + 1U;
}
}
