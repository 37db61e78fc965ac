#pragma once
// NV storage (dct/hal/nv_storage.hpp: size, Read, Write) as two redundant copies on a flash
// device (dct/hal/nv_flash.hpp), so that a power loss during a write never loses both: the
// write goes to the copy that is not the newest, and that copy becomes valid only with its
// last programmed unit. Copy A is sector 0, copy B sector 1; each is
//
//   0   u32  magic 'DCTN' (0x4E544344, little-endian)
//   4   u32  sequence number (the newer of two valid copies has the larger, serial arithmetic)
//   8   u32  image bytes (size() = sector_size - 32)
//   12  u32  CRC-32 (dct/bytes/crc32.hpp) over bytes 0..11 and the image
//   16  8 bytes left erased
//   24  u64  commit mark 0xC0117117C0117117, programmed last, in one program unit
//   32  the image
//
// Write(offset, ...) writes a whole new copy: the bytes given, the rest copied from the
// newest copy (erased bytes when there is none), streamed through a 16-byte stack buffer, so
// no RAM image is held. Order: erase the older copy's sector, program the image, then bytes
// 0..15, then the commit mark. A copy counts only when magic, size, commit mark and CRC all
// check, so a write torn anywhere (erase, image, header, mark) leaves it invalid and the other
// copy is read. The two copies are checked once (the first Read or Write, or Mount), then the
// newest is remembered: Read costs one flash read, no CRC.
//
// Reactions (docs/controller.md): no valid copy -> Read returns kDataLoss (the firmware's Init
// then latches kCalibrationReadFailed and stays safe); a failed erase or program -> Write
// returns the device's status and the previous copy stays the one read.
// Freestanding C++17, allocation-free.

#include <cstddef>
#include <cstdint>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"
#include "dct/hal/nv_flash.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal {

inline constexpr std::uint32_t kNvCopyMagic = 0x4E544344U;  // "DCTN"
inline constexpr std::size_t kNvCopyHeaderBytes = 32;
inline constexpr std::size_t kNvCopyCommitAt = 24;
inline constexpr std::uint8_t kNvCommitMark[8] = {0x17, 0x71, 0x11, 0xC0, 0x17, 0x71, 0x11, 0xC0};

template <typename Flash>
class RedundantNv {
  static_assert(IsNvFlash<Flash>, "RedundantNv needs a flash device (dct/hal/nv_flash.hpp)");

 public:
  explicit RedundantNv(Flash& flash) : flash_(flash) {}

  // Bytes of the image: one sector less the copy header (0 when the device cannot hold two
  // copies or its program unit does not divide 8).
  [[nodiscard]] std::size_t size() const {
    if (!Usable()) return 0;
    return flash_.sector_size() - kNvCopyHeaderBytes;
  }

  // Checks both copies and remembers the newest valid one. kDataLoss when neither is valid.
  Status Mount() const {
    mounted_ = true;
    current_ = kNone;
    if (!Usable()) return Status::kFailedPrecondition;
    std::uint32_t seq[2] = {0, 0};
    const bool valid[2] = {CopyValid(0, seq[0]), CopyValid(1, seq[1])};
    if (valid[0] && valid[1]) {
      current_ = static_cast<std::int32_t>(seq[1] - seq[0]) > 0 ? 1 : 0;
    } else if (valid[0] || valid[1]) {
      current_ = valid[0] ? 0 : 1;
    }
    if (current_ != kNone) sequence_ = seq[current_];
    return current_ == kNone ? Status::kDataLoss : Status::kOk;
  }

