#pragma once
// In-memory HAL backends for host tests: a CAN controller with fixed-capacity receive and
// transmit queues and real acceptance filtering, a manual tick that never advances by itself
// (Pigweed's simulated clock), recording solenoid outputs, a windowed watchdog on that tick and a
// byte-array NV storage. No heap; what happens when a queue is full is a returned status (ETL
// style).

#include <cstddef>
#include <cstdint>

#include "dct/hal/acceptance_filters.hpp"
#include "dct/hal/board.hpp"
#include "dct/hal/can_controller.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/frame_queue.hpp"
#include "dct/hal/solenoid_driver.hpp"
#include "dct/hal/status.hpp"
#include "dct/hal/watchdog.hpp"

namespace dct::hal::memory {

template <std::size_t kRxCapacity = 64, std::size_t kTxCapacity = 64>
class MemoryCan {
 public:
  // --- the HAL side (what the firmware calls) ---
  [[nodiscard]] Status Send(const CanFrame& frame) {
    if (!IsWellFormed(frame)) return Status::kInvalidArgument;
    return tx_.Push(frame);
  }
  [[nodiscard]] Status Receive(CanFrame& out) { return rx_.Pop(out); }
  [[nodiscard]] Status SetAcceptanceFilter(std::uint8_t index, std::uint32_t id,
                                           std::uint32_t mask) {
    return filters_.Set(index, id, mask);
  }

  // --- the bench side (what a test or the SIL does) ---
  // Queues a frame as if the bus delivered it; filtered like a controller would (no filter
  // set = accept all). kNotFound when a filter rejected it.
  [[nodiscard]] Status Deliver(const CanFrame& frame) {
    if (!Accepts(frame.id)) {
      ++filtered_;
      return Status::kNotFound;
    }
    return rx_.Push(frame);
  }
  [[nodiscard]] Status TakeSent(CanFrame& out) { return tx_.Pop(out); }
  [[nodiscard]] std::size_t pending_received() const { return rx_.size(); }
  [[nodiscard]] std::size_t pending_sent() const { return tx_.size(); }
  [[nodiscard]] std::uint32_t filtered() const { return filtered_; }

  [[nodiscard]] bool Accepts(std::uint32_t id) const { return filters_.Accepts(id); }

 private:
  FrameQueue<kRxCapacity> rx_;
  FrameQueue<kTxCapacity> tx_;
  AcceptanceFilters filters_;
  std::uint32_t filtered_ = 0;
};

class ManualTick {
 public:
  [[nodiscard]] std::uint64_t NowUs() const { return now_us_; }
  void Set(std::uint64_t now_us) { now_us_ = now_us; }
  void Advance(std::uint64_t delta_us) { now_us_ += delta_us; }

 private:
  std::uint64_t now_us_ = 0;
};

class MemorySolenoids {
 public:
  [[nodiscard]] Status SetCurrentCommand(SolenoidChannel channel, std::uint32_t current_uA) {
    const auto i = static_cast<std::uint8_t>(channel);
    if (i >= kSolenoidChannelCount) return Status::kInvalidArgument;
    ++writes_[i];
    if (current_uA > kSolenoidCurrentMax_uA) {
      current_uA_[i] = kSolenoidCurrentMax_uA;
      return Status::kOutOfRange;
    }
    current_uA_[i] = current_uA;
    return Status::kOk;
  }
  [[nodiscard]] std::uint32_t current_uA(SolenoidChannel c) const {
    return current_uA_[static_cast<std::uint8_t>(c)];
  }
  [[nodiscard]] std::uint32_t writes(SolenoidChannel c) const {
    return writes_[static_cast<std::uint8_t>(c)];
  }

 private:
  std::uint32_t current_uA_[kSolenoidChannelCount] = {};
  std::uint32_t writes_[kSolenoidChannelCount] = {};
};

// A windowed watchdog on the manual tick: counts kicks, and counts a bite for every kick before
// the window opens or after the timeout (hal/watchdog.hpp), as a target's watchdog would reset.
// expired() says whether the timeout has run out since the last kick (or since t = 0).
class WindowedWatchdog {
 public:
  explicit WindowedWatchdog(const ManualTick& tick) : tick_(&tick) {}
  // A board assigned from another (a test resetting its board) keeps watching its own tick.
  WindowedWatchdog(const WindowedWatchdog&) = delete;
  WindowedWatchdog& operator=(const WindowedWatchdog& other) {
    last_kick_us_ = other.last_kick_us_;
    kicks_ = other.kicks_;
    bites_ = other.bites_;
    reset_cause_ = other.reset_cause_;
    return *this;
  }
  ~WindowedWatchdog() = default;

  void Kick() {
    const std::uint64_t now = tick_->NowUs();
    const std::uint64_t since = now - last_kick_us_;
    if ((kicks_ > 0 && since < kWatchdogWindowOpen_us) || since > kWatchdogTimeout_us) ++bites_;
    last_kick_us_ = now;
    ++kicks_;
  }
  [[nodiscard]] ResetCause LastResetCause() const { return reset_cause_; }

  // --- the test side ---
  void set_reset_cause(ResetCause cause) { reset_cause_ = cause; }
  [[nodiscard]] std::uint32_t kicks() const { return kicks_; }
  [[nodiscard]] std::uint32_t bites() const { return bites_; }
  [[nodiscard]] bool expired() const {
    return tick_->NowUs() - last_kick_us_ > kWatchdogTimeout_us;
  }

 private:
  const ManualTick* tick_;
  std::uint64_t last_kick_us_ = 0;
  std::uint32_t kicks_ = 0;
  std::uint32_t bites_ = 0;
  ResetCause reset_cause_ = ResetCause::kPowerOn;
};

template <std::size_t kBytes>
class MemoryNv {
 public:
  [[nodiscard]] std::size_t size() const { return kBytes; }
  [[nodiscard]] Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
    if (offset > kBytes || length > kBytes - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < length; ++i) dst[i] = bytes_[offset + i];
    return Status::kOk;
  }
  [[nodiscard]] Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length) {
    if (offset > kBytes || length > kBytes - offset) return Status::kOutOfRange;
    for (std::size_t i = 0; i < length; ++i) bytes_[offset + i] = src[i];
    return Status::kOk;
  }
  [[nodiscard]] std::uint8_t* data() { return bytes_; }

 private:
  std::uint8_t bytes_[kBytes] = {};
};

inline constexpr std::size_t kMemoryNvBytes = 1024;

struct MemoryBoard {
  MemoryCan<> can;
  ManualTick tick;
  MemorySolenoids solenoids;
  WindowedWatchdog watchdog{tick};
  MemoryNv<kMemoryNvBytes> nv;
};
static_assert(IsBoard<MemoryBoard>(), "MemoryBoard satisfies hal/board.hpp");

}  // namespace dct::hal::memory
