#pragma once
// Reading a whole replay record on the host (tests, dct-replay-dump), with the same
// RecordReader the target uses.

#include <cstdint>
#include <string>
#include <vector>

#include "dct/replay/format.hpp"
#include "dct/replay/step.hpp"

namespace dct::replay {

struct Record {
  Header header{};
  std::vector<std::uint8_t> nv;
  std::vector<Step> steps;
};

// Parses bytes; false and a message naming what is wrong (and the step) on failure.
[[nodiscard]] bool ParseRecord(const std::vector<std::uint8_t>& bytes, Record& out,
                               std::string& error);
[[nodiscard]] bool ReadRecordFile(const std::string& path, Record& out, std::string& error);

// The file bytes for a Record (header step count and trailer CRC computed): for tools and
// tests that edit a record.
[[nodiscard]] std::vector<std::uint8_t> EncodeRecord(const Record& record);
[[nodiscard]] bool WriteRecordFile(const Record& record, const std::string& path,
                                   std::string& error);

// "float", "fixed" (the names --arithmetic takes) or "unknown", and back (kUnknown for any
// other name).
[[nodiscard]] const char* ArithmeticName(Arithmetic a);
[[nodiscard]] Arithmetic ArithmeticFromName(const std::string& name);

}  // namespace dct::replay
