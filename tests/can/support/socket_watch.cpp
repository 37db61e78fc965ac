#include "socket_watch.hpp"

#include <arpa/inet.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace dct::test {

bool WaitFor(const std::function<bool()>& ready, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool GroupJoined(const char* group) {
  // /proc/net/igmp prints a group as the hex of its network-order bytes read as a host integer.
  char hex[9];
  std::snprintf(hex, sizeof(hex), "%08X", static_cast<unsigned>(inet_addr(group)));
  std::ifstream igmp("/proc/net/igmp");
  std::string word;
  while (igmp >> word) {
    if (word == hex) return true;
  }
  return false;
}

UdpQueues QueuesOnPort(unsigned port) {
  char want[8];
  std::snprintf(want, sizeof(want), ":%04X", port);
  UdpQueues q;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, state, queues, field;
    f >> sl >> local >> remote >> state >> queues;
    if (local.size() < 5 || local.substr(local.size() - 5) != want) continue;
    for (int i = 0; i < 7; ++i) f >> field;  // tr tm->when retrnsmt uid timeout inode ref
    f >> field >> field;                     // pointer, drops
    ++q.sockets;
    q.queued_bytes += std::stoul(queues.substr(queues.find(':') + 1), nullptr, 16);
    q.drops += std::stoul(field);
  }
  return q;
}

bool Sleeping(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string all;
  std::getline(stat, all);  // one line; the state follows the command's closing parenthesis
  const auto paren = all.rfind(')');
  return paren != std::string::npos && all.size() > paren + 2 && all[paren + 2] == 'S';
}

bool WaitUntilDrained(pid_t pid, unsigned port, std::chrono::milliseconds timeout) {
  int idle = 0;
  return WaitFor(
      [&] {
        idle = QueuesOnPort(port).queued_bytes == 0 && Sleeping(pid) ? idle + 1 : 0;
        return idle >= 2;
      },
      timeout);
}

}  // namespace dct::test
