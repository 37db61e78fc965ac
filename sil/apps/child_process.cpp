#include "child_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <thread>

extern char** environ;

namespace dct::sil::app {
namespace {

constexpr auto kChildPoll = std::chrono::milliseconds(5);

int StatusCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

pid_t Spawn(const std::string& program, const std::vector<std::string>& args, std::string& error) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Own process group: a terminal's Ctrl-C reaches dct-sil only, which stops the children
  // in order (plant first, so its records are complete).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    error = "cannot start " + program + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

int PollExit(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, WNOHANG) == pid ? StatusCode(status) : -1;
}

int WaitExit(pid_t pid, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    const int code = PollExit(pid);
    if (code >= 0 || std::chrono::steady_clock::now() >= deadline) return code;
    std::this_thread::sleep_for(kChildPoll);
  }
}

int Stop(pid_t pid, int signal, std::chrono::milliseconds grace) {
  kill(pid, signal);
  kill(pid, SIGCONT);  // a stopped child would never see the signal
  const int code = WaitExit(pid, grace);
  if (code >= 0) return code;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return StatusCode(status);
}

std::string DescribeStatus(int status_code) {
  if (status_code < 128) return "exit status " + std::to_string(status_code);
  const int sig = status_code - 128;
  const char* name = strsignal(sig);
  return "killed by signal " + std::to_string(sig) +
         (name != nullptr ? std::string(" (") + name + ")" : "");
}

bool IsStopped(pid_t pid) {
  char buffer[512] = {};
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (f == nullptr) return false;
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, f);
  std::fclose(f);
  const std::string stat(buffer, n);
  const std::size_t close = stat.rfind(')');  // the name may hold spaces and parentheses
  return close != std::string::npos && close + 2 < stat.size() &&
         (stat[close + 2] == 'T' || stat[close + 2] == 't');
}

}  // namespace dct::sil::app
