#pragma once
// AES-128 block encryption (FIPS-197), the forward cipher only: AES-CMAC never decrypts.
// Freestanding C++17, no heap: the expanded key is a plain 176-byte value the caller owns.
//
// Implementation: one 1 KiB "T-table" (SubBytes, ShiftRows and MixColumns of one byte folded
// into one 32-bit word) used with rotations for the other three columns, built at compile
// time from the S-box, which is itself computed from the GF(2^8) inverse and the affine map
// of FIPS-197 5.1.1. The rotations are free on Cortex-M (barrel shifter operands), so one
// table costs no more instructions than the classic four while keeping 3 KiB of flash.
// Checked against FIPS-197 Appendices A.1, B and C.1 and against python3-cryptography on
// random inputs (tests/crypto).
//
// Timing: table lookups depend on the data. The Cortex-M3/M4 have no data cache, so a lookup
// costs the same for every index there; on a host with caches this is not constant time
// (the host only uses it to test and to simulate the ECUs).

#include <cstddef>
#include <cstdint>

namespace dct::crypto {

inline constexpr std::size_t kAesBlockBytes = 16;
inline constexpr std::size_t kAes128KeyBytes = 16;
inline constexpr std::size_t kAes128Rounds = 10;

using AesBlock = std::uint8_t[kAesBlockBytes];
using Aes128Key = std::uint8_t[kAes128KeyBytes];

// The key schedule: 11 round keys of four big-endian words (FIPS-197 5.2, w[0..43]).
struct Aes128RoundKeys {
  std::uint32_t word[4 * (kAes128Rounds + 1)];
};

// FIPS-197 KeyExpansion.
void Aes128ExpandKey(const Aes128Key& key, Aes128RoundKeys& out);

// FIPS-197 Cipher: out = AES-128(key, in). `in` and `out` may be the same block.
void Aes128Encrypt(const Aes128RoundKeys& keys, const AesBlock& in, AesBlock& out);

// The state as four big-endian column words (w = b[4c] << 24 | ... | b[4c+3]), the same
// cipher without the byte loads and stores (what CMAC chains on). `in` may alias `out`.
using AesWords = std::uint32_t[4];
void Aes128EncryptWords(const Aes128RoundKeys& keys, const AesWords& in, AesWords& out);
// Column 0 of the same cipher's output only (what a MAC truncated to at most 32 bits keeps):
// the last round computes one column instead of four.
[[nodiscard]] std::uint32_t Aes128EncryptFirstWord(const Aes128RoundKeys& keys, const AesWords& in);

// Inline: called per word on the MAC path, where a call costs as much as the load.
[[nodiscard]] inline std::uint32_t LoadBigEndian32(const std::uint8_t* bytes) {
  return (std::uint32_t{bytes[0]} << 24U) | (std::uint32_t{bytes[1]} << 16U) |
         (std::uint32_t{bytes[2]} << 8U) | std::uint32_t{bytes[3]};
}
inline void StoreBigEndian32(std::uint32_t word, std::uint8_t* bytes) {
  bytes[0] = static_cast<std::uint8_t>(word >> 24U);
  bytes[1] = static_cast<std::uint8_t>(word >> 16U);
  bytes[2] = static_cast<std::uint8_t>(word >> 8U);
  bytes[3] = static_cast<std::uint8_t>(word);
}

// The S-box entry for `x` (FIPS-197 Figure 7), exposed for the tests.
[[nodiscard]] std::uint8_t AesSbox(std::uint8_t x);

}  // namespace dct::crypto
