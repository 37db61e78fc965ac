#pragma once
// CAN fault confinement (ISO 11898-1:2015, clause 12): the transmit and receive error counters
// and the error state they put a node in. A hardware controller (bxCAN, FDCAN, MCAN) keeps these
// itself and a board only reads them (its ErrorCounters()); the software controllers of this
// project (the memory test double, the emulated boards) keep them with this class.
//
//   transmit error            TEC += 8          receive error             REC += 1
//   successful transmission   TEC -= 1 (to 0)   successful reception      REC -= 1 (to 0),
//                                                                         or to 127 from above
//   error active   TEC <= 127 and REC <= 127     sends active error flags
//   error passive  TEC >= 128 or REC >= 128      passive flags, waits 8 bits more between frames
//   bus off        TEC >= 256                    takes no part in the bus at all
//   recovery       bus off -> error active with both counters 0 after 128 occurrences of 11
//                  consecutive recessive bits, once the node is asked to recover
//
// Freestanding C++17, no heap.

#include <cstdint>

namespace dct::hal {

enum class CanErrorState : std::uint8_t { kErrorActive = 0, kErrorPassive = 1, kBusOff = 2 };

struct CanErrorCounters {
  std::uint16_t transmit = 0;  // TEC, 0..256 (256 means bus off)
  std::uint8_t receive = 0;    // REC, 0..255
  CanErrorState state = CanErrorState::kErrorActive;
  std::uint32_t bus_off_count = 0;  // bus-off entries since Init
};

inline constexpr std::uint16_t kCanErrorPassiveLimit = 128;  // ISO 11898-1 12.1.4
inline constexpr std::uint16_t kCanBusOffLimit = 256;
inline constexpr std::uint16_t kCanTransmitErrorStep = 8;
inline constexpr std::uint16_t kCanRecoverySequences = 128;  // of 11 recessive bits each

class CanFaultConfinement {
 public:
  void Reset() { *this = CanFaultConfinement{}; }

  void OnTransmitError() {
    if (c_.state == CanErrorState::kBusOff) return;
    const unsigned next = unsigned{c_.transmit} + kCanTransmitErrorStep;
    c_.transmit = static_cast<std::uint16_t>(next > kCanBusOffLimit ? kCanBusOffLimit : next);
    Update();
  }
  void OnTransmitSuccess() {
    if (c_.state == CanErrorState::kBusOff) return;
    if (c_.transmit > 0) --c_.transmit;
    Update();
  }
  void OnReceiveError() {
    if (c_.state == CanErrorState::kBusOff) return;
    if (c_.receive < 255U) ++c_.receive;
    Update();
  }
  void OnReceiveSuccess() {
    if (c_.state == CanErrorState::kBusOff) return;
    if (c_.receive >= kCanErrorPassiveLimit) {
      c_.receive = 127;  // 12.1.4.2 h): back to a value between 119 and 127
    } else if (c_.receive > 0) {
      --c_.receive;
    }
    Update();
  }

  // The node was asked to leave bus off (RecoverFromBusOff): it now counts recessive sequences.
  void RequestRecovery() {
    if (c_.state == CanErrorState::kBusOff) recovery_requested_ = true;
  }
  // One occurrence of 11 consecutive recessive bits seen on the bus while bus off.
  void OnRecessiveSequence() {
    if (c_.state != CanErrorState::kBusOff || !recovery_requested_) return;
    if (++recessive_sequences_ < kCanRecoverySequences) return;
    const std::uint32_t entries = c_.bus_off_count;
    c_ = CanErrorCounters{};
    c_.bus_off_count = entries;
    recessive_sequences_ = 0;
    recovery_requested_ = false;
  }

  [[nodiscard]] const CanErrorCounters& counters() const { return c_; }
  [[nodiscard]] CanErrorState state() const { return c_.state; }
  [[nodiscard]] bool recovery_requested() const { return recovery_requested_; }

 private:
  void Update() {
    if (c_.transmit >= kCanBusOffLimit) {
      c_.state = CanErrorState::kBusOff;
      ++c_.bus_off_count;
      recessive_sequences_ = 0;
      recovery_requested_ = false;
    } else if (c_.transmit >= kCanErrorPassiveLimit || c_.receive >= kCanErrorPassiveLimit) {
      c_.state = CanErrorState::kErrorPassive;
    } else {
      c_.state = CanErrorState::kErrorActive;
    }
  }

  CanErrorCounters c_{};
  std::uint16_t recessive_sequences_ = 0;
  bool recovery_requested_ = false;
};

}  // namespace dct::hal
