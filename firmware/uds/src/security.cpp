// SecurityAccess seed / key, attempts and delay; see dct/uds/security.hpp.

#include "dct/uds/security.hpp"

namespace dct::uds {

void SecurityAccess::ExpireDelay(std::uint32_t now_ms) {
  if (delay_ && !delay_active(now_ms)) {
    delay_ = false;
    attempts_ = 0;
  }
}

SecurityAccess::Outcome SecurityAccess::RequestSeed(std::uint32_t now_ms, std::uint32_t& seed,
                                                    Nrc& nrc) {
  ExpireDelay(now_ms);
  if (delay_active(now_ms)) {
    nrc = Nrc::kRequiredTimeDelayNotExpired;
    return Outcome::kNrc;
  }
  if (unlocked_) {
    seed = 0;
    return Outcome::kOk;
  }
  constexpr std::uint32_t kGolden = 0x9E3779B9U;  // spreads the tick over all bits
  std::uint32_t x = rng_ ^ (now_ms * kGolden);
  if (x == 0) x = kGolden;
  x ^= x << 13;  // xorshift32 (Marsaglia 2003): a non-zero state never becomes 0
  x ^= x >> 17;
  x ^= x << 5;
  rng_ = x;
  seed_ = x;
  seed_sent_ = true;
  seed = x;
  return Outcome::kOk;
}

SecurityAccess::Outcome SecurityAccess::SendKey(std::uint32_t now_ms, std::uint32_t key, Nrc& nrc) {
  ExpireDelay(now_ms);
  if (delay_active(now_ms)) {
    nrc = Nrc::kRequiredTimeDelayNotExpired;
    return Outcome::kNrc;
  }
  if (!seed_sent_) {
    nrc = Nrc::kRequestSequenceError;
    return Outcome::kNrc;
  }
  seed_sent_ = false;  // one key per seed
  if (key == DevelopmentKey(seed_)) {
    unlocked_ = true;
    attempts_ = 0;
    return Outcome::kOk;
  }
  if (++attempts_ >= kMaxKeyAttempts) {
    delay_ = true;
    delay_until_ms_ = now_ms + kSecurityDelay_ms;
    nrc = Nrc::kExceededNumberOfAttempts;
    return Outcome::kNrc;
  }
  nrc = Nrc::kInvalidKey;
  return Outcome::kNrc;
}

}  // namespace dct::uds
