#pragma once
// AES-CMAC (RFC 4493 = NIST SP 800-38B with AES-128): a 128-bit MAC over a message of any
// length, from one 128-bit key. Freestanding C++17, no heap.
//
//   L  = AES-K(0^128);  K1 = L << 1 (XOR 0x87 if MSB(L));  K2 = K1 << 1 (XOR 0x87 if MSB(K1))
//   M split into 16-byte blocks M_1..M_n (n = 1 for the empty message); the last block is
//   M_n XOR K1 when complete, else (M_n || 0x80 || 0...) XOR K2;
//   X_0 = 0, X_i = AES-K(X_{i-1} XOR M_i);  MAC = X_n.
//
// A message of up to 15 bytes (a SecOC frame's Data ID, payload and freshness) is one block:
// one AES encryption per MAC once the key is prepared. Checked against the four examples of
// RFC 4493 section 4 (and its subkeys) and against python3-cryptography's CMAC on random keys
// and messages of 0..100 bytes (tests/crypto).

#include <cstddef>
#include <cstdint>

#include "dct/crypto/aes128.hpp"

namespace dct::crypto {

// A prepared key: AES round keys and the two CMAC subkeys (computed once per key).
class Cmac {
 public:
  Cmac() = default;
  explicit Cmac(const Aes128Key& key) { SetKey(key); }

  void SetKey(const Aes128Key& key);

  // The full 128-bit MAC of message[0..length). `message` may be null when length is 0.
  void Compute(const std::uint8_t* message, std::size_t length, AesBlock& mac) const;

  // MAC bytes 0..3 as one big-endian word: what a MAC truncated to at most 32 bits keeps
  // (the leading bits, NIST SP 800-38B 6.2), without storing the other twelve bytes.
  [[nodiscard]] std::uint32_t ComputeFirst32(const std::uint8_t* message, std::size_t length) const;

  // The same for a message of 0..15 bytes handed over as its padded block's four big-endian
  // column words (message || 0x80 || 0..., i.e. M_1 before the K2 XOR): one AES block and no
  // byte handling, for callers that assemble the message from words anyway (SecOC).
  [[nodiscard]] std::uint32_t ComputeFirst32Padded(const AesWords& padded_block) const;

  // RFC 4493 2.3 subkeys (for the tests).
  [[nodiscard]] const AesBlock& k1() const { return k1_; }
  [[nodiscard]] const AesBlock& k2() const { return k2_; }

 private:
  // X_{n-1} XOR M_n XOR subkey: the input of the last block's cipher.
  void LastBlockInput(const std::uint8_t* message, std::size_t length, AesWords& x) const;

  Aes128RoundKeys round_keys_{};
  AesBlock k1_{};
  AesBlock k2_{};
  AesWords k1_words_{};  // the subkeys as the cipher's column words
  AesWords k2_words_{};
};

// Compares n bytes without an early exit, so the time taken does not tell how many leading
// bytes of a guessed MAC were right.
[[nodiscard]] bool ConstantTimeEqual(const std::uint8_t* a, const std::uint8_t* b, std::size_t n);

}  // namespace dct::crypto
