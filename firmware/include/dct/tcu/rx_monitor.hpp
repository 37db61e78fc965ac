#pragma once
// Receive supervision: every frame the TCU acts on is checked before a single signal is used,
// in this order: length (dlc), E2E CRC and counter (catalogue E2eReceiver), physical range of
// every signal, and age (the catalogue's timeout_ms). Only a frame that passes all of them
// updates SensorInputs; the first failure of any kind is kept as the monitor's fault and the
// application latches it into the safe state.
//
// Reception time is the Poll() time (hal tick) at which the frame is drained, so ages are
// exact multiples of the 1 ms task in lockstep. "Never received" counts from Reset().
// A repeated counter is not an error (the data is simply not new: it refreshes nothing).

#include <cstdint>

#include "dct/can/e2e.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/diagnostic.hpp"
#include "dct/tcu/sensor_inputs.hpp"

namespace dct::tcu {

enum class RxMessage : std::uint8_t { kPtClutchFast = 0, kEngineStatus = 1, kVehicleStatus = 2 };
inline constexpr std::uint8_t kRxMessageCount = 3;

struct RxHealth {
  std::uint64_t last_good_us = 0;
  bool ever_good = false;
  FrameFault fault = FrameFault::kNone;  // first fault seen on this message
  std::uint32_t accepted = 0;
  std::uint32_t rejected = 0;
  std::uint32_t repeated = 0;
};

template <class A>
class RxMonitor {
 public:
  // Starts supervision at now_us (Init time): a message never seen times out from here.
  void Reset(std::uint64_t now_us);

  // One received frame. Frames of other ids are counted and ignored. Returns the fault this
  // frame caused, kNone when accepted or ignored. skipped_by_receiver: frames of this message
  // the caller dropped unchecked before this one (not lost on the bus; can::E2eReceiver).
  FrameFault Accept(const hal::CanFrame& frame, std::uint64_t now_us,
                    std::uint8_t skipped_by_receiver = 0);

  // Marks every message older than its timeout at now_us.
  void CheckTimeouts(std::uint64_t now_us);

  // The first fault of any message as a diagnostic code (0 when healthy).
  [[nodiscard]] std::uint8_t first_fault_code() const { return first_fault_code_; }
  [[nodiscard]] bool faulted() const { return first_fault_code_ != 0; }
  [[nodiscard]] const SensorInputs<A>& inputs() const { return inputs_; }
  [[nodiscard]] const RxHealth& health(RxMessage m) const {
    return health_[static_cast<std::uint8_t>(m)];
  }
  [[nodiscard]] std::uint32_t ignored_frames() const { return ignored_; }
  // Frames accepted over all messages (the sum of health(m).accepted), kept as one count so
  // the caller can tell an accepted frame by it without summing.
  [[nodiscard]] std::uint32_t accepted_frames() const { return accepted_; }

 private:
  FrameFault Fail(RxMessage m, FrameFault f);

  SensorInputs<A> inputs_{};
  can::E2eReceiver e2e_[kRxMessageCount] = {can::E2eReceiver{}, can::E2eReceiver{},
                                            can::E2eReceiver{}};
  RxHealth health_[kRxMessageCount]{};
  std::uint64_t start_us_ = 0;
  std::uint32_t ignored_ = 0;
  std::uint32_t accepted_ = 0;
  std::uint8_t first_fault_code_ = 0;
};

}  // namespace dct::tcu
