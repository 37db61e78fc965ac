#pragma once
// A bounded FIFO of CAN frames in a fixed array: the receive and transmit queues of the boards'
// CAN controllers (the memory test double, the SIL board). No heap; a full queue is a returned
// status, never an overwrite. Single-threaded: a board that fills it from an ISR needs its own
// lock-free contract.

#include <cstddef>

#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal {

template <std::size_t kCapacity>
class FrameQueue {
  static_assert(kCapacity > 0, "a queue holds at least one frame");

 public:
  [[nodiscard]] Status Push(const CanFrame& frame) {
    if (count_ == kCapacity) return Status::kResourceExhausted;
    frames_[(head_ + count_) % kCapacity] = frame;
    ++count_;
    return Status::kOk;
  }
  [[nodiscard]] Status Pop(CanFrame& out) {
    if (count_ == 0) return Status::kNotFound;
    out = frames_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return Status::kOk;
  }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] static constexpr std::size_t capacity() { return kCapacity; }
  void Clear() { head_ = count_ = 0; }

 private:
  CanFrame frames_[kCapacity] = {};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace dct::hal
