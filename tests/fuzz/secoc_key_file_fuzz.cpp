// Fuzz target: the per-node SecOC key file (secoc::ParseKeyFile), text from disk.
// Properties: on kOk 1..4 keys for distinct nodes, none all-zero; on an error a message and a
// line number within the text.
#include <cstddef>
#include <cstdint>

#include "dct/secoc/key_file.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dct::secoc::KeyFile keys;
  dct::secoc::KeyFileError error;
  const dct::hal::Status s =
      dct::secoc::ParseKeyFile(reinterpret_cast<const char*>(data), size, keys, error);
  if (s != dct::hal::Status::kOk) {
    DCT_FUZZ_CHECK(error.what != nullptr && error.what[0] != '\0');
    std::size_t lines = 1;
    for (std::size_t i = 0; i < size; ++i) lines += data[i] == '\n' ? 1U : 0U;
    DCT_FUZZ_CHECK(error.line <= lines);
    return 0;
  }
  DCT_FUZZ_CHECK(keys.count >= 1 && keys.count <= dct::secoc::kMaxKeyFileNodes);
  for (std::size_t i = 0; i < keys.count; ++i) {
    std::uint8_t any = 0;
    for (const std::uint8_t b : keys.keys[i].key) any = static_cast<std::uint8_t>(any | b);
    DCT_FUZZ_CHECK(any != 0);
    for (std::size_t j = 0; j < i; ++j) DCT_FUZZ_CHECK(keys.keys[j].node != keys.keys[i].node);
    DCT_FUZZ_CHECK(keys.Find(keys.keys[i].node) == &keys.keys[i].key);
  }
  return 0;
}
