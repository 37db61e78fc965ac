#pragma once
// Running the target images under qemu-system-arm (always under `timeout`) and finding
// their symbols, for the mcu tests.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dct::mcu_test {

inline constexpr int kQemuTimeout_s = 120;

struct QemuRun {
  int exit_code = -1;  // the image's exit status (SYS_EXIT_EXTENDED), 124 on timeout
  std::string output;  // semihosting console (qemu's stderr) and stdout
};

struct QemuOptions {
  std::string machine;  // mps2-an386 or lm3s6965evb
  std::string elf;
  std::vector<std::string> args;  // semihosting command line after the image name
  std::string plugin;             // "" or "PATH,arg=...,arg=..."
};

[[nodiscard]] QemuRun RunQemu(const QemuOptions& options);

// Address of a symbol in an ELF (arm-none-eabi-nm), or nullopt.
[[nodiscard]] std::optional<std::uint64_t> SymbolAddress(const std::string& elf,
                                                         const std::string& symbol);

// Empty when the tools and `elf` are there, else why a test must skip.
[[nodiscard]] std::string MissingForRun(const std::string& elf);

[[nodiscard]] std::string M4fImage(const std::string& name);  // <name>-mps2-an386.elf
[[nodiscard]] std::string M3Image(const std::string& name);   // <name>-lm3s6965evb.elf
[[nodiscard]] bool FileExists(const std::string& path);
[[nodiscard]] std::vector<std::uint64_t> ReadCounts(const std::string& path);

// Runs `elf` on `machine` with the instruction-window plugin; per-window counts.
struct CountedRun {
  QemuRun run;
  std::vector<std::uint64_t> windows;
  std::string error;  // non-empty when the markers were not found
};
[[nodiscard]] CountedRun RunCounted(const QemuOptions& options, const std::string& counts_path);

}  // namespace dct::mcu_test
