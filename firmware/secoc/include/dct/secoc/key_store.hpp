#pragma once
// The key store: the SecOC keys a node holds, as one non-volatile record (a car's key store;
// in the SIL the TCU process writes it from the key file into the board's NV). The firmware
// reads it at Init and refuses to run without it (docs/secoc.md, "Keys").
//
// Record layout (little-endian, kKeyStoreRecordBytes bytes):
//   0   u32  magic 'DCTK' (0x4B544344)
//   4   u16  layout version (kKeyStoreVersion)
//   6   u16  number of keys n (1..kMaxKeyFileNodes)
//   8   kMaxKeyFileNodes slots of { u8 node (can::Node), u8[16] key }; slots n.. all zero
//   76  u32  CRC-32 (IEEE 802.3, as the calibration block's) over every byte before it
// A record that fails any check (magic, version, count, CRC, a node twice or not a vehicle
// node, an all-zero key, a non-zero unused slot) is rejected as a whole. Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "dct/secoc/key_file.hpp"

namespace dct::secoc {

inline constexpr std::uint32_t kKeyStoreMagic = 0x4B544344U;  // "DCTK" little-endian
inline constexpr std::uint16_t kKeyStoreVersion = 1;
inline constexpr std::size_t kKeyStoreSlotBytes = 1 + sizeof(crypto::Aes128Key);
inline constexpr std::size_t kKeyStoreRecordBytes = 8 + kMaxKeyFileNodes * kKeyStoreSlotBytes + 4;

enum class KeyStoreResult : std::uint8_t {
  kOk,
  kBlank,     // erased or never written (every byte 0x00 or 0xFF)
  kRejected,  // written, but failing a check
};

// Writes the keys of `keys` (count 1..kMaxKeyFileNodes) as a record. False when the count is
// out of range (nothing written).
bool SerialiseKeyStore(const KeyFile& keys, std::uint8_t (&out)[kKeyStoreRecordBytes]);

// Reads a record into `keys` (cleared on anything but kOk).
[[nodiscard]] KeyStoreResult ParseKeyStore(const std::uint8_t (&bytes)[kKeyStoreRecordBytes],
                                           KeyFile& keys);

}  // namespace dct::secoc
