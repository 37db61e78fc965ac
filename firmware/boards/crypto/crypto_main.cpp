// dct-crypto: the firmware's AES-128 / AES-CMAC on the target, for tests/crypto's mcu test.
// Prints the MACs of RFC 4493's examples 1-4 and of one SecOC-sized message (14 bytes: Data
// ID, 8-byte payload, 4-byte freshness) so the host can check the target computes them right,
// and brackets each operation in an instruction-count window:
//   window 0  empty (the markers' own cost)
//   window 1  Cmac::SetKey (key expansion and both subkeys: once per key at start-up)
//   window 2  one AES-128 block encryption
//   window 3  one CMAC over a 14-byte frame message (one block)
//   window 4  one CMAC over 64 bytes (RFC 4493 example 4: four blocks)
//   window 5  secoc::Receiver::Verify of a secured 8-byte PDU (what a received frame costs)
// The key is RFC 4493's published test key, not a node key.

#include <cstdint>

#include "board_runtime.hpp"
#include "console.hpp"
#include "dct/crypto/aes128.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/secoc/secured_pdu.hpp"

namespace {

constexpr dct::crypto::Aes128Key kRfc4493Key = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                                0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
constexpr std::uint8_t kRfc4493Message[64] = {
    0x6b, 0xc1, 0xbe, 0xe2, 0x2e, 0x40, 0x9f, 0x96, 0xe9, 0x3d, 0x7e, 0x11, 0x73, 0x93, 0x17, 0x2a,
    0xae, 0x2d, 0x8a, 0x57, 0x1e, 0x03, 0xac, 0x9c, 0x9e, 0xb7, 0x6f, 0xac, 0x45, 0xaf, 0x8e, 0x51,
    0x30, 0xc8, 0x1c, 0x46, 0xa3, 0x5c, 0xe4, 0x11, 0xe5, 0xfb, 0xc1, 0x19, 0x1a, 0x0a, 0x52, 0xef,
    0xf6, 0x9f, 0x24, 0x45, 0xdf, 0x4f, 0x9b, 0x17, 0xad, 0x2b, 0x41, 0x7b, 0xe6, 0x6c, 0x37, 0x10};
constexpr std::uint8_t kFrameMessageBytes = 14;

std::uint32_t Word(const dct::crypto::AesBlock& b, unsigned i) {
  return (std::uint32_t{b[4 * i]} << 24U) | (std::uint32_t{b[4 * i + 1]} << 16U) |
         (std::uint32_t{b[4 * i + 2]} << 8U) | std::uint32_t{b[4 * i + 3]};
}

void PrintMac(const char* name, const dct::crypto::AesBlock& mac) {
  dct::board::Line()
      .Text(name)
      .Text(" ")
      .Hex(Word(mac, 0))
      .Text(" ")
      .Hex(Word(mac, 1))
      .Text(" ")
      .Hex(Word(mac, 2))
      .Text(" ")
      .Hex(Word(mac, 3))
      .End();
}

}  // namespace

extern "C" int dct_image_main() {
  dct::crypto::Cmac cmac;
  dct::crypto::Aes128RoundKeys rk{};
  dct::crypto::Aes128ExpandKey(kRfc4493Key, rk);
  dct::crypto::AesBlock block{};
  dct::crypto::AesBlock frame_mac{};
  dct::crypto::AesBlock long_mac{};

  dct_mark_begin();  // window 0
  dct_mark_end();
  dct_mark_begin();  // window 1
  cmac.SetKey(kRfc4493Key);
  dct_mark_end();
  dct_mark_begin();  // window 2
  dct::crypto::Aes128Encrypt(rk, block, block);
  dct_mark_end();
  dct_mark_begin();  // window 3
  cmac.Compute(kRfc4493Message, kFrameMessageBytes, frame_mac);
  dct_mark_end();
  dct_mark_begin();  // window 4
  cmac.Compute(kRfc4493Message, sizeof(kRfc4493Message), long_mac);
  dct_mark_end();

  constexpr std::uint16_t kDataId = 0x0120;
  constexpr std::size_t kPduBytes = 8;
  std::uint8_t secured[kPduBytes + dct::secoc::kAuthenticatorBytes] = {};
  dct::secoc::Transmitter tx(cmac, kDataId);
  dct::secoc::Receiver rx(cmac, kDataId);
  const dct::hal::Status sent = tx.Protect(kRfc4493Message, kPduBytes, secured, sizeof(secured));
  dct_mark_begin();  // window 5
  const dct::secoc::Verification verified = rx.Verify(secured, sizeof(secured));
  dct_mark_end();

  dct::crypto::AesBlock mac{};
  cmac.Compute(nullptr, 0, mac);
  PrintMac("cmac0", mac);
  cmac.Compute(kRfc4493Message, 16, mac);
  PrintMac("cmac16", mac);
  cmac.Compute(kRfc4493Message, 40, mac);
  PrintMac("cmac40", mac);
  PrintMac("cmac64", long_mac);
  PrintMac("cmac14", frame_mac);
  PrintMac("aes0", block);
  dct::board::Line()
      .Text("secoc ")
      .Text(sent == dct::hal::Status::kOk && verified == dct::secoc::Verification::kOk ? "ok"
                                                                                       : "FAILED")
      .End();
  dct::board::PrintStackHighWater();
  return dct::board::kExitPass;
}
