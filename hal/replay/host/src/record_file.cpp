#include "dct/replay_host/record_file.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include "dct/replay/reader.hpp"

namespace dct::replay {

namespace {
class MemorySource {
 public:
  explicit MemorySource(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  bool Read(std::uint8_t* dst, std::size_t n) {
    if (n > bytes_.size() - pos_) return false;
    if (n > 0) std::memcpy(dst, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};
}  // namespace

const char* ArithmeticName(Arithmetic a) {
  switch (a) {
    case Arithmetic::kFloat:
      return "float";
    case Arithmetic::kFixed:
      return "fixed";
    case Arithmetic::kUnknown:
      break;
  }
  return "unknown";
}

Arithmetic ArithmeticFromName(const std::string& name) {
  if (name == "float") return Arithmetic::kFloat;
  if (name == "fixed") return Arithmetic::kFixed;
  return Arithmetic::kUnknown;
}

bool ParseRecord(const std::vector<std::uint8_t>& bytes, Record& out, std::string& error) {
  MemorySource source(bytes);
  RecordReader<MemorySource> reader(source);
  std::uint8_t nv[kMaxNvBytes] = {};
  ReadError e = reader.Open(nv);
  if (e != ReadError::kNone) {
    error = std::string("replay record: ") + ReadErrorText(e);
    if (e == ReadError::kBadHeader)
      error += std::string(": ") + HeaderErrorText(reader.header_error());
    return false;
  }
  out = Record{};
  out.header = reader.header();
  out.nv.assign(nv, nv + out.header.nv_bytes);
  // The header's count is not trusted for the allocation: every step takes at least its
  // StepBegin tag, time and StepEnd tag, so the bytes left bound how many there can be.
  constexpr std::size_t kMinStepBytes = 1 + kStepBeginBytes + 1;
  const std::size_t fit = source.remaining() / kMinStepBytes;
  out.steps.reserve(out.header.step_count < fit ? out.header.step_count : fit);
  for (;;) {
    Step step;
    bool done = false;
    e = reader.Next(step, done);
    if (e != ReadError::kNone) {
      error = std::string("replay record: ") + ReadErrorText(e) + " (at step " +
              std::to_string(reader.steps_read()) + ")";
      return false;
    }
    if (done) break;
    out.steps.push_back(step);
  }
  if (source.remaining() != 0) {
    error = "replay record: " + std::to_string(source.remaining()) + " bytes after the trailer";
    return false;
  }
  return true;
}

std::vector<std::uint8_t> EncodeRecord(const Record& record) {
  Header h = record.header;
  h.step_count = static_cast<std::uint32_t>(record.steps.size());
  h.nv_bytes = static_cast<std::uint32_t>(record.nv.size());
  std::uint8_t raw[kHeaderBytes] = {};
  EncodeHeader(h, raw);
  std::vector<std::uint8_t> bytes;
  // Byte-wise appends: GCC 12 -Warray-bounds misfires on range inserts from small arrays.
  const auto append = [&bytes](const std::uint8_t* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) bytes.push_back(p[i]);
  };
  append(raw, kHeaderBytes);
  append(record.nv.data(), record.nv.size());
  for (const Step& step : record.steps) {
    std::uint8_t encoded[kMaxStepBytes] = {};
    append(encoded, EncodeStep(step, encoded));
  }
  bytes.push_back(static_cast<std::uint8_t>(Tag::kEnd));
  std::uint8_t crc[4] = {};
  PutU32(crc, Crc32Of(bytes.data(), bytes.size()));
  append(crc, sizeof(crc));
  return bytes;
}

bool WriteRecordFile(const Record& record, const std::string& path, std::string& error) {
  const std::vector<std::uint8_t> bytes = EncodeRecord(record);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    error = "replay record: cannot write '" + path + "'";
    return false;
  }
  return true;
}

bool ReadRecordFile(const std::string& path, Record& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "replay record: cannot open '" + path + "'";
    return false;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  if (!ParseRecord(bytes, out, error)) {
    error += " in '" + path + "'";
    return false;
  }
  return true;
}

}  // namespace dct::replay
