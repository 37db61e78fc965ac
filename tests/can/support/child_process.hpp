#pragma once
// A child process for tests (a python-can peer, a converter): argv, optional stdin text,
// stdout read line by line with a timeout, killed if still running at destruction.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace dct::test {

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  // Starts argv[0] (a path) with argv; stderr is merged into stdout.
  bool Start(const std::vector<std::string>& argv, std::string& why);
  // One line of output without the newline; false on timeout or end of output.
  bool ReadLine(std::string& line, std::chrono::milliseconds timeout);
  // Everything until end of output (or the timeout).
  std::string ReadAll(std::chrono::milliseconds timeout);
  void Signal(int signal_number);
  // Exit status (0..255), 128+signal when killed, -1 on timeout.
  int Wait(std::chrono::milliseconds timeout);
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
  bool reaped_ = false;
};

// Runs argv to completion; returns its exit status and output.
int RunProcess(const std::vector<std::string>& argv, std::string& output,
               std::chrono::milliseconds timeout);

}  // namespace dct::test
