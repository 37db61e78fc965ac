// The NV key store record (dct/secoc/key_store.hpp) and the catalogue's SecOC frames
// (dct/secoc/secured_frame.hpp). Keys are generated here from a seed.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/secoc/key_store.hpp"
#include "dct/secoc/secured_frame.hpp"

namespace dct::secoc {
namespace {

KeyFile Keys(std::uint64_t seed, std::size_t n = 3) {
  std::mt19937_64 rng(seed);
  const can::Node nodes[] = {can::Node::kTcu, can::Node::kEcm, can::Node::kEsp, can::Node::kDctIo};
  KeyFile k;
  for (std::size_t i = 0; i < n; ++i) {
    k.keys[k.count].node = nodes[i];
    for (std::uint8_t& b : k.keys[k.count].key) b = static_cast<std::uint8_t>(rng());
    ++k.count;
  }
  return k;
}

bool SameKeys(const KeyFile& a, const KeyFile& b) {
  if (a.count != b.count) return false;
  for (std::size_t i = 0; i < a.count; ++i) {
    const crypto::Aes128Key* k = b.Find(a.keys[i].node);
    if (k == nullptr) return false;
    for (std::size_t j = 0; j < sizeof(crypto::Aes128Key); ++j) {
      if ((*k)[j] != a.keys[i].key[j]) return false;
    }
  }
  return true;
}

TEST(KeyStore, RoundTripsOneToFourKeys) {
  for (std::size_t n = 1; n <= kMaxKeyFileNodes; ++n) {
    const KeyFile keys = Keys(n, n);
    std::uint8_t record[kKeyStoreRecordBytes];
    ASSERT_TRUE(SerialiseKeyStore(keys, record));
    KeyFile back;
    ASSERT_EQ(ParseKeyStore(record, back), KeyStoreResult::kOk) << n;
    EXPECT_TRUE(SameKeys(keys, back)) << n;
  }
  EXPECT_EQ(kKeyStoreRecordBytes, 80U);
}

TEST(KeyStore, EveryFlippedBitAndEveryBadRecordIsRejected) {
  const KeyFile keys = Keys(7);
  std::uint8_t good[kKeyStoreRecordBytes];
  ASSERT_TRUE(SerialiseKeyStore(keys, good));
  for (std::size_t bit = 0; bit < 8 * kKeyStoreRecordBytes; ++bit) {
    std::uint8_t r[kKeyStoreRecordBytes];
    for (std::size_t i = 0; i < kKeyStoreRecordBytes; ++i) r[i] = good[i];
    r[bit / 8] = static_cast<std::uint8_t>(r[bit / 8] ^ (1U << (bit % 8)));
    KeyFile out = keys;
    EXPECT_EQ(ParseKeyStore(r, out), KeyStoreResult::kRejected) << bit;
    EXPECT_EQ(out.count, 0U) << "cleared on failure";
  }
  std::uint8_t blank[kKeyStoreRecordBytes] = {};
  KeyFile out;
  EXPECT_EQ(ParseKeyStore(blank, out), KeyStoreResult::kBlank);
  for (std::uint8_t& b : blank) b = 0xFF;
  EXPECT_EQ(ParseKeyStore(blank, out), KeyStoreResult::kBlank);
  EXPECT_FALSE(SerialiseKeyStore(KeyFile{}, blank)) << "no keys: nothing to store";
  // A node twice, and an all-zero key, even with a valid CRC.
  KeyFile twice = Keys(8, 2);
  twice.keys[1].node = twice.keys[0].node;
  std::uint8_t r[kKeyStoreRecordBytes];
  ASSERT_TRUE(SerialiseKeyStore(twice, r));
  EXPECT_EQ(ParseKeyStore(r, out), KeyStoreResult::kRejected);
  KeyFile zero = Keys(9, 2);
  for (std::uint8_t& b : zero.keys[1].key) b = 0;
  ASSERT_TRUE(SerialiseKeyStore(zero, r));
  EXPECT_EQ(ParseKeyStore(r, out), KeyStoreResult::kRejected);
}

hal::CanFrame ClassicStatus(can::E2eSender& e2e, std::uint32_t phase) {
  hal::CanFrame f;
  f.id = can::kTcuStatus.id;
  f.dlc = can::kTcuStatus.dlc;
  f.data[1] = static_cast<std::uint8_t>(phase << 4U);
  e2e.Protect(can::kTcuStatus, f);
  return f;
}

TEST(SecuredFrame, IsTwelveFdBytesAndOpensToTheClassicFrame) {
  const KeyFile keys = Keys(11);
  const crypto::Cmac tcu(*keys.Find(can::Node::kTcu));
  Transmitter tx(tcu, can::kTcuStatus.e2e_data_id);
  Receiver rx(tcu, can::kTcuStatus.e2e_data_id);
  can::E2eSender e2e;
  for (std::uint32_t n = 1; n <= 600; ++n) {  // past two wraps of the 8 freshness bits
    const hal::CanFrame classic = ClassicStatus(e2e, n % 7);
    hal::CanFrame f = classic;
    ASSERT_EQ(SecureFrame(tx, can::kTcuStatus, f), hal::Status::kOk);
    EXPECT_TRUE(f.fd);
    EXPECT_EQ(f.dlc, 12);
    EXPECT_EQ(f.data[8], static_cast<std::uint8_t>(n)) << "freshness low byte";
    ASSERT_EQ(OpenFrame(rx, can::kTcuStatus, f), Verification::kOk) << n;
    EXPECT_FALSE(f.fd);
    EXPECT_EQ(f.dlc, classic.dlc);
    for (std::size_t i = 0; i < hal::kCanFdMaxLength; ++i) EXPECT_EQ(f.data[i], classic.data[i]);
  }
  EXPECT_EQ(rx.counts().accepted, 600U);
}

TEST(SecuredFrame, RefusesWhatIsNotItsMessagesFrame) {
  const KeyFile keys = Keys(12);
  const crypto::Cmac tcu(*keys.Find(can::Node::kTcu));
  Transmitter tx(tcu, can::kTcuStatus.e2e_data_id);
  Receiver rx(tcu, can::kTcuStatus.e2e_data_id);
  can::E2eSender e2e;
  hal::CanFrame report;
  report.id = can::kTcuAdaptation.id;
  report.dlc = can::kTcuAdaptation.dlc;
  EXPECT_EQ(SecureFrame(tx, can::kTcuAdaptation, report), hal::Status::kInvalidArgument)
      << "not a secured message";
  hal::CanFrame classic = ClassicStatus(e2e, 1);
  EXPECT_EQ(OpenFrame(rx, can::kTcuStatus, classic), Verification::kWrongLength)
      << "the classic frame of a secured message is not authentic";
  hal::CanFrame f = ClassicStatus(e2e, 1);
  ASSERT_EQ(SecureFrame(tx, can::kTcuStatus, f), hal::Status::kOk);
  EXPECT_EQ(SecureFrame(tx, can::kTcuStatus, f), hal::Status::kInvalidArgument) << "twice";
  hal::CanFrame moved = f;  // the same bytes on another secured id fail its MAC
  Receiver other(tcu, can::kTcuEngineRequest.e2e_data_id);
  EXPECT_EQ(OpenFrame(other, can::kTcuEngineRequest, moved), Verification::kWrongMac);
  hal::CanFrame truncated = f;
  truncated.dlc = 8;
  EXPECT_EQ(OpenFrame(rx, can::kTcuStatus, truncated), Verification::kWrongLength);
  EXPECT_EQ(rx.counts().wrong_length, 2U);
  hal::CanFrame copy = f;
  EXPECT_EQ(OpenFrame(rx, can::kTcuStatus, copy), Verification::kOk);
  EXPECT_EQ(OpenFrame(rx, can::kTcuStatus, f), Verification::kStaleFreshness) << "replayed";
}

}  // namespace
}  // namespace dct::secoc
