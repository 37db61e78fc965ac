// Fuzz target: a replay record (hal/replay: RecordReader, the reader the Cortex-M replay board
// uses too, through replay::ParseRecord). The first input byte is a mode: bit 0 re-seals the
// trailing CRC-32 of the record that follows, so the step and event parsing is followed by an
// accepted record as often as by a CRC mismatch.
// Properties: an error is a message; an accepted record's steps respect the per-step
// capacities and hold well-formed frames, and its re-encoding parses to the same record.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dct/bytes/crc32.hpp"
#include "dct/bytes/little_endian.hpp"
#include "dct/replay_host/record_file.hpp"
#include "fuzz_check.hpp"

namespace {

bool SameRecord(const dct::replay::Record& a, const dct::replay::Record& b) {
  if (a.nv != b.nv || a.steps.size() != b.steps.size() ||
      a.header.arithmetic != b.header.arithmetic ||
      a.header.tick_period_us != b.header.tick_period_us) {
    return false;
  }
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    const dct::replay::Step& x = a.steps[i];
    const dct::replay::Step& y = b.steps[i];
    if (x.now_us != y.now_us || x.input_count != y.input_count ||
        x.output_count != y.output_count) {
      return false;
    }
    for (std::size_t k = 0; k < x.input_count; ++k) {
      if (!dct::replay::FramesEqual(x.inputs[k], y.inputs[k])) return false;
    }
    for (std::size_t k = 0; k < x.output_count; ++k) {
      if (!dct::replay::OutputsEqual(x.outputs[k], y.outputs[k])) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if ((data[0] & 1U) != 0 && bytes.size() >= 4) {
    const std::size_t at = bytes.size() - 4;
    dct::bytes::PutU32(&bytes[at], dct::bytes::Crc32Of(bytes.data(), at));
  }
  dct::replay::Record record;
  std::string error;
  if (!dct::replay::ParseRecord(bytes, record, error)) {
    DCT_FUZZ_CHECK(!error.empty());
    return 0;
  }
  DCT_FUZZ_CHECK(record.steps.size() == record.header.step_count);
  DCT_FUZZ_CHECK(record.nv.size() == record.header.nv_bytes);
  for (const dct::replay::Step& step : record.steps) {
    DCT_FUZZ_CHECK(step.input_count <= dct::replay::kMaxInputsPerStep);
    DCT_FUZZ_CHECK(step.output_count <= dct::replay::kMaxOutputsPerStep);
    for (std::size_t k = 0; k < step.input_count; ++k) {
      DCT_FUZZ_CHECK(dct::hal::IsWellFormed(step.inputs[k]));
    }
  }
  dct::replay::Record again;
  DCT_FUZZ_CHECK(dct::replay::ParseRecord(dct::replay::EncodeRecord(record), again, error));
  DCT_FUZZ_CHECK(SameRecord(record, again));
  return 0;
}
