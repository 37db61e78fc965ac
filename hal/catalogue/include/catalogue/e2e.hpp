#pragma once
// End-to-end protection in the manner of AUTOSAR E2E profile 01:
// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final XOR 0xFF) over the 16-bit Data ID
// (low byte, then high byte; never sent) and the payload bytes except the CRC byte,
// a 4-bit alive counter 0..14 (15 is never sent), and a receiver that classifies every
// reception. Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "catalogue/spec.hpp"
#include "hal/can_frame.hpp"

namespace dct::can {

inline constexpr std::uint8_t kE2eCounterModulo = 15;  // counter runs 0..14

// Plain CRC-8 SAE J1850 over a byte string; check value for "123456789" is 0x4B.
[[nodiscard]] constexpr std::uint8_t Crc8J1850(const std::uint8_t* bytes, std::size_t length,
                                               std::uint8_t crc = 0xFF) {
  for (std::size_t i = 0; i < length; ++i) {
    crc = static_cast<std::uint8_t>(crc ^ bytes[i]);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80U) ? static_cast<std::uint8_t>((crc << 1) ^ 0x1DU)
                          : static_cast<std::uint8_t>(crc << 1);
    }
  }
  return crc;
}

// The profile's CRC for a payload whose CRC sits in byte 0.
[[nodiscard]] constexpr std::uint8_t E2eCrc(const std::uint8_t (&data)[hal::kCanMaxDlc],
                                            std::uint8_t dlc, std::uint16_t data_id) {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFU),
                                    static_cast<std::uint8_t>(data_id >> 8)};
  std::uint8_t crc = Crc8J1850(id_bytes, 2);
  crc = Crc8J1850(&data[1], dlc > 1 ? static_cast<std::size_t>(dlc - 1) : 0U, crc);
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

[[nodiscard]] constexpr std::uint8_t E2eCounter(const std::uint8_t (&data)[hal::kCanMaxDlc]) {
  return static_cast<std::uint8_t>(data[1] & 0x0FU);
}

// Sender side: writes counter and CRC into a frame whose signals are already packed.
// The counter advances 0..14 and wraps.
class E2eSender {
 public:
  constexpr void Protect(const MessageSpec& spec, hal::CanFrame& frame) {
    frame.data[1] = static_cast<std::uint8_t>((frame.data[1] & 0xF0U) | counter_);
    frame.data[0] = E2eCrc(frame.data, spec.dlc, spec.e2e_data_id);
    counter_ = static_cast<std::uint8_t>((counter_ + 1U) % kE2eCounterModulo);
  }
  [[nodiscard]] constexpr std::uint8_t next_counter() const { return counter_; }

 private:
  std::uint8_t counter_ = 0;
};

enum class E2eStatus : std::uint8_t {
  kOk,             // new data, counter advanced by exactly one
  kOkSomeLost,     // new data, counter jumped by 2..max_delta (some frames lost)
  kRepeated,       // same counter as the last good frame
  kWrongSequence,  // counter jumped further than allowed
  kWrongCrc,       // CRC mismatch, bad counter value 15, or wrong length
  kNoNewData,      // nothing received in this check period
  kInitial,        // first valid frame after start or resynchronisation
};

[[nodiscard]] constexpr bool E2eStatusIsUsable(E2eStatus s) {
  return s == E2eStatus::kOk || s == E2eStatus::kOkSomeLost || s == E2eStatus::kInitial;
}

// Receiver side: one per protected message.
class E2eReceiver {
 public:
  explicit constexpr E2eReceiver(std::uint8_t max_delta_counter = 2)
      : max_delta_(max_delta_counter) {}

  [[nodiscard]] constexpr E2eStatus Check(const MessageSpec& spec, const hal::CanFrame& frame) {
    if (frame.dlc != spec.dlc || frame.data[0] != E2eCrc(frame.data, spec.dlc, spec.e2e_data_id)) {
      return status_ = E2eStatus::kWrongCrc;
    }
    const std::uint8_t counter = E2eCounter(frame.data);
    if (counter >= kE2eCounterModulo) return status_ = E2eStatus::kWrongCrc;
    if (!synced_) {
      synced_ = true;
      last_counter_ = counter;
      return status_ = E2eStatus::kInitial;
    }
    const std::uint8_t delta = static_cast<std::uint8_t>(
        (counter + kE2eCounterModulo - last_counter_) % kE2eCounterModulo);
    if (delta == 0) return status_ = E2eStatus::kRepeated;
    last_counter_ = counter;
    if (delta == 1) return status_ = E2eStatus::kOk;
    if (delta <= max_delta_) return status_ = E2eStatus::kOkSomeLost;
    return status_ = E2eStatus::kWrongSequence;
  }

  constexpr void Resynchronise() { synced_ = false; }
  [[nodiscard]] constexpr E2eStatus last_status() const { return status_; }

 private:
  std::uint8_t max_delta_;
  std::uint8_t last_counter_ = 0;
  bool synced_ = false;
  E2eStatus status_ = E2eStatus::kNoNewData;
};

}  // namespace dct::can
