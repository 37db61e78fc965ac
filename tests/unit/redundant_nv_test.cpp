// RedundantNv (dct/hal/redundant_nv.hpp) on the in-memory flash: two copies with sequence
// numbers, and a power loss at every byte of a write never loses both.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dct/hal/memory/memory_flash.hpp"
#include "dct/hal/nv_storage.hpp"
#include "dct/hal/redundant_nv.hpp"
#include "dct/hal_host/file_flash.hpp"
#include "dct/tcu/calibration.hpp"

namespace dct::hal {
namespace {

constexpr std::size_t kSector = 512;
using Flash = memory::MemoryFlash<kSector, 2, 8>;
using Nv = RedundantNv<Flash>;
static_assert(IsNvStorage<Nv>, "RedundantNv is NV storage for the firmware's callers");
static_assert(IsNvFlash<Flash>, "MemoryFlash is a flash device");

std::vector<std::uint8_t> Image(std::uint8_t seed, std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return v;
}

std::vector<std::uint8_t> ReadAll(const Nv& nv) {
  std::vector<std::uint8_t> v(nv.size());
  EXPECT_EQ(nv.Read(0, v.data(), v.size()), Status::kOk);
  return v;
}

TEST(RedundantNv, BlankDeviceHasNoCopy) {
  Flash flash;
  const Nv nv(flash);
  EXPECT_EQ(nv.size(), kSector - kNvCopyHeaderBytes);
  std::uint8_t b = 0;
  EXPECT_EQ(nv.Read(0, &b, 1), Status::kDataLoss);
  EXPECT_EQ(nv.current_copy(), -1);
}

TEST(RedundantNv, WritesAlternateCopiesWithRisingSequence) {
  Flash flash;
  Nv nv(flash);
  for (std::uint8_t k = 1; k <= 5; ++k) {
    const auto image = Image(k, nv.size());
    ASSERT_EQ(nv.Write(0, image.data(), image.size()), Status::kOk);
    EXPECT_EQ(nv.current_copy(), (k - 1) % 2);  // A, B, A, ...
    EXPECT_EQ(nv.sequence(), k);
    const Nv remounted(flash);  // as after a reset: found again from the flash alone
    EXPECT_EQ(ReadAll(remounted), image);
    EXPECT_EQ(remounted.sequence(), k);
  }
}

TEST(RedundantNv, PartialWriteKeepsTheRestAndBoundsAreChecked) {
  Flash flash;
  Nv nv(flash);
  const auto image = Image(3, nv.size());
  ASSERT_EQ(nv.Write(0, image.data(), image.size()), Status::kOk);
  const std::uint8_t patch[3] = {0xAA, 0xBB, 0xCC};
  ASSERT_EQ(nv.Write(100, patch, sizeof(patch)), Status::kOk);
  auto expected = image;
  expected[100] = 0xAA;
  expected[101] = 0xBB;
  expected[102] = 0xCC;
  EXPECT_EQ(ReadAll(Nv(flash)), expected);
  EXPECT_EQ(nv.Write(nv.size() - 1, patch, 2), Status::kOutOfRange);
  std::uint8_t b = 0;
  EXPECT_EQ(nv.Read(nv.size(), &b, 1), Status::kOutOfRange);
}

TEST(RedundantNv, CorruptNewestCopyFallsBackToTheOlder) {
  Flash flash;
  Nv nv(flash);
  const auto older = Image(1, nv.size());
  const auto newer = Image(2, nv.size());
  ASSERT_EQ(nv.Write(0, older.data(), older.size()), Status::kOk);  // copy A, sequence 1
  ASSERT_EQ(nv.Write(0, newer.data(), newer.size()), Status::kOk);  // copy B, sequence 2
  flash.data()[kSector + kNvCopyHeaderBytes + 40] ^= 0x01U;         // one bit of B rots
  const Nv remounted(flash);
  EXPECT_EQ(remounted.current_copy(), 0);
  EXPECT_EQ(ReadAll(remounted), older);
}

// The bytes one whole-image write erases and programs: one sector, the image, bytes 0..15 of
// the header, the commit mark. (The loop below shows the count right: one byte fewer fails.)
std::size_t BytesPerWrite() {
  return kSector + (kSector - kNvCopyHeaderBytes) + 16 + sizeof(kNvCommitMark);
}

// Power lost after every possible number of bytes of the third write: the reset device reads
// the second image whole (or, once the write completed, the third), never a mix, never none.
TEST(RedundantNv, PowerLossAtEveryByteOfAWriteKeepsTheOlderCopy) {
  const std::size_t total = BytesPerWrite();
  std::size_t kept_older = 0;
  for (std::size_t cut = 0; cut <= total; ++cut) {
    Flash flash;
    Nv nv(flash);
    const auto first = Image(1, nv.size());
    const auto second = Image(2, nv.size());
    const auto third = Image(3, nv.size());
    ASSERT_EQ(nv.Write(0, first.data(), first.size()), Status::kOk);
    ASSERT_EQ(nv.Write(0, second.data(), second.size()), Status::kOk);
    flash.PowerLossAfter(cut);
    const Status s = nv.Write(0, third.data(), third.size());
    flash.PowerOn();
    const Nv after(flash);  // the reset: both copies checked again
    const auto got = ReadAll(after);
    if (cut < total) {
      EXPECT_EQ(s, Status::kUnavailable) << "cut after " << cut << " bytes";
      EXPECT_EQ(got, second) << "cut after " << cut << " of " << total << " bytes";
      EXPECT_EQ(after.sequence(), 2U);
      ++kept_older;
    } else {
      EXPECT_EQ(s, Status::kOk);
      EXPECT_EQ(got, third);
      EXPECT_EQ(after.sequence(), 3U);
    }
  }
  EXPECT_EQ(kept_older, total);  // every cut point was tried
}

// The same on the very first write: nothing valid before, nothing half-valid after.
TEST(RedundantNv, PowerLossDuringTheFirstWriteLeavesNoCopy) {
  const std::size_t total = BytesPerWrite();
  for (std::size_t cut = 0; cut < total; cut += 7) {
    Flash flash;
    Nv nv(flash);
    const auto image = Image(5, nv.size());
    flash.PowerLossAfter(cut);
    EXPECT_EQ(nv.Write(0, image.data(), image.size()), Status::kUnavailable);
    flash.PowerOn();
    std::uint8_t b = 0;
    EXPECT_EQ(Nv(flash).Read(0, &b, 1), Status::kDataLoss) << "cut after " << cut;
  }
}

TEST(RedundantNv, HoldsTheCalibrationBlockTheFirmwareReads) {
  memory::MemoryFlash<512, 2, 4> flash;
  RedundantNv<memory::MemoryFlash<512, 2, 4>> nv(flash);
  ASSERT_GE(nv.size(), tcu::kCalibrationBlockBytes);
  std::uint8_t block[tcu::kCalibrationBlockBytes] = {};
  tcu::SerialiseCalibration(tcu::DefaultCalibration(), block);
  ASSERT_EQ(nv.Write(0, block, sizeof(block)), Status::kOk);
  std::uint8_t back[tcu::kCalibrationBlockBytes] = {};
  ASSERT_EQ(nv.Read(0, back, sizeof(back)), Status::kOk);
  tcu::CalibrationBlock parsed;
  EXPECT_EQ(tcu::ParseCalibration(back, sizeof(back), parsed), tcu::Diagnostic::kNone);
}

// The host backend: the copies live in a file and are found again by a new process.
TEST(FileFlash, CopiesOutliveTheProcessAndAWrongSizedFileIsRefused) {
  const std::string path =
      ::testing::TempDir() + "/dct_nv_" + std::to_string(::getpid()) + ".flash";
  std::remove(path.c_str());
  std::vector<std::uint8_t> image;
  {
    hal_host::FileFlash flash;
    ASSERT_EQ(flash.Open(path, kSector, 2), Status::kOk) << flash.last_error();
    RedundantNv<hal_host::FileFlash> nv(flash);
    image = Image(4, nv.size());
    ASSERT_EQ(nv.Write(0, image.data(), image.size()), Status::kOk);
    ASSERT_EQ(nv.Write(0, image.data(), 8), Status::kOk);  // second copy, same bytes
  }
  hal_host::FileFlash again;
  ASSERT_EQ(again.Open(path, kSector, 2), Status::kOk) << again.last_error();
  const RedundantNv<hal_host::FileFlash> nv(again);
  std::vector<std::uint8_t> back(nv.size());
  ASSERT_EQ(nv.Read(0, back.data(), back.size()), Status::kOk);
  EXPECT_EQ(back, image);
  EXPECT_EQ(nv.sequence(), 2U);
  const std::uint8_t b = 0;
  EXPECT_EQ(again.Program(kNvCopyHeaderBytes, &b, 1), Status::kInvalidArgument);  // unit 8
  hal_host::FileFlash other;
  EXPECT_EQ(other.Open(path, kSector, 4), Status::kFailedPrecondition);
  EXPECT_NE(other.last_error().find("bytes"), std::string::npos) << other.last_error();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace dct::hal
