#include "semihosting.hpp"

namespace dct::board::semihosting {

namespace {

// ADP_Stopped_ApplicationExit: the reason code SYS_EXIT_EXTENDED takes with an exit status.
constexpr std::uint32_t kApplicationExit = 0x20026;
constexpr std::uint32_t kOpenModeReadBinary = 1;  // fopen "rb"

std::uint32_t Call(Op op, const void* argument) {
  register std::uint32_t r0 asm("r0") = static_cast<std::uint32_t>(op);
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

std::size_t Length(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

}  // namespace

void Write0(const char* text) {
  Call(Op::kWrite0, text);
}

void Exit(std::uint32_t status) {
  const std::uint32_t block[2] = {kApplicationExit, status};
  Call(Op::kExitExtended, block);
  for (;;) {
    asm volatile("bkpt 0");  // unreachable under a semihosting host
  }
}

bool GetCmdline(char* buffer, std::size_t capacity) {
  std::uint32_t block[2] = {reinterpret_cast<std::uintptr_t>(buffer),
                            static_cast<std::uint32_t>(capacity)};
  return Call(Op::kGetCmdline, block) == 0;
}

std::int32_t OpenRead(const char* path) {
  const std::uint32_t block[3] = {reinterpret_cast<std::uintptr_t>(path), kOpenModeReadBinary,
                                  static_cast<std::uint32_t>(Length(path))};
  return static_cast<std::int32_t>(Call(Op::kOpen, block));
}

std::size_t Read(std::int32_t handle, std::uint8_t* dst, std::size_t length) {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  reinterpret_cast<std::uintptr_t>(dst),
                                  static_cast<std::uint32_t>(length)};
  const std::uint32_t not_read = Call(Op::kRead, block);  // bytes NOT read
  return not_read <= length ? length - not_read : 0;
}

void Close(std::int32_t handle) {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  Call(Op::kClose, block);
}

}  // namespace dct::board::semihosting
