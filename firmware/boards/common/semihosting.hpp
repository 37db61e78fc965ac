#pragma once
// ARM semihosting (the debugger/emulator services a bare-metal image can call with
// `bkpt 0xAB`): console output, the exit status, and reading host files. Under QEMU enable it
// with `-semihosting-config enable=on,target=native`; SYS_WRITE0 text appears on stderr and
// SYS_EXIT_EXTENDED's code becomes qemu's exit status.
//
// On a real board without a debugger attached, bkpt 0xAB faults: these calls belong to the
// emulated example target and the replay harness, never to the firmware itself.

#include <cstddef>
#include <cstdint>

namespace dct::board::semihosting {

// Operation numbers (ARM "Semihosting for AArch32 and AArch64", version 2).
enum class Op : std::uint32_t {
  kOpen = 0x01,
  kClose = 0x02,
  kWrite0 = 0x04,
  kRead = 0x06,
  kFlen = 0x0C,
  kGetCmdline = 0x15,
  kExitExtended = 0x20,
};

// Null-terminated text to the host console.
void Write0(const char* text);

// Ends the emulation with this exit status (qemu's own exit code). Does not return.
[[noreturn]] void Exit(std::uint32_t status);

// The command line the emulator was given (`-semihosting-config ...,arg=A,arg=B` gives "A B").
// False when the host has none or it does not fit.
[[nodiscard]] bool GetCmdline(char* buffer, std::size_t capacity);

// Host files, read-only binary. Handles are >= 0; -1 on failure.
[[nodiscard]] std::int32_t OpenRead(const char* path);
// Bytes actually read (short at the end of the file).
[[nodiscard]] std::size_t Read(std::int32_t handle, std::uint8_t* dst, std::size_t length);
void Close(std::int32_t handle);

}  // namespace dct::board::semihosting
