// Fuzz target: one line of a candump -l log (hal_host::ParseCandumpLine, what the bus.log
// readers and the tests use). Any bytes: a frame or a message naming what is wrong.
// Property: a parsed frame formats back to a line that parses to the same frame.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "dct/hal_host/candump_log.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const dct::hal_host::ParsedCandumpLine p = dct::hal_host::ParseCandumpLine(line);
  if (!p.ok) {
    DCT_FUZZ_CHECK(!p.error.empty());
    return 0;
  }
  const dct::hal::CanFrame& f = p.record.frame;
  DCT_FUZZ_CHECK(dct::hal::IsWellFormed(f));
  DCT_FUZZ_CHECK(f.timestamp_us == p.record.timestamp_us);
  DCT_FUZZ_CHECK(!p.record.iface.empty());
  // The writer only takes an interface column without blanks or ()#: use one when the parsed
  // one has them (the reader is more lenient than the writer).
  const std::string iface =
      p.record.iface.find_first_of(" \t()#") == std::string::npos ? p.record.iface : "can0";
  const std::string again = dct::hal_host::FormatCandumpLine(p.record.timestamp_us, iface, f);
  const dct::hal_host::ParsedCandumpLine q = dct::hal_host::ParseCandumpLine(again);
  DCT_FUZZ_CHECK(q.ok);
  DCT_FUZZ_CHECK(q.record.timestamp_us == p.record.timestamp_us);
  DCT_FUZZ_CHECK(q.record.frame.id == f.id && q.record.frame.dlc == f.dlc &&
                 q.record.frame.fd == f.fd);
  DCT_FUZZ_CHECK(std::memcmp(q.record.frame.data, f.data, f.dlc) == 0);
  return 0;
}
