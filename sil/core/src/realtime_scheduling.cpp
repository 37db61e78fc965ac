#include "dct/sil/realtime_scheduling.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace dct::sil {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

}  // namespace

nlohmann::json EnterRealtimeScheduling(const char* who) {
  nlohmann::json j = {{"policy", "SCHED_OTHER"},
                      {"priority", 0},
                      {"memory_locked", false},
                      {"warnings", nlohmann::json::array()}};
  const auto warn = [&](const std::string& what) {
    j["warnings"].push_back(what);
    std::fprintf(stderr, "%s: warning: %s\n", who, what.c_str());
  };
  if (kAddressSanitizer) {
    // Its shadow memory is terabytes of address space: locking it would exhaust memory.
    warn("mlockall skipped under AddressSanitizer: page faults may stall a period");
  } else if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    j["memory_locked"] = true;
  } else {
    warn(std::string("mlockall failed (") + std::strerror(errno) +
         "): page faults may stall a period");
  }
  sched_param param{};
  param.sched_priority = kRealtimePriority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err == 0) {
    j["policy"] = "SCHED_FIFO";
    j["priority"] = kRealtimePriority;
  } else {
    warn(std::string("SCHED_FIFO ") + std::to_string(kRealtimePriority) + " not permitted (" +
         std::strerror(err) + "): running SCHED_OTHER, other processes can delay every period");
  }
  return j;
}

}  // namespace dct::sil
