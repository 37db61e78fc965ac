#include "app_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dct/can/values.hpp"
#include "dct/hal_host/address.hpp"
#include "dct/hal_host/input_file.hpp"
#include "dct/sil/crash_safe_file.hpp"
#include "exit_codes.hpp"

namespace dct::sil::app {

std::atomic<bool> g_stop{false};

namespace {
extern "C" void OnStopSignal(int) {
  g_stop.store(true);
}
}  // namespace

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string BusLogChannel(const std::string& address) {
  const hal_host::ParsedAddress p = hal_host::ParseAddress(address);
  if (p.ok && p.address.kind == hal_host::TransportKind::kSocketCan) return p.address.interface;
  return "can0";
}

std::string ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

bool CheckInputFile(const std::string& program, const char* option, const std::string& path,
                    std::uintmax_t max_bytes) {
  const std::string why = hal_host::InputFileProblem(path, max_bytes);
  if (why.empty()) return true;
  std::fprintf(stderr, "%s: %s %s: %s\n", program.c_str(), option, path.c_str(), why.c_str());
  return false;
}

std::optional<secoc::KeyFile> LoadKeysOrReport(const std::string& program,
                                               const std::string& path) {
  std::string error;
  auto keys = ReadKeyFile(path, error);
  if (!keys) {
    std::fprintf(stderr, "%s: --key-file %s\n", program.c_str(), error.c_str());
    return std::nullopt;
  }
  if (!HasKeysFor(*keys, {can::Node::kTcu, can::Node::kEcm, can::Node::kEsp, can::Node::kDctIo},
                  error)) {
    std::fprintf(stderr, "%s: --key-file %s: no key for %s\n", program.c_str(), path.c_str(),
                 error.c_str());
    return std::nullopt;
  }
  return keys;
}

std::optional<Scenario> LoadScenarioOrReport(const std::string& program, const std::string& path) {
  if (!CheckInputFile(program, "--scenario", path, kMaxScenarioBytes)) return std::nullopt;
  ScenarioResult r = LoadScenarioFile(path);
  if (!r.scenario) {
    std::fprintf(stderr, "%s: %s\n", program.c_str(), r.error.c_str());
    return std::nullopt;
  }
  return std::move(r.scenario);
}

std::optional<std::vector<FaultSpec>> ParseFaultsOrReport(const std::string& program,
                                                          const std::vector<std::string>& specs) {
  std::vector<FaultSpec> faults;
  for (const std::string& s : specs) {
    ParsedFault p = ParseFault(s);
    if (!p.fault) {
      std::fprintf(stderr, "%s: --fault: %s\n", program.c_str(), p.error.c_str());
      return std::nullopt;
    }
    faults.push_back(*p.fault);
  }
  return faults;
}

bool CheckFaultTimesOrReport(const std::string& program, const std::vector<FaultSpec>& faults,
                             const Scenario& scenario) {
  for (const FaultSpec& f : faults) {
    if (f.tick < scenario.duration_ticks()) continue;
    std::fprintf(stderr,
                 "%s: --fault %s: its time is not within the run (scenario %s lasts %g s, so a "
                 "fault must come before that)\n",
                 program.c_str(), f.text.c_str(), scenario.name.c_str(), scenario.duration_s);
    return false;
  }
  return true;
}

std::optional<std::string> ResolveBusOrReport(const std::string& program,
                                              const std::string& address) {
  const std::string text =
      (address.empty() || address == "default") ? hal_host::DefaultAddress() : address;
  const hal_host::ParsedAddress p = hal_host::ParseAddress(text);
  if (!p.ok) {
    std::fprintf(stderr, "%s: --bus: %s\n", program.c_str(), p.error.c_str());
    return std::nullopt;
  }
  return p.address.ToString();
}

std::optional<int> ParseCommandLine(CLI::App& cli, const std::string& program, int argc,
                                    char** argv) {
  // "--out=" is an empty value, not a missing one: CLI11 would report "1 required ... missing".
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() > 3 && arg.rfind("--", 0) == 0 && arg.back() == '=' &&
        arg.find('=') == arg.size() - 1 &&
        cli.get_option_no_throw(arg.substr(0, arg.size() - 1)) != nullptr) {
      std::fprintf(stderr,
                   "%s: %s: must not be empty (got '%s')\nRun with --help for the options.\n",
                   program.c_str(), arg.substr(0, arg.size() - 1).c_str(), arg.c_str());
      return kExitUsage;
    }
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\nRun with --help for the options.\n", program.c_str(), e.what());
    return kExitUsage;
  }
  return std::nullopt;
}

bool RequireOption(const std::string& program, const char* option, const std::string& value) {
  if (!value.empty()) return true;
  std::fprintf(stderr, "%s: %s is required\nRun with --help for the options.\n", program.c_str(),
               option);
  return false;
}

bool CheckOutputFile(const std::string& program, const char* option, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  const char* why = nullptr;
  if (p.has_filename() == false || fs::is_directory(p, ec)) {
    why = "is a folder, not a file";
  } else if (!fs::is_directory(dir, ec)) {
    why = "its folder does not exist";
  } else if (access(dir.c_str(), W_OK) != 0) {
    why = "its folder is not writable";
  }
  if (why == nullptr) return true;
  std::fprintf(stderr, "%s: %s %s: %s\n", program.c_str(), option, path.c_str(), why);
  return false;
}

std::string DescribeSafeState(const nlohmann::json& state) {
  if (!state.is_object()) return "nothing recorded";
  const auto number = [&](const char* key) {
    const auto it = state.find(key);
    return it != state.end() && it->is_number() ? it->get<double>() : -1.0;
  };
  char text[160];
  std::snprintf(text, sizeof text, "phase %.0f%s, %s, diagnostic 0x%02X", number("phase"),
                number("phase") == static_cast<double>(can::LaunchPhase::kSafe) ? " (safe)" : "",
                state.value("fault_latched", false) ? "fault latched" : "no fault latched",
                static_cast<unsigned>(std::max(0.0, number("diagnostic"))));
  std::string s = text;
  if (number("solenoid1_current_A") >= 0.0 && number("solenoid2_current_A") >= 0.0) {
    std::snprintf(text, sizeof text, ", solenoid currents %g / %g A", number("solenoid1_current_A"),
                  number("solenoid2_current_A"));
    s += text;
  }
  return s;
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

bool MergeJsonFile(const std::string& path, const nlohmann::json& extra, std::string& error) {
  nlohmann::json m = ReadJsonFile(path);
  if (!m.is_object()) {
    error = path + ": missing or not valid JSON";
    return false;
  }
  m.update(extra);
  return WriteFileAtomically(path, m.dump(2) + '\n', error);
}

}  // namespace dct::sil::app
