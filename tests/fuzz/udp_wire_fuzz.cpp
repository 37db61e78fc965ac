// Fuzz target: a UDP bus datagram as dct-tcu / dct-plant receive it (hal_host::DecodeDatagram,
// python-can's udp_multicast msgpack map). Any bytes: a WireError or a frame, never a crash.
// Property: a decoded frame encodes and decodes back to the same frame (the two sides agree).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "dct/hal_host/udp_wire.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using dct::hal_host::DecodedDatagram;
  using dct::hal_host::WireError;
  if (size > dct::hal_host::kMaxReceivedDatagram) return 0;  // the receiver's buffer size
  const DecodedDatagram d = dct::hal_host::DecodeDatagram(std::span(data, size));
  DCT_FUZZ_CHECK(dct::hal_host::ToString(d.error) != nullptr);
  if (d.error != WireError::kNone) return 0;
  DCT_FUZZ_CHECK(dct::hal::IsWellFormed(d.frame));
  const dct::hal_host::EncodedDatagram again =
      dct::hal_host::EncodeDatagram(d.frame, d.timestamp_s);
  DCT_FUZZ_CHECK(again.size < dct::hal_host::kMaxEncodedDatagram);
  const DecodedDatagram back = dct::hal_host::DecodeDatagram(std::span(again.bytes, again.size));
  DCT_FUZZ_CHECK(back.error == WireError::kNone);
  DCT_FUZZ_CHECK(back.frame.id == d.frame.id && back.frame.dlc == d.frame.dlc &&
                 back.frame.fd == d.frame.fd);
  DCT_FUZZ_CHECK(std::memcmp(back.frame.data, d.frame.data, d.frame.dlc) == 0);
  return 0;
}
