// Fuzz target: the SecOC MAC check (secoc::Receiver::Verify) on what arrives from the bus,
// mixed with genuine, lost, replayed and altered PDUs from a Transmitter with the same key.
// The input chooses key, Data ID, the transmitter's starting freshness value (FV) and then a
// sequence of operations:
//   0 raw bytes          1 genuine PDU, delivered    2 genuine PDU, lost
//   3 replay of an earlier genuine PDU               4 an earlier PDU with one bit flipped
//   5 receiver resynchronised to the transmitter
// Properties: Verify changes the latest FV only on kOk and then raises it to an FV with the
// received low byte for which the received MAC is right (recomputed here); the counts add up
// to the calls; a genuine PDU no more than 256 FVs ahead is accepted; a replay of an FV at most
// 255 behind the latest accepted one is classified kStaleFreshness. (A replay can still be
// accepted when its MAC happens to be right for the FV the receiver reconstructs too: the
// 2^-24 chance of a 24-bit MAC, checked by the first property, not excluded.)
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "dct/crypto/cmac.hpp"
#include "dct/secoc/secured_pdu.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

namespace secoc = dct::secoc;

constexpr std::size_t kMaxSecured = secoc::kMaxAuthenticPduBytes + secoc::kAuthenticatorBytes;

struct Sent {
  std::uint8_t bytes[kMaxSecured] = {};
  std::size_t length = 0;
  std::uint32_t freshness = 0;
};

std::uint32_t Total(const secoc::ReceiverCounts& c) {
  return c.accepted + c.wrong_length + c.wrong_mac + c.stale;
}

class Harness {
 public:
  Harness(const dct::crypto::Cmac& key, std::uint16_t data_id, std::uint32_t start)
      : key_(key), data_id_(data_id), tx_(key, data_id, start), rx_(key, data_id, start) {}

  secoc::Verification Verify(const std::uint8_t* bytes, std::size_t length) {
    const std::uint32_t before = rx_.latest();
    const secoc::Verification v = rx_.Verify(bytes, length);
    ++calls_;
    DCT_FUZZ_CHECK(Total(rx_.counts()) == calls_);
    if (v == secoc::Verification::kOk) {
      DCT_FUZZ_CHECK(rx_.latest() > before);
      const std::size_t pdu = length - secoc::kAuthenticatorBytes;
      DCT_FUZZ_CHECK(static_cast<std::uint8_t>(rx_.latest()) == bytes[pdu]);
      const std::uint32_t mac = secoc::Mac24(key_, data_id_, bytes, pdu, rx_.latest());
      DCT_FUZZ_CHECK(bytes[pdu + 1] == static_cast<std::uint8_t>(mac >> 16U) &&
                     bytes[pdu + 2] == static_cast<std::uint8_t>(mac >> 8U) &&
                     bytes[pdu + 3] == static_cast<std::uint8_t>(mac));
    } else {
      DCT_FUZZ_CHECK(rx_.latest() == before);
    }
    return v;
  }

  // A genuine PDU of the transmitter; false when its FV is exhausted.
  bool Send(dct::fuzz::FuzzInput& in, Sent& out) {
    std::uint8_t pdu[secoc::kMaxAuthenticPduBytes] = {};
    const std::size_t length = in.Byte() % (secoc::kMaxAuthenticPduBytes + 1U);
    in.Bytes(pdu, length);
    const dct::hal::Status s = tx_.Protect(pdu, length, out.bytes, sizeof(out.bytes));
    if (s == dct::hal::Status::kResourceExhausted) {
      DCT_FUZZ_CHECK(tx_.last_sent() == secoc::kFreshnessMax);
      return false;
    }
    DCT_FUZZ_CHECK(s == dct::hal::Status::kOk);
    out.length = length + secoc::kAuthenticatorBytes;
    out.freshness = tx_.last_sent();
    return true;
  }

  void Deliver(const Sent& p) {
    const std::uint32_t latest = rx_.latest();
    const secoc::Verification v = Verify(p.bytes, p.length);
    if (p.freshness > latest && p.freshness - latest <= secoc::kTruncatedFreshnessModulo) {
      DCT_FUZZ_CHECK(v == secoc::Verification::kOk);
    }
  }

  void Replay(const Sent& p) {
    const std::uint32_t latest = rx_.latest();
    const secoc::Verification v = Verify(p.bytes, p.length);
    // The FV the receiver tries is p.freshness + 256: only defined below the FV limit.
    const bool reconstructible =
        p.freshness <= secoc::kFreshnessMax - secoc::kTruncatedFreshnessModulo;
    if (p.freshness <= latest && latest - p.freshness < secoc::kTruncatedFreshnessModulo &&
        reconstructible) {
      DCT_FUZZ_CHECK(v == secoc::Verification::kStaleFreshness || v == secoc::Verification::kOk);
    }
  }

  void Resynchronise() { rx_.Resynchronise(tx_.last_sent()); }

 private:
  const dct::crypto::Cmac& key_;
  std::uint16_t data_id_;
  secoc::Transmitter tx_;
  secoc::Receiver rx_;
  std::uint32_t calls_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dct::fuzz::FuzzInput in(data, size);
  dct::crypto::Aes128Key key = {};
  in.Bytes(key, sizeof(key));
  const dct::crypto::Cmac cmac(key);
  const std::uint16_t data_id = in.U16();
  const std::uint32_t start = in.U32();
  Harness h(cmac, data_id, start);
  constexpr std::size_t kHistory = 8;
  Sent sent[kHistory];
  std::size_t sent_count = 0;
  constexpr std::size_t kMaxOperations = 256;  // bounds the time per input
  for (std::size_t n = 0; n < kMaxOperations && !in.empty(); ++n) {
    const std::uint8_t op = in.Byte() % 6U;
    if (op == 0) {
      std::uint8_t raw[kMaxSecured + 4] = {};
      const std::size_t length = in.Byte() % (sizeof(raw) + 1U);
      in.Bytes(raw, length);
      (void)h.Verify(raw, length);
    } else if (op == 1 || op == 2) {
      Sent& slot = sent[sent_count % kHistory];
      if (!h.Send(in, slot)) continue;
      ++sent_count;
      if (op == 1) h.Deliver(slot);
    } else if (op == 3 || op == 4) {
      if (sent_count == 0) continue;
      const std::size_t available = sent_count < kHistory ? sent_count : kHistory;
      Sent p = sent[in.Byte() % available];
      if (op == 3) {
        h.Replay(p);
      } else {
        const std::uint8_t bit = in.Byte();
        p.bytes[(bit / 8U) % p.length] ^= static_cast<std::uint8_t>(1U << (bit % 8U));
        (void)h.Verify(p.bytes, p.length);  // a 24-bit MAC: 1 in 2^24 forgeries pass
      }
    } else {
      h.Resynchronise();
    }
  }
  return 0;
}