  [[nodiscard]] Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
    if (offset > size() || length > size() - offset) return Status::kOutOfRange;
    if (!mounted_) IgnoreError(Mount());
    if (current_ == kNone) return Status::kDataLoss;
    return flash_.Read(Base(current_) + kNvCopyHeaderBytes + offset, dst, length);
  }

  [[nodiscard]] Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length) {
    if (offset > size() || length > size() - offset) return Status::kOutOfRange;
    if (!mounted_) IgnoreError(Mount());
    // Never the copy being read: a failed write (returned as is) leaves that one current.
    const int target = current_ == 0 ? 1 : 0;
    const std::uint32_t sequence = current_ == kNone ? 1U : sequence_ + 1U;
    Status s = flash_.Erase(static_cast<std::size_t>(target));
    if (!IsOk(s)) return s;
    std::uint8_t header[kNvCopyCommitAt] = {};
    bytes::PutU32(&header[0], kNvCopyMagic);
    bytes::PutU32(&header[4], sequence);
    bytes::PutU32(&header[8], static_cast<std::uint32_t>(size()));
    bytes::Crc32 crc;
    crc.Update(header, 12);
    std::uint8_t chunk[kChunkBytes] = {};
    for (std::size_t at = 0; at < size(); at += kChunkBytes) {
      const std::size_t n = size() - at < kChunkBytes ? size() - at : kChunkBytes;
      if (current_ != kNone) {
        s = flash_.Read(Base(current_) + kNvCopyHeaderBytes + at, chunk, n);
        if (!IsOk(s)) return s;
      } else {
        for (std::size_t i = 0; i < n; ++i) chunk[i] = kNvErased;
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (at + i >= offset && at + i - offset < length) chunk[i] = src[at + i - offset];
      }
      crc.Update(chunk, n);
      s = flash_.Program(Base(target) + kNvCopyHeaderBytes + at, chunk, n);
      if (!IsOk(s)) return s;
    }
    bytes::PutU32(&header[12], crc.value());
    for (std::size_t i = 16; i < kNvCopyCommitAt; ++i) header[i] = kNvErased;
    s = flash_.Program(Base(target), header, 16);
    if (!IsOk(s)) return s;
    s = flash_.Program(Base(target) + kNvCopyCommitAt, kNvCommitMark, sizeof(kNvCommitMark));
    if (!IsOk(s)) return s;
    current_ = static_cast<std::int8_t>(target);
    sequence_ = sequence;
    return Status::kOk;
  }

  // Which copy is read (0 = A, 1 = B, -1 = none) and its sequence number: for tests and
  // diagnostics.
  [[nodiscard]] int current_copy() const {
    if (!mounted_) IgnoreError(Mount());
    return current_;
  }
  [[nodiscard]] std::uint32_t sequence() const { return sequence_; }

 private:
  static constexpr std::int8_t kNone = -1;
  static constexpr std::size_t kChunkBytes = 16;

  [[nodiscard]] bool Usable() const {
    const std::size_t unit = flash_.program_size();
    return flash_.sector_count() >= 2 && unit >= 1 && unit <= 8 && 8 % unit == 0 &&
           flash_.sector_size() > kNvCopyHeaderBytes && flash_.sector_size() % 8 == 0;
  }
  [[nodiscard]] std::size_t Base(int copy) const {
    return static_cast<std::size_t>(copy) * flash_.sector_size();
  }

  bool CopyValid(int copy, std::uint32_t& sequence) const {
    std::uint8_t header[kNvCopyHeaderBytes] = {};
    if (!IsOk(flash_.Read(Base(copy), header, sizeof(header)))) return false;
    for (std::size_t i = 0; i < sizeof(kNvCommitMark); ++i) {
      if (header[kNvCopyCommitAt + i] != kNvCommitMark[i]) return false;
    }
    if (bytes::GetU32(&header[0]) != kNvCopyMagic || bytes::GetU32(&header[8]) != size()) {
      return false;
    }
    bytes::Crc32 crc;
    crc.Update(header, 12);
    std::uint8_t chunk[kChunkBytes] = {};
    for (std::size_t at = 0; at < size(); at += kChunkBytes) {
      const std::size_t n = size() - at < kChunkBytes ? size() - at : kChunkBytes;
      if (!IsOk(flash_.Read(Base(copy) + kNvCopyHeaderBytes + at, chunk, n))) return false;
      crc.Update(chunk, n);
    }
    if (crc.value() != bytes::GetU32(&header[12])) return false;
    sequence = bytes::GetU32(&header[4]);
    return true;
  }

  Flash& flash_;
  mutable bool mounted_ = false;
  mutable std::int8_t current_ = kNone;
  mutable std::uint32_t sequence_ = 0;
};

}  // namespace dct::hal
