// Fuzz target: the redundant NV copies as the firmware finds them on flash after a reset
// (hal::RedundantNv over any flash content: two 256-byte sectors), then one write torn at a
// point the input chooses. Input: byte 0..1 the cut point, then the flash content (the rest
// erased).
// Properties: Read returns either kOk or kDataLoss; after the write is torn anywhere the reset
// device reads exactly what it read before (or still nothing); after a whole write it reads the
// new image with the next sequence number.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "dct/hal/memory/memory_flash.hpp"
#include "dct/hal/redundant_nv.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

constexpr std::size_t kSector = 256;
using Flash = dct::hal::memory::MemoryFlash<kSector, 2, 8>;
using Nv = dct::hal::RedundantNv<Flash>;
constexpr std::size_t kImage = kSector - dct::hal::kNvCopyHeaderBytes;
// Erase, image, header bytes 0..15, commit mark.
constexpr std::size_t kWriteBytes = kSector + kImage + 16 + sizeof(dct::hal::kNvCommitMark);

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using dct::hal::Status;
  dct::fuzz::FuzzInput in(data, size);
  const std::size_t cut = in.U16() % (kWriteBytes + 1U);
  Flash flash;
  for (std::size_t i = 0; i < Flash::kBytes && !in.empty(); ++i) flash.data()[i] = in.Byte();

  std::uint8_t before[kImage] = {};
  const Nv mounted(flash);
  DCT_FUZZ_CHECK(mounted.size() == kImage);
  const Status read = mounted.Read(0, before, kImage);
  DCT_FUZZ_CHECK(read == Status::kOk || read == Status::kDataLoss);
  const std::uint32_t sequence = mounted.sequence();

  std::uint8_t next[kImage] = {};
  for (std::size_t i = 0; i < kImage; ++i) next[i] = static_cast<std::uint8_t>(before[i] ^ 0x5AU);
  Nv writer(flash);
  flash.PowerLossAfter(cut);
  const Status wrote = writer.Write(0, next, kImage);
  flash.PowerOn();

  std::uint8_t after[kImage] = {};
  const Nv reset(flash);
  const Status again = reset.Read(0, after, kImage);
  if (cut < kWriteBytes) {
    DCT_FUZZ_CHECK(wrote == Status::kUnavailable);
    DCT_FUZZ_CHECK(again == read);
    if (read == Status::kOk) {
      DCT_FUZZ_CHECK(std::memcmp(after, before, kImage) == 0);
      DCT_FUZZ_CHECK(reset.sequence() == sequence);
    }
  } else {
    DCT_FUZZ_CHECK(wrote == Status::kOk);
    DCT_FUZZ_CHECK(again == Status::kOk);
    DCT_FUZZ_CHECK(std::memcmp(after, next, kImage) == 0);
    DCT_FUZZ_CHECK(reset.sequence() == (read == Status::kOk ? sequence + 1U : 1U));
  }
  return 0;
}
