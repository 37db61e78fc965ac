#pragma once
// The SIL's SecOC keys (docs/secoc.md, "Keys"): read from a key file (dct-plant, dct-tcu and
// dct-sil --key-file), or generated for one run from the operating system's random source
// and written into the run's folder as keys.txt, so the run can be repeated bit for bit
// (dct-sil --key-file RUN/keys.txt). No key is ever in the repository's code.

#include <optional>
#include <string>

#include "dct/secoc/key_file.hpp"

namespace dct::sil {

// Keys for TCU, ECM, ESP and DCT_IO from std::random_device (never all zero).
[[nodiscard]] secoc::KeyFile GenerateKeys();

// The key file text of `keys` (one "NODE <32 hex digits>" line each, a comment first).
[[nodiscard]] std::string KeyFileText(const secoc::KeyFile& keys);

// Reads and parses a key file (a regular file of at most secoc::kMaxKeyFileBytes); empty +
// error "PATH: line N: what" when it cannot.
[[nodiscard]] std::optional<secoc::KeyFile> ReadKeyFile(const std::string& path,
                                                        std::string& error);

// Writes the key file (mode 0600); false + error when it cannot.
[[nodiscard]] bool WriteKeyFile(const std::string& path, const secoc::KeyFile& keys,
                                std::string& error);

// True when `keys` holds a key for every node in `nodes`; else names the first missing one.
[[nodiscard]] bool HasKeysFor(const secoc::KeyFile& keys, std::initializer_list<can::Node> nodes,
                              std::string& missing);

}  // namespace dct::sil
