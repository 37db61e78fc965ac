#pragma once
// The host Board the firmware runs on in the SIL (hal/include/dct/hal/board.hpp says what a Board
// is). Nothing here touches a socket or a clock: the TCU runner (dct/sil/tcu_runner.hpp) fills
// the CAN receive queue with the frames of a tick, sets the tick, calls Poll(), then takes the
// frames the firmware sent (plus TCU_SOLENOID_CMD packed from the solenoid commands) off the
// board.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dct/can/e2e.hpp"
#include "dct/hal/acceptance_filters.hpp"
#include "dct/hal/board.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/frame_queue.hpp"
#include "dct/hal/solenoid_driver.hpp"
#include "dct/hal/status.hpp"
#include "dct/hal/watchdog.hpp"

namespace dct::sil {

// CAN controller: a bounded receive FIFO the bench fills, and an outbox the bench drains.
class SilCan {
 public:
  static constexpr std::size_t kRxCapacity = 32;  // frames; a tick carries 3
  static constexpr std::size_t kTxCapacity = 32;

  hal::Status Send(const hal::CanFrame& frame);
  hal::Status Receive(hal::CanFrame& out);
  hal::Status SetAcceptanceFilter(std::uint8_t index, std::uint32_t id, std::uint32_t mask);

  // Bench side. Push applies the acceptance filters (none set = accept all); false when the
  // frame was filtered or the FIFO was full (counted).
  bool Push(const hal::CanFrame& frame);
  std::vector<hal::CanFrame>& outbox() { return tx_; }
  [[nodiscard]] std::uint64_t rx_overflow() const { return rx_overflow_; }
  [[nodiscard]] std::uint64_t tx_overflow() const { return tx_overflow_; }

 private:
  hal::FrameQueue<kRxCapacity> rx_;
  std::vector<hal::CanFrame> tx_;
  hal::AcceptanceFilters filters_;
  std::uint64_t rx_overflow_ = 0;
  std::uint64_t tx_overflow_ = 0;
};

// Simulated time in lockstep (1000 us per tick), monotonic elapsed time in real time.
class SilTick {
 public:
  [[nodiscard]] std::uint64_t NowUs() const { return now_us_; }
  void Set(std::uint64_t now_us) { now_us_ = now_us > now_us_ ? now_us : now_us_; }

 private:
  std::uint64_t now_us_ = 0;
};

// The smart solenoid driver's CAN side: holds the latest commands; PackFrame turns them into
// TCU_SOLENOID_CMD (E2E protected) once per tick in which the firmware set a command.
class SilSolenoids {
 public:
  hal::Status SetCurrentCommand(hal::SolenoidChannel channel, std::uint32_t current_uA);
  // True (frame written) when a command was set since the last call.
  bool PackFrame(hal::CanFrame& frame);
  [[nodiscard]] std::uint32_t command_uA(hal::SolenoidChannel channel) const {
    return current_uA_[static_cast<std::size_t>(channel)];
  }

 private:
  std::array<std::uint32_t, hal::kSolenoidChannelCount> current_uA_{};
  bool updated_ = false;
  can::E2eSender sender_;
};

class SilWatchdog {
 public:
  void Kick() { ++kicks_; }
  // The TCU process starts as a power-on does (an ECUReset restarts inside the process).
  [[nodiscard]] hal::ResetCause LastResetCause() const { return hal::ResetCause::kPowerOn; }
  [[nodiscard]] std::uint64_t kicks() const { return kicks_; }

 private:
  std::uint64_t kicks_ = 0;
};

// Non-volatile storage: a byte image (the calibration block) loaded by the TCU process.
class SilNv {
 public:
  static constexpr std::size_t kSize = 4096;  // bytes; a calibration sector
  [[nodiscard]] std::size_t size() const { return kSize; }
  hal::Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const;
  hal::Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length);

 private:
  std::array<std::uint8_t, kSize> bytes_{};
};

struct SilBoard {
  SilCan can;
  SilTick tick;
  SilSolenoids solenoids;
  SilWatchdog watchdog;
  SilNv nv;
};
static_assert(hal::IsBoard<SilBoard>(), "SilBoard must satisfy hal/board.hpp");

}  // namespace dct::sil
