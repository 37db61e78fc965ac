#pragma once
// Starting and stopping the SIL's child processes (dct-tcu, dct-plant).

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace dct::sil::app {

// Starts `program` with `args` (not including the program name); -1 + error on failure.
[[nodiscard]] pid_t Spawn(const std::string& program, const std::vector<std::string>& args,
                          std::string& error);

// The child's status code if it has exited (its exit code, or 128 + signal); -1 if not yet.
[[nodiscard]] int PollExit(pid_t pid);

// Sends `signal` (and SIGCONT, so a stopped child gets it), waits up to `grace` for the
// child, then SIGKILLs it. Returns its status code.
int Stop(pid_t pid, int signal, std::chrono::milliseconds grace);

// Waits up to `limit` for the child to exit by itself; its status code, or -1.
[[nodiscard]] int WaitExit(pid_t pid, std::chrono::milliseconds limit);

// "exit status 1" or "killed by signal 9 (Killed)".
[[nodiscard]] std::string DescribeStatus(int status_code);

// True when the process is stopped (SIGSTOP, SIGTSTP: state T in /proc/PID/stat).
[[nodiscard]] bool IsStopped(pid_t pid);

}  // namespace dct::sil::app
