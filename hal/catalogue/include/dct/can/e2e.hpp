#pragma once
// End-to-end protection per AUTOSAR E2E profile 01 (data ID mode "both", CRC in byte 0,
// alive counter in the low nibble of byte 1):
//   CRC = CRC-8 (poly 0x1D, SAE J1850) over Data ID low byte, Data ID high byte (never sent)
//         and the payload bytes except the CRC byte. Profile 01 chains Crc_CalculateCRC8 with
//         start value 0xFF and IsFirstCall = FALSE, so the register starts at 0x00 and the
//         profile's final XOR cancels the library's: no initial value, no final XOR.
//   Counter 0..14 (15 is never sent); the receiver classifies every reception.
// Checked against AUTOSAR's CRC-8 test vectors and profile 01 frames computed by two
// independent implementations (COVESA vsomeip e2e profile_01, autosar-e2e p01) in
// tests/can/e2e_test.cpp. Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "dct/can/spec.hpp"
#include "dct/hal/can_frame.hpp"

namespace dct::can {

inline constexpr std::uint8_t kE2eCounterModulo = 15;  // counter runs 0..14

namespace detail {
inline constexpr std::uint8_t kCrc8J1850Polynomial = 0x1D;

struct Crc8Table {
  std::uint8_t value[256];
};

// The byte-at-a-time table of the polynomial, built at compile time (256 bytes of flash):
// one lookup per byte instead of eight shift-and-XOR steps, which keeps the 10 ms task of
// the Cortex-M builds inside its instruction budget.
constexpr Crc8Table MakeCrc8Table() {
  Crc8Table t{};
  for (unsigned byte = 0; byte < 256U; ++byte) {
    unsigned crc = byte;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80U) != 0U ? ((crc << 1U) ^ kCrc8J1850Polynomial) : (crc << 1U);
      crc &= 0xFFU;
    }
    t.value[byte] = static_cast<std::uint8_t>(crc);
  }
  return t;
}
inline constexpr Crc8Table kCrc8J1850Table = MakeCrc8Table();
}  // namespace detail

// The bare CRC-8 SAE J1850 register update (poly 0x1D, no reflection) starting from `crc`,
// without the final XOR. The standard CRC-8 SAE J1850 (AUTOSAR Crc_CalculateCRC8) is
// Crc8J1850(bytes, n, 0xFF) ^ 0xFF: check value 0x4B for "123456789" (see Crc8SaeJ1850).
[[nodiscard]] constexpr std::uint8_t Crc8J1850(const std::uint8_t* bytes, std::size_t length,
                                               std::uint8_t crc = 0xFF) {
  for (std::size_t i = 0; i < length; ++i) {
    crc = detail::kCrc8J1850Table.value[crc ^ bytes[i]];
  }
  return crc;
}

// AUTOSAR Crc_CalculateCRC8 (first call): init 0xFF, final XOR 0xFF.
[[nodiscard]] constexpr std::uint8_t Crc8SaeJ1850(const std::uint8_t* bytes, std::size_t length) {
  return static_cast<std::uint8_t>(Crc8J1850(bytes, length, 0xFF) ^ 0xFFU);
}

// The profile 01 CRC for a payload whose CRC sits in byte 0 (see the file comment).
template <std::size_t N>
[[nodiscard]] constexpr std::uint8_t E2eCrc(const std::uint8_t (&data)[N], std::uint8_t dlc,
                                            std::uint16_t data_id) {
  constexpr std::uint8_t kProfile01Register = 0x00;  // 0xFF start value ^ 0xFF (IsFirstCall=FALSE)
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFU),
                                    static_cast<std::uint8_t>(data_id >> 8)};
  const std::size_t payload = dlc > hal::kCanMaxDlc ? hal::kCanMaxDlc : dlc;
  std::uint8_t crc = Crc8J1850(id_bytes, 2, kProfile01Register);
  crc = Crc8J1850(&data[1], payload > 1 ? payload - 1U : 0U, crc);
  return crc;
}

template <std::size_t N>
[[nodiscard]] constexpr std::uint8_t E2eCounter(const std::uint8_t (&data)[N]) {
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

  // skipped_by_receiver: frames of this message the receiver itself set aside unchecked since
  // the last one it checked (a newer one superseded them); they widen the allowed counter
  // jump, since the bus did not lose them.
  [[nodiscard]] constexpr E2eStatus Check(const MessageSpec& spec, const hal::CanFrame& frame,
                                          std::uint8_t skipped_by_receiver = 0) {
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
    if (delta <= max_delta_ + skipped_by_receiver) return status_ = E2eStatus::kOkSomeLost;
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
