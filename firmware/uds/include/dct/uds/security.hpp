#pragma once
// SecurityAccess (0x27) level 1: requestSeed 0x01, sendKey 0x02. A DEVELOPMENT key, public in
// docs/diagnostics.md and no protection at all against anyone who reads it:
//   key = rotl32(seed XOR 0x54435531, 7)          (0x54435531 = "TCU1")
// Seeds are 32-bit, never 0 (a zero seed means "already unlocked", ISO 14229-1 10.4), from a
// xorshift32 generator stirred with the tick of each request. Three wrong keys in a row lock
// the level for 10 s (NRC 0x36, then 0x37 until the delay has passed); after the delay the
// attempt counter starts again at 0. Freestanding C++17.

#include <cstdint>

#include "dct/uds/protocol.hpp"

namespace dct::uds {

inline constexpr std::uint32_t kDevelopmentKeyMask = 0x54435531U;
inline constexpr std::uint8_t kMaxKeyAttempts = 3;
inline constexpr std::uint32_t kSecurityDelay_ms = 10000;

[[nodiscard]] constexpr std::uint32_t DevelopmentKey(std::uint32_t seed) {
  const std::uint32_t x = seed ^ kDevelopmentKeyMask;
  return (x << 7) | (x >> 25);
}

class SecurityAccess {
 public:
  enum class Outcome : std::uint8_t { kOk, kNrc };

  // requestSeed at now_ms: seed out (0 when already unlocked), or an NRC.
  [[nodiscard]] Outcome RequestSeed(std::uint32_t now_ms, std::uint32_t& seed, Nrc& nrc);
  // sendKey: unlocks on the right key for the last seed, or an NRC.
  [[nodiscard]] Outcome SendKey(std::uint32_t now_ms, std::uint32_t key, Nrc& nrc);
  // Session change or reset: locked again, seed forgotten (the delay timer keeps running).
  void Lock() {
    unlocked_ = false;
    seed_sent_ = false;
  }

  [[nodiscard]] bool unlocked() const { return unlocked_; }
  [[nodiscard]] std::uint8_t failed_attempts() const { return attempts_; }
  [[nodiscard]] bool delay_active(std::uint32_t now_ms) const {
    return delay_ && static_cast<std::int32_t>(now_ms - delay_until_ms_) < 0;
  }

 private:
  void ExpireDelay(std::uint32_t now_ms);

  std::uint32_t rng_ = 0x2545F491U;
  std::uint32_t seed_ = 0;
  std::uint32_t delay_until_ms_ = 0;
  std::uint8_t attempts_ = 0;
  bool seed_sent_ = false;
  bool unlocked_ = false;
  bool delay_ = false;
};

}  // namespace dct::uds
