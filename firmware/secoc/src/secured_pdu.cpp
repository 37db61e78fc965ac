// SecOC profile 1 PDUs; see dct/secoc/secured_pdu.hpp.

#include "dct/secoc/secured_pdu.hpp"

namespace dct::secoc {
namespace {

constexpr std::size_t kDataIdBytes = 2;
constexpr std::size_t kFreshnessBytes = 4;
constexpr std::size_t kMaxAuthenticatedBytes =
    kDataIdBytes + kMaxAuthenticPduBytes + kFreshnessBytes;
// The catalogue's secured PDUs (8 bytes): the authenticated message is 14 bytes, one CMAC
// block, assembled directly as words (the same bytes as the general path below).
constexpr std::size_t kWordPathPduBytes = 8;
static_assert(kDataIdBytes + kWordPathPduBytes + kFreshnessBytes < crypto::kAesBlockBytes,
              "one incomplete block");

std::uint32_t ReadMac24(const std::uint8_t* bytes) {
  return (std::uint32_t{bytes[0]} << 16U) | (std::uint32_t{bytes[1]} << 8U) |
         std::uint32_t{bytes[2]};
}

// The 24-bit MACs compared without an early exit: one XOR of the whole value, no branch per byte.
bool SameMac(std::uint32_t a, std::uint32_t b) {
  return ((a ^ b) & 0xFFFFFFU) == 0U;
}

}  // namespace

std::uint32_t Mac24(const crypto::Cmac& key, std::uint16_t data_id, const std::uint8_t* pdu,
                    std::size_t length, std::uint32_t freshness) {
  if (length == kWordPathPduBytes) {
    // Data ID (2) || pdu (8) || FV (4) || 0x80 || 0x00: the padded block as column words.
    const crypto::AesWords block = {
        (std::uint32_t{data_id} << 16U) | (std::uint32_t{pdu[0]} << 8U) | std::uint32_t{pdu[1]},
        crypto::LoadBigEndian32(&pdu[2]),
        (std::uint32_t{pdu[6]} << 24U) | (std::uint32_t{pdu[7]} << 16U) | (freshness >> 16U),
        (freshness << 16U) | 0x8000U};
    return key.ComputeFirst32Padded(block) >> 8U;
  }
  std::uint8_t message[kMaxAuthenticatedBytes];
  if (length > kMaxAuthenticPduBytes) length = kMaxAuthenticPduBytes;  // callers check first
  message[0] = static_cast<std::uint8_t>(data_id >> 8U);
  message[1] = static_cast<std::uint8_t>(data_id);
  for (std::size_t i = 0; i < length; ++i) message[kDataIdBytes + i] = pdu[i];
  crypto::StoreBigEndian32(freshness, &message[kDataIdBytes + length]);
  return key.ComputeFirst32(message, kDataIdBytes + length + kFreshnessBytes) >> 8U;
}

hal::Status Transmitter::Protect(const std::uint8_t* pdu, std::size_t length, std::uint8_t* secured,
                                 std::size_t capacity) {
  if (length > kMaxAuthenticPduBytes || capacity < length + kAuthenticatorBytes) {
    return hal::Status::kInvalidArgument;
  }
  if (last_sent_ == kFreshnessMax) return hal::Status::kResourceExhausted;
  const std::uint32_t freshness = last_sent_ + 1U;
  const std::uint32_t mac = Mac24(*key_, data_id_, pdu, length, freshness);
  if (secured != pdu) {  // SecureFrame protects the frame's bytes in place
    for (std::size_t i = 0; i < length; ++i) secured[i] = pdu[i];
  }
  secured[length] = static_cast<std::uint8_t>(freshness);
  secured[length + 1] = static_cast<std::uint8_t>(mac >> 16U);
  secured[length + 2] = static_cast<std::uint8_t>(mac >> 8U);
  secured[length + 3] = static_cast<std::uint8_t>(mac);
  last_sent_ = freshness;
  return hal::Status::kOk;
}

Verification Receiver::Verify(const std::uint8_t* secured, std::size_t length) {
  if (length < kAuthenticatorBytes || length > kMaxAuthenticPduBytes + kAuthenticatorBytes) {
    ++counts_.wrong_length;
    return Verification::kWrongLength;
  }
  const std::size_t pdu_length = length - kAuthenticatorBytes;
  const std::uint8_t truncated = secured[pdu_length];
  const std::uint32_t received_mac = ReadMac24(&secured[pdu_length + 1]);
  std::uint32_t freshness = 0;
  if (NextFreshness(latest_, truncated, freshness) &&
      SameMac(Mac24(*key_, data_id_, secured, pdu_length, freshness), received_mac)) {
    latest_ = freshness;
    ++counts_.accepted;
    return Verification::kOk;
  }
  // Not fresh-and-valid. A second MAC, only on this path, tells a replay or reorder (genuine
  // MAC for one of the last 256 FVs accepted or skipped) from a forgery.
  const std::uint32_t stale = freshness - kTruncatedFreshnessModulo;
  if (freshness > latest_ && stale <= latest_ && stale != 0 &&
      SameMac(Mac24(*key_, data_id_, secured, pdu_length, stale), received_mac)) {
    ++counts_.stale;
    return Verification::kStaleFreshness;
  }
  ++counts_.wrong_mac;
  return Verification::kWrongMac;
}

}  // namespace dct::secoc
