#include "dct/sil/keys.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace dct::sil {

secoc::KeyFile GenerateKeys() {
  std::random_device random;
  secoc::KeyFile keys;
  for (const can::Node node :
       {can::Node::kTcu, can::Node::kEcm, can::Node::kEsp, can::Node::kDctIo}) {
    secoc::NodeKey& k = keys.keys[keys.count++];
    k.node = node;
    std::uint8_t any = 0;
    while (any == 0) {  // an all-zero key is refused by the key file reader
      for (std::size_t i = 0; i < sizeof k.key; i += 4) {
        const std::uint32_t word = random();
        for (std::size_t b = 0; b < 4; ++b)
          k.key[i + b] = static_cast<std::uint8_t>(word >> (8 * b));
      }
      for (const std::uint8_t b : k.key) any = static_cast<std::uint8_t>(any | b);
    }
  }
  return keys;
}

std::string KeyFileText(const secoc::KeyFile& keys) {
  std::string text = "# SecOC keys of one SIL run (docs/secoc.md): node, AES-128 key\n";
  for (std::size_t i = 0; i < keys.count; ++i) {
    text += can::NodeName(keys.keys[i].node);
    text += ' ';
    char two[3];
    for (const std::uint8_t b : keys.keys[i].key) {
      std::snprintf(two, sizeof two, "%02x", b);
      text += two;
    }
    text += '\n';
  }
  return text;
}

std::optional<secoc::KeyFile> ReadKeyFile(const std::string& path, std::string& error) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    error = path + ": cannot read the key file";
    return std::nullopt;
  }
  if (!std::filesystem::is_regular_file(status)) {
    error = path + ": not a regular file";
    return std::nullopt;
  }
  if (std::filesystem::file_size(path, ec) > secoc::kMaxKeyFileBytes) {
    error = path + ": key file larger than " + std::to_string(secoc::kMaxKeyFileBytes) + " bytes";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in) {
    error = path + ": cannot read the key file";
    return std::nullopt;
  }
  const std::string text = s.str();
  secoc::KeyFile keys;
  secoc::KeyFileError e;
  if (!hal::IsOk(secoc::ParseKeyFile(text.data(), text.size(), keys, e))) {
    error =
        path + (e.line > 0 ? ": line " + std::to_string(e.line) : std::string()) + ": " + e.what;
    return std::nullopt;
  }
  return keys;
}

bool WriteKeyFile(const std::string& path, const secoc::KeyFile& keys, std::string& error) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << KeyFileText(keys);
    if (!out) {
      error = path + ": cannot write the key file";
      return false;
    }
  }
  ::chmod(path.c_str(), S_IRUSR | S_IWUSR);  // keys: the owner's only
  return true;
}

bool HasKeysFor(const secoc::KeyFile& keys, std::initializer_list<can::Node> nodes,
                std::string& missing) {
  for (const can::Node n : nodes) {
    if (keys.Find(n) == nullptr) {
      missing = can::NodeName(n);
      return false;
    }
  }
  return true;
}

}  // namespace dct::sil
