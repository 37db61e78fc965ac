#pragma once
// SecOC-style authentication of one PDU (AUTOSAR SWS Secure Onboard Communication, profile 1
// "24Bit-CMAC-8Bit-FV"): the sender appends the low 8 bits of a 32-bit freshness value (FV)
// and the leading 24 bits of an AES-128-CMAC; the receiver rebuilds the full FV from its
// last accepted one and checks the MAC. docs/secoc.md has the equations and the reasoning.
//
//   secured PDU  = authentic PDU (n bytes) || FV mod 2^8 (1 byte) || MAC[0..2] (3 bytes)
//   authenticated = Data ID (2 bytes, big-endian) || authentic PDU || FV (4 bytes, big-endian)
//   MAC          = AES-CMAC(key of the sending node, authenticated), first 24 bits
//
// Freshness: every sender counts 1, 2, 3 ... per PDU and never wraps (an exhausted counter
// refuses to send). A receiver accepts a PDU only when the MAC verifies for the smallest FV
// greater than its last accepted FV whose low 8 bits are the received ones, so replayed and
// reordered PDUs fail the MAC; when the MAC instead verifies for an FV at or below the last
// accepted one (within the last 256), the PDU is classified as stale. Up to 255 consecutive
// lost PDUs resynchronise by themselves; more lose synchronisation until the receiver is
// reset to the sender's value (docs/secoc.md, "Synchronisation").
//
// Freestanding C++17: no heap; one AES block per MAC for PDUs of up to 8 bytes.

#include <cstddef>
#include <cstdint>

#include "dct/crypto/cmac.hpp"
#include "dct/hal/status.hpp"

namespace dct::secoc {

inline constexpr std::size_t kTruncatedFreshnessBytes = 1;  // profile 1: 8 bits
inline constexpr std::size_t kTruncatedMacBytes = 3;        // profile 1: 24 bits
inline constexpr std::size_t kAuthenticatorBytes = kTruncatedFreshnessBytes + kTruncatedMacBytes;
inline constexpr std::uint32_t kTruncatedFreshnessModulo = 1U << (8 * kTruncatedFreshnessBytes);
inline constexpr std::size_t kMaxAuthenticPduBytes = 60;  // a 64-byte CAN FD frame
inline constexpr std::uint32_t kFreshnessMax = 0xFFFFFFFFU;

// The leading 24 bits of the CMAC over Data ID || pdu || freshness (see the file comment).
[[nodiscard]] std::uint32_t Mac24(const crypto::Cmac& key, std::uint16_t data_id,
                                  const std::uint8_t* pdu, std::size_t length,
                                  std::uint32_t freshness);

// The FV a receiver tries for a received truncated value: the smallest FV > latest whose low
// 8 bits are `truncated`. False when that exceeds kFreshnessMax (the sender cannot have sent it).
[[nodiscard]] constexpr bool NextFreshness(std::uint32_t latest, std::uint8_t truncated,
                                           std::uint32_t& full) {
  const std::uint32_t high = latest & ~(kTruncatedFreshnessModulo - 1U);
  std::uint32_t candidate = high | truncated;
  if (candidate <= latest) {
    if (high == (kFreshnessMax & ~(kTruncatedFreshnessModulo - 1U))) return false;
    candidate += kTruncatedFreshnessModulo;
  }
  full = candidate;
  return true;
}

// One per PDU a node sends.
class Transmitter {
 public:
  // `last_sent`: the FV of the last PDU sent with this key and Data ID (0: none); the next
  // PDU carries last_sent + 1. A car restores it from non-volatile memory.
  Transmitter(const crypto::Cmac& key, std::uint16_t data_id, std::uint32_t last_sent = 0)
      : key_(&key), data_id_(data_id), last_sent_(last_sent) {}

  // Writes pdu[0..length) and the authenticator into secured[0..length + 4), advancing the
  // FV. kInvalidArgument when length > kMaxAuthenticPduBytes or capacity is too small,
  // kResourceExhausted when the FV has reached kFreshnessMax (nothing is written).
  // `secured` may be `pdu` (protection in place); otherwise the two must not overlap.
  hal::Status Protect(const std::uint8_t* pdu, std::size_t length, std::uint8_t* secured,
                      std::size_t capacity);

  [[nodiscard]] std::uint32_t last_sent() const { return last_sent_; }

 private:
  const crypto::Cmac* key_;
  std::uint16_t data_id_;
  std::uint32_t last_sent_;
};

enum class Verification : std::uint8_t {
  kOk,              // MAC valid for a fresh FV: use the PDU
  kWrongLength,     // shorter than the authenticator, or longer than any secured PDU
  kWrongMac,        // no valid MAC: forged, corrupted, or out of synchronisation
  kStaleFreshness,  // a valid MAC for an FV already accepted or older: a replay or reorder
};

struct ReceiverCounts {
  std::uint32_t accepted = 0;
  std::uint32_t wrong_length = 0;
  std::uint32_t wrong_mac = 0;
  std::uint32_t stale = 0;
};

// One per PDU a node receives, holding the sending node's key.
class Receiver {
 public:
  // `latest`: the last FV accepted (0: none; the sender's first PDU carries 1).
  Receiver(const crypto::Cmac& key, std::uint16_t data_id, std::uint32_t latest = 0)
      : key_(&key), data_id_(data_id), latest_(latest) {}

  // Checks secured[0..length). On kOk the authentic PDU is secured[0..length - 4) and the FV
  // becomes the latest; on any other result nothing changes but the counts.
  [[nodiscard]] Verification Verify(const std::uint8_t* secured, std::size_t length);

  // Resynchronisation: adopt `latest` as the last accepted FV (e.g. the sender's value after
  // a reset of either side, from the freshness value manager).
  void Resynchronise(std::uint32_t latest) { latest_ = latest; }

  // A PDU that cannot be a secured PDU of this receiver by its frame alone (e.g. not the
  // frame length it is sent in): counted as wrong length.
  Verification CountWrongLength() {
    ++counts_.wrong_length;
    return Verification::kWrongLength;
  }

  [[nodiscard]] std::uint32_t latest() const { return latest_; }
  [[nodiscard]] const ReceiverCounts& counts() const { return counts_; }

 private:
  const crypto::Cmac* key_;
  std::uint16_t data_id_;
  std::uint32_t latest_;
  ReceiverCounts counts_{};
};

}  // namespace dct::secoc
