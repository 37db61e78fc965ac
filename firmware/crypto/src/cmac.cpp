// AES-CMAC (RFC 4493); see dct/crypto/cmac.hpp.

#include "dct/crypto/cmac.hpp"

namespace dct::crypto {
namespace {

constexpr std::uint8_t kRb = 0x87;  // R_128 = 0^120 || 10000111 (RFC 4493 2.3)

// Doubling in GF(2^128): shift the block left by one bit, XOR Rb into the last byte when the
// bit shifted out was 1 (RFC 4493 2.3, Generate_Subkey).
void Double(const AesBlock& in, AesBlock& out) {
  const std::uint8_t carry = static_cast<std::uint8_t>(in[0] >> 7U);
  for (std::size_t i = 0; i + 1 < kAesBlockBytes; ++i) {
    out[i] = static_cast<std::uint8_t>((in[i] << 1U) | (in[i + 1] >> 7U));
  }
  out[kAesBlockBytes - 1] =
      static_cast<std::uint8_t>((in[kAesBlockBytes - 1] << 1U) ^ (carry * kRb));
}

}  // namespace

void Cmac::SetKey(const Aes128Key& key) {
  Aes128ExpandKey(key, round_keys_);
  AesBlock l{};
  Aes128Encrypt(round_keys_, l, l);  // L = AES-K(0^128)
  Double(l, k1_);
  Double(k1_, k2_);
  for (std::uint8_t& b : l) b = 0;  // no copy of key material left on the stack
  for (std::size_t c = 0; c < 4; ++c) {
    k1_words_[c] = LoadBigEndian32(&k1_[4 * c]);
    k2_words_[c] = LoadBigEndian32(&k2_[4 * c]);
  }
}

void Cmac::LastBlockInput(const std::uint8_t* message, std::size_t length, AesWords& x) const {
  // n blocks, the last one complete only for a non-empty message of a multiple of 16 bytes.
  const std::size_t blocks = length == 0 ? 1 : (length + kAesBlockBytes - 1) / kAesBlockBytes;
  const std::size_t last_offset = (blocks - 1) * kAesBlockBytes;
  const bool last_complete = length != 0 && length % kAesBlockBytes == 0;

  for (std::uint32_t& w : x) w = 0;
  for (std::size_t offset = 0; offset < last_offset; offset += kAesBlockBytes) {
    for (std::size_t c = 0; c < 4; ++c) x[c] ^= LoadBigEndian32(&message[offset + 4 * c]);
    Aes128EncryptWords(round_keys_, x, x);
  }
  // The last block, padded with 10^i when incomplete, XOR the subkey.
  const std::size_t tail = length - last_offset;  // 0..16 bytes
  AesBlock last{};
  for (std::size_t i = 0; i < tail; ++i) last[i] = message[last_offset + i];
  if (!last_complete) last[tail] = 0x80;
  const AesWords& subkey = last_complete ? k1_words_ : k2_words_;
  for (std::size_t c = 0; c < 4; ++c) x[c] ^= LoadBigEndian32(&last[4 * c]) ^ subkey[c];
}

void Cmac::Compute(const std::uint8_t* message, std::size_t length, AesBlock& mac) const {
  AesWords x{};
  LastBlockInput(message, length, x);
  Aes128EncryptWords(round_keys_, x, x);
  for (std::size_t c = 0; c < 4; ++c) StoreBigEndian32(x[c], &mac[4 * c]);
}

std::uint32_t Cmac::ComputeFirst32(const std::uint8_t* message, std::size_t length) const {
  AesWords x{};
  LastBlockInput(message, length, x);
  return Aes128EncryptFirstWord(round_keys_, x);
}

std::uint32_t Cmac::ComputeFirst32Padded(const AesWords& padded_block) const {
  // One incomplete block: X_0 = 0, so the cipher's input is M_1 (padded) XOR K2.
  const AesWords x = {padded_block[0] ^ k2_words_[0], padded_block[1] ^ k2_words_[1],
                      padded_block[2] ^ k2_words_[2], padded_block[3] ^ k2_words_[3]};
  return Aes128EncryptFirstWord(round_keys_, x);
}

bool ConstantTimeEqual(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  std::uint8_t difference = 0;
  for (std::size_t i = 0; i < n; ++i)
    difference = static_cast<std::uint8_t>(difference | (a[i] ^ b[i]));
  return difference == 0;
}

}  // namespace dct::crypto
