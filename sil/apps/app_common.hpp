#pragma once
// Shared pieces of the three SIL command lines (dct-plant, dct-tcu, dct-sil).

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli11.hpp"
#include "dct/sil/faults.hpp"
#include "dct/sil/keys.hpp"
#include "dct/sil/scenario.hpp"

namespace dct::sil::app {

// Set by SIGINT / SIGTERM once InstallStopHandlers() ran.
extern std::atomic<bool> g_stop;
void InstallStopHandlers();

// The candump IFACE column for bus.log: the interface for socketcan:IFACE, "can0" otherwise.
[[nodiscard]] std::string BusLogChannel(const std::string& address);

// The folder this executable is in (to find its sibling binaries).
[[nodiscard]] std::string ExecutableDir();

// True when `path` names a regular file of at most max_bytes; else prints
// "PROGRAM: OPTION PATH: why" and returns false (so /dev/zero or a FIFO never hangs a parser).
[[nodiscard]] bool CheckInputFile(const std::string& program, const char* option,
                                  const std::string& path, std::uintmax_t max_bytes);

// A scenario file is a few hundred bytes; anything over this is not one.
constexpr std::uintmax_t kMaxScenarioBytes = std::uintmax_t{1} << 20U;

// Loads the scenario (a regular file <= kMaxScenarioBytes) or prints its error (prefixed by
// the program name) and returns empty.
[[nodiscard]] std::optional<Scenario> LoadScenarioOrReport(const std::string& program,
                                                           const std::string& path);

// Reads the --key-file (dct/sil/keys.hpp) and checks it holds a key for every node that
// authenticates its frames (TCU, ECM, ESP), or prints what is wrong and returns empty.
[[nodiscard]] std::optional<secoc::KeyFile> LoadKeysOrReport(const std::string& program,
                                                             const std::string& path);

// Parses every --fault spec or prints the first error and returns empty.
[[nodiscard]] std::optional<std::vector<FaultSpec>> ParseFaultsOrReport(
    const std::string& program, const std::vector<std::string>& specs);

// True when every fault acts within the run (its time < the scenario's duration); else
// prints which one does not and returns false: a fault that can never fire is a mistake.
[[nodiscard]] bool CheckFaultTimesOrReport(const std::string& program,
                                           const std::vector<FaultSpec>& faults,
                                           const Scenario& scenario);

// Parses the address (resolving "default") or prints the parser's error; returns empty.
[[nodiscard]] std::optional<std::string> ResolveBusOrReport(const std::string& program,
                                                            const std::string& address);

// Parses the command line. Empty: go on. Otherwise the exit code: 0 after --help (printed
// on stdout), kExitUsage for any option error (printed on stderr with the option's name).
[[nodiscard]] std::optional<int> ParseCommandLine(CLI::App& cli, const std::string& program,
                                                  int argc, char** argv);

// Prints "PROGRAM: OPTION is required" unless value is set; true when it is set.
[[nodiscard]] bool RequireOption(const std::string& program, const char* option,
                                 const std::string& value);

// True when a file can be created at `path` (its folder exists and is writable); else
// prints "PROGRAM: OPTION PATH: why" and returns false. Checked before a run starts.
[[nodiscard]] bool CheckOutputFile(const std::string& program, const char* option,
                                   const std::string& path);

// "phase 6 (safe), fault latched, diagnostic 0x11, solenoid currents 0 / 0 A" from a
// metrics "peer_lost" or "tcu_last_state" object.
[[nodiscard]] std::string DescribeSafeState(const nlohmann::json& state);

// Reads a JSON file; null when it is missing or not JSON.
[[nodiscard]] nlohmann::json ReadJsonFile(const std::string& path);

// Merges `extra` into the JSON object in `path`; false + error when it cannot.
[[nodiscard]] bool MergeJsonFile(const std::string& path, const nlohmann::json& extra,
                                 std::string& error);

}  // namespace dct::sil::app
