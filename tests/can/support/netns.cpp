#include "netns.hpp"

#include <arpa/inet.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dct::test {

namespace {

std::string Errno(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

bool BringLoopbackUp(int fd, std::string& why) {
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return why = Errno("SIOCGIFFLAGS lo"), false;
  ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_RUNNING);
  if (ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) return why = Errno("SIOCSIFFLAGS lo up"), false;
  return true;
}

bool AddMulticastRoute(int fd, std::string& why) {
  rtentry route{};
  auto* dst = reinterpret_cast<sockaddr_in*>(&route.rt_dst);
  auto* mask = reinterpret_cast<sockaddr_in*>(&route.rt_genmask);
  dst->sin_family = AF_INET;
  mask->sin_family = AF_INET;
  inet_pton(AF_INET, "224.0.0.0", &dst->sin_addr);
  inet_pton(AF_INET, "240.0.0.0", &mask->sin_addr);
  char dev[] = "lo";
  route.rt_dev = dev;
  route.rt_flags = RTF_UP;
  if (ioctl(fd, SIOCADDRT, &route) != 0 && errno != EEXIST) {
    return why = Errno("SIOCADDRT 224.0.0.0/4 dev lo"), false;
  }
  return true;
}

bool Enter(std::string& why) {
  if (unshare(CLONE_NEWNET) != 0) {
    why = Errno("unshare(CLONE_NEWNET) not permitted here (needs root or CAP_SYS_ADMIN)");
    return false;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return why = Errno("socket"), false;
  const bool ok = BringLoopbackUp(fd, why) && AddMulticastRoute(fd, why);
  close(fd);
  return ok;
}

}  // namespace

bool EnterPrivateNetworkNamespace(std::string& why) {
  static std::string first_why;
  static const bool entered = Enter(first_why);
  why = first_why;
  return entered;
}

}  // namespace dct::test
