#pragma once
// The recovery strategy after a CAN bus off (docs/porting.md, "CAN controller"): the node does
// not leave bus off by itself (a controller with automatic recovery has it switched off, e.g.
// bxCAN ABOM = 0), the firmware asks for it, first quickly, then slowly, so that a node with a
// permanent fault (a broken transceiver, a short) does not destroy every other node's traffic
// with its error frames:
//
//   bus off entered          remember the time; nothing is sent
//   fast recoveries          the first kCanFastRecoveries bus offs: ask after 10 ms
//   slow recoveries          every later one: ask after 1000 ms
//   back to error active     the controller has seen 128 x 11 recessive bits (ISO 11898-1 12.1.4)
//
// (AUTOSAR CanSM's two-level bus-off recovery, CANSM_BOR_TIME_L1 / L2 and the L1-to-L2 counter;
// the values are assumed, because a 10 ms retry costs the bus at most 1 % of its time in error
// frames and the 1 s level is where a node that keeps failing gives up.) The bus-off counter is
// the controller's (CanErrorCounters::bus_off_count since Init). What the TCU does meanwhile is
// its receive monitors' business: no frame arrives, PT_CLUTCH_FAST times out after its 10 ms and
// the clutches open (docs/controller.md, "CAN bus off").
//
// Freestanding C++17, no heap, no clock of its own: Step gets the board tick.

#include <cstdint>

#include "dct/hal/can_fault_confinement.hpp"

namespace dct::hal {

inline constexpr std::uint32_t kCanFastRecoveries = 5;
inline constexpr std::uint64_t kCanFastRecoveryDelay_us = 10'000;
inline constexpr std::uint64_t kCanSlowRecoveryDelay_us = 1'000'000;

class CanBusOffRecovery {
 public:
  // Once per run with the controller's counters; true when recovery is to be requested now
  // (call the controller's RecoverFromBusOff). Asks once per bus-off entry.
  [[nodiscard]] bool Step(std::uint64_t now_us, const CanErrorCounters& c) {
    if (c.state != CanErrorState::kBusOff) {
      in_bus_off_ = false;
      return false;
    }
    if (!in_bus_off_ || c.bus_off_count != entry_) {  // a new bus off
      in_bus_off_ = true;
      entry_ = c.bus_off_count;
      since_us_ = now_us;
      asked_ = false;
    }
    if (asked_ || now_us - since_us_ < DelayFor(entry_)) return false;
    asked_ = true;
    ++requests_;
    return true;
  }

  // The wait before asking, for the n-th bus off since Init (1-based).
  [[nodiscard]] static constexpr std::uint64_t DelayFor(std::uint32_t n) {
    return n <= kCanFastRecoveries ? kCanFastRecoveryDelay_us : kCanSlowRecoveryDelay_us;
  }
  [[nodiscard]] std::uint32_t requests() const { return requests_; }

 private:
  bool in_bus_off_ = false;
  bool asked_ = false;
  std::uint32_t entry_ = 0;
  std::uint64_t since_us_ = 0;
  std::uint32_t requests_ = 0;
};

}  // namespace dct::hal
