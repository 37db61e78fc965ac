#pragma once
// Helpers for the tests that run the SIL programs: paths, running a program with a timeout
// and captured output, a private network namespace for UDP traffic.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dct/sil/keys.hpp"
#include "support/netns.hpp"

namespace dct::sil::test {

inline std::string Bin(const std::string& program) {
  return std::string(DCT_SIL_BIN_DIR) + "/" + program;
}

inline std::string Scenario(const std::string& name) {
  return std::string(DCT_SIL_SCENARIO_DIR) + "/" + name + ".toml";
}

// A fresh, empty folder in this build tree (not a shared /tmp path: two checkouts running the
// same test at once would delete each other's outputs).
inline std::string OutDir(const std::string& name) {
  const std::string dir = std::string(DCT_SIL_BIN_DIR) + "/test-out/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteScenario(const std::string& name, const std::string& text) {
  // Per process: ctest -j runs tests as parallel processes, and OutDir empties the folder.
  const std::string path =
      OutDir("scenarios_" + name + "_" + std::to_string(getpid())) + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

// A SecOC key file of keys generated for this process (the SIL programs' --key-file).
inline std::string TestKeyFile() {
  const std::string path = OutDir("keys_" + std::to_string(getpid())) + "/keys.txt";
  std::string error;
  EXPECT_TRUE(WriteKeyFile(path, GenerateKeys(), error)) << error;
  return path;
}

// The standard two-clutch launch, cut to 1 s (pedal at 0.4..0.6 s).
inline std::string ShortScenario() {
  return WriteScenario(
      "short_launch",
      "[scenario]\nname = \"short_launch\"\nduration_s = 1.0\n"
      "launch_mode = \"two_clutch\"\n[driver]\n"
      "pedal = { time_s = [0.0, 0.4, 0.6], value = [0.0, 0.0, 0.5] }\n"
      "brake_torque_Nm = { time_s = [0.0, 0.3, 0.4], value = [1500.0, 1500.0, 0.0] }\n");
}

struct Result {
  int code = -1;       // exit code, 128 + signal, or -1 when it could not start
  std::string output;  // stdout and stderr together
};

// Runs argv with stdout+stderr captured; killed (code 128+9) after `timeout`.
inline Result RunProgram(const std::vector<std::string>& args,
                         std::chrono::seconds timeout = std::chrono::seconds(120)) {
  Result r;
  const std::string log =
      testing::TempDir() + "/dct_sil_test_run_" + std::to_string(getpid()) + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr) _exit(126);
    dup2(STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) != pid) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.output = s.str();
  std::filesystem::remove(log);
  return r;
}

inline std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json Metrics(const std::string& dir) {
  std::ifstream in(dir + "/metrics.json");
  return nlohmann::json::parse(in);
}

// Moves this test process into the private network namespace of tests/can/support/netns.hpp
// (multicast routed on loopback), so UDP tests never send anything outside. False when not
// permitted.
inline bool EnterPrivateNetworkNamespace() {
  std::string why;
  return dct::test::EnterPrivateNetworkNamespace(why);
}

}  // namespace dct::sil::test
