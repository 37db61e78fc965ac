// The key store record; see dct/secoc/key_store.hpp.

#include "dct/secoc/key_store.hpp"

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"

namespace dct::secoc {
namespace {

constexpr std::size_t kSlotsAt = 8;
constexpr std::size_t kCrcAt = kKeyStoreRecordBytes - 4;

bool IsVehicleNode(std::uint8_t raw) {
  return raw == static_cast<std::uint8_t>(can::Node::kTcu) ||
         raw == static_cast<std::uint8_t>(can::Node::kEcm) ||
         raw == static_cast<std::uint8_t>(can::Node::kEsp) ||
         raw == static_cast<std::uint8_t>(can::Node::kDctIo);
}

bool AllZero(const std::uint8_t* p, std::size_t n) {
  std::uint8_t any = 0;
  for (std::size_t i = 0; i < n; ++i) any = static_cast<std::uint8_t>(any | p[i]);
  return any == 0;
}

}  // namespace

bool SerialiseKeyStore(const KeyFile& keys, std::uint8_t (&out)[kKeyStoreRecordBytes]) {
  if (keys.count == 0 || keys.count > kMaxKeyFileNodes) return false;
  for (std::uint8_t& b : out) b = 0;
  bytes::PutU32(&out[0], kKeyStoreMagic);
  bytes::PutU16(&out[4], kKeyStoreVersion);
  bytes::PutU16(&out[6], static_cast<std::uint16_t>(keys.count));
  for (std::size_t k = 0; k < keys.count; ++k) {
    std::uint8_t* slot = &out[kSlotsAt + k * kKeyStoreSlotBytes];
    slot[0] = static_cast<std::uint8_t>(keys.keys[k].node);
    for (std::size_t i = 0; i < sizeof(crypto::Aes128Key); ++i) slot[1 + i] = keys.keys[k].key[i];
  }
  bytes::PutU32(&out[kCrcAt], bytes::Crc32Of(out, kCrcAt));
  return true;
}

KeyStoreResult ParseKeyStore(const std::uint8_t (&in)[kKeyStoreRecordBytes], KeyFile& keys) {
  keys = KeyFile{};
  bool erased = true;
  for (const std::uint8_t b : in) erased = erased && (b == 0x00U || b == 0xFFU);
  if (erased) return KeyStoreResult::kBlank;
  const std::size_t count = bytes::GetU16(&in[6]);
  if (bytes::GetU32(&in[0]) != kKeyStoreMagic || bytes::GetU16(&in[4]) != kKeyStoreVersion ||
      count == 0 || count > kMaxKeyFileNodes ||
      bytes::GetU32(&in[kCrcAt]) != bytes::Crc32Of(in, kCrcAt)) {
    return KeyStoreResult::kRejected;
  }
  KeyFile parsed;
  for (std::size_t k = 0; k < kMaxKeyFileNodes; ++k) {
    const std::uint8_t* slot = &in[kSlotsAt + k * kKeyStoreSlotBytes];
    if (k >= count) {
      if (!AllZero(slot, kKeyStoreSlotBytes)) return KeyStoreResult::kRejected;
      continue;
    }
    if (!IsVehicleNode(slot[0]) || AllZero(slot + 1, sizeof(crypto::Aes128Key)) ||
        parsed.Find(static_cast<can::Node>(slot[0])) != nullptr) {
      return KeyStoreResult::kRejected;
    }
    NodeKey& nk = parsed.keys[parsed.count++];
    nk.node = static_cast<can::Node>(slot[0]);
    for (std::size_t i = 0; i < sizeof(crypto::Aes128Key); ++i) nk.key[i] = slot[1 + i];
  }
  keys = parsed;
  return KeyStoreResult::kOk;
}

}  // namespace dct::secoc
