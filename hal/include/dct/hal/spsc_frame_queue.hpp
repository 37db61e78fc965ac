#pragma once
// The hand-over of received CAN frames from the controller's receive interrupt to the 1 ms task
// (docs/porting.md, "CAN controller"): a bounded single-producer single-consumer ring, lock-free
// and wait-free on both sides. The ISR is the only caller of Push, the task the only caller of
// Pop; neither disables interrupts or waits for the other.
//
//   capacity     kCapacity frames (a power of two), fixed at compile time, no heap
//   full         Push refuses the frame and counts it (overflows()): the newest frame is the one
//                lost, never one the task may be reading; the task sees the count and the
//                receive monitors see the missing frame (timeout, E2E counter jump)
//   ordering     head_ and tail_ are 32-bit atomics that only their own side writes: the
//                producer writes the slot, then publishes tail_ with release; the consumer reads
//                tail_ with acquire, copies the slot, then frees it by publishing head_ with
//                release (on a Cortex-M3/M4 a 32-bit aligned load or store is single-copy atomic
//                and std::atomic of it is lock-free; the fences are DMB)
//   counters     free-running uint32 indices: wrap-around is harmless since kCapacity divides
//                2^32
//
// Freestanding C++17 (<atomic> is a freestanding header).

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal {

template <std::size_t kCapacity>
class SpscFrameQueue {
  static_assert(kCapacity >= 2 && kCapacity <= (std::size_t{1} << 16) &&
                    (kCapacity & (kCapacity - 1U)) == 0,
                "a power of two between 2 and 65536 frames");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the hand-over must not lock");

 public:
  // Producer side (the receive ISR).
  [[nodiscard]] Status Push(const CanFrame& frame) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);  // only we write it
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    if (tail - head == kCapacity) {
      overflows_.store(overflows_.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
      return Status::kResourceExhausted;
    }
    frames_[tail & kMask] = frame;
    tail_.store(tail + 1U, std::memory_order_release);
    return Status::kOk;
  }

  // Consumer side (the task).
  [[nodiscard]] Status Pop(CanFrame& out) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);  // only we write it
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    if (head == tail) return Status::kNotFound;
    out = frames_[head & kMask];
    head_.store(head + 1U, std::memory_order_release);
    return Status::kOk;
  }

  // Either side: a snapshot (exact only on the side that is not running concurrently).
  [[nodiscard]] std::size_t size() const {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::uint32_t overflows() const {
    return overflows_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] static constexpr std::size_t capacity() { return kCapacity; }

 private:
  static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(kCapacity - 1U);
  CanFrame frames_[kCapacity] = {};
  std::atomic<std::uint32_t> head_{0};       // next slot to read; written by the consumer only
  std::atomic<std::uint32_t> tail_{0};       // next slot to write; written by the producer only
  std::atomic<std::uint32_t> overflows_{0};  // written by the producer only
};

}  // namespace dct::hal
