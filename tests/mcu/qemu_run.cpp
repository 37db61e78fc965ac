#include "qemu_run.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace dct::mcu_test {

namespace {

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// QEMU option values use ',' as a separator: a literal comma is written twice.
std::string EscapeComma(const std::string& s) {
  std::string e;
  for (char c : s) e += (c == ',') ? std::string(",,") : std::string(1, c);
  return e;
}

struct Shell {
  int status = -1;
  std::string output;
};

Shell RunShell(const std::string& command) {
  Shell r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

bool FileExists(const std::string& path) {
  return std::ifstream(path).good();
}

std::string M4fImage(const std::string& name) {
  return std::string(DCT_MCU_M4F_DIR) + "/" + name + "-mps2-an386.elf";
}
std::string M3Image(const std::string& name) {
  return std::string(DCT_MCU_M3_DIR) + "/" + name + "-lm3s6965evb.elf";
}

std::string MissingForRun(const std::string& elf) {
  if (!DCT_MCU_HAVE_TOOLCHAIN) return "arm-none-eabi-gcc not found (tools/install-deps mcu)";
  if (std::string(DCT_QEMU_ARM).empty() ||
      std::string(DCT_QEMU_ARM).find("NOTFOUND") != std::string::npos) {
    return "qemu-system-arm not found (tools/install-deps mcu)";
  }
  if (std::string(DCT_TIMEOUT).find("NOTFOUND") != std::string::npos) return "timeout not found";
  if (!FileExists(elf)) return "target image " + elf + " was not built";
  return "";
}

QemuRun RunQemu(const QemuOptions& o) {
  std::string semihosting = "enable=on,target=native,arg=" + EscapeComma(o.elf);
  for (const std::string& a : o.args) semihosting += ",arg=" + EscapeComma(a);
  std::string cmd = std::string(DCT_TIMEOUT) + " " + std::to_string(kQemuTimeout_s) + " " +
                    Quote(DCT_QEMU_ARM) + " -M " + o.machine +
                    " -nographic -monitor none -serial none -semihosting-config " +
                    Quote(semihosting) + " -kernel " + Quote(o.elf);
  if (!o.plugin.empty()) cmd += " -plugin " + Quote(o.plugin) + " -d plugin";
  const Shell s = RunShell(cmd);
  return QemuRun{s.status, s.output};
}

std::optional<std::uint64_t> SymbolAddress(const std::string& elf, const std::string& symbol) {
  const Shell s = RunShell(Quote(DCT_ARM_NM) + " " + Quote(elf));
  std::istringstream lines(s.output);
  std::string address, type, name;
  while (lines >> address >> type >> name) {
    if (name == symbol) return std::stoull(address, nullptr, 16);
  }
  return std::nullopt;
}

std::vector<std::uint64_t> ReadCounts(const std::string& path) {
  std::vector<std::uint64_t> counts;
  std::ifstream in(path);
  std::uint64_t v = 0;
  while (in >> v) counts.push_back(v);
  return counts;
}

CountedRun RunCounted(const QemuOptions& options, const std::string& counts_path) {
  CountedRun r;
  const auto begin = SymbolAddress(options.elf, "dct_mark_begin");
  const auto end = SymbolAddress(options.elf, "dct_mark_end");
  if (!begin || !end) {
    r.error = "dct_mark_begin / dct_mark_end not found in " + options.elf;
    return r;
  }
  QemuOptions o = options;
  o.plugin = std::string(DCT_INSN_PLUGIN) + ",begin=" + std::to_string(*begin) +
             ",end=" + std::to_string(*end) + ",out=" + EscapeComma(counts_path);
  r.run = RunQemu(o);
  r.windows = ReadCounts(counts_path);
  return r;
}

}  // namespace dct::mcu_test
