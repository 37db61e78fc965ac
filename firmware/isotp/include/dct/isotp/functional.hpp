#pragma once
// The functional request channel (0x7DF): ISO 15765-2 allows only single frames on a
// functionally addressed N_AI (9.2: no segmentation for 1-to-n communication), so this is a
// one-message slot filled by a valid SF; every other frame is ignored and counted. A newer SF
// replaces one not yet taken. Freestanding C++17, allocation-free.

#include <cstddef>
#include <cstdint>

#include "dct/isotp/pdu.hpp"

namespace dct::isotp {

class FunctionalReceiver {
 public:
  void OnFrame(const std::uint8_t* payload, std::size_t length) {
    Pdu pdu;
    if (Parse(payload, length, pdu) != ParseError::kNone || pdu.type != PciType::kSingle) {
      if (ignored_ != 0xFFFFU) ++ignored_;
      return;
    }
    for (std::size_t i = 0; i < pdu.data_length; ++i) buf_[i] = pdu.data[i];
    length_ = static_cast<std::uint8_t>(pdu.data_length);
    has_message_ = true;
  }
  [[nodiscard]] bool has_message() const { return has_message_; }
  [[nodiscard]] const std::uint8_t* message() const { return buf_; }
  [[nodiscard]] std::size_t message_length() const { return has_message_ ? length_ : 0; }
  void Release() { has_message_ = false; }
  void Reset() { has_message_ = false; }
  [[nodiscard]] std::uint16_t ignored() const { return ignored_; }

 private:
  std::uint8_t buf_[kSingleFrameMaxBytes] = {};
  std::uint8_t length_ = 0;
  bool has_message_ = false;
  std::uint16_t ignored_ = 0;
};

}  // namespace dct::isotp
