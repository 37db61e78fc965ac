#pragma once
// A Board that replays a recorded run: its CAN controller returns the frames the firmware
// received in that step, its tick returns the step's time, and every output (frames sent,
// solenoid currents, watchdog kicks, NV writes) is compared, in call order, with what the
// recorded firmware produced. The Board returns the status the recorded Board returned, so
// the firmware under replay takes the same paths. Freestanding, no heap.
//
//   ReplaySession session;             // holds the current step and the first mismatch
//   ReplayBoard board{session};        // the firmware's Board
//   session.LoadNv(nv, size);          // the NV image from the record header
//   step 0:   session.Begin(step); app.Init(); session.End();
//   step k>0: session.Begin(step); app.Poll(); session.End();

#include <cstddef>
#include <cstdint>

#include "dct/hal/board.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/solenoid_driver.hpp"
#include "dct/hal/status.hpp"
#include "dct/hal/watchdog.hpp"
#include "dct/replay/format.hpp"
#include "dct/replay/step.hpp"

namespace dct::replay {

enum class MismatchKind : std::uint8_t {
  kNone,
  kDifferent,         // the firmware produced another output than recorded
  kExtraOutput,       // more outputs than recorded in this step
  kMissingOutput,     // fewer outputs than recorded
  kInputNotConsumed,  // the firmware did not read every frame it read in the recording
};

struct Mismatch {
  MismatchKind kind = MismatchKind::kNone;
  std::uint32_t step_index = 0;
  std::size_t output_index = 0;  // 0-based, in the step's recorded output order
  Output expected{};
  Output actual{};
};

class ReplaySession {
 public:
  void LoadNv(const std::uint8_t* bytes, std::size_t size) {
    nv_size_ = size <= kMaxNvBytes ? size : kMaxNvBytes;
    for (std::size_t i = 0; i < nv_size_; ++i) nv_[i] = bytes[i];
  }
  // For a reader that fills the image in place (no second buffer on the target).
  [[nodiscard]] std::uint8_t (&nv_storage())[kMaxNvBytes] { return nv_; }
  void SetNvSize(std::size_t size) { nv_size_ = size <= kMaxNvBytes ? size : kMaxNvBytes; }

  void Begin(const Step& step) {
    step_ = &step;
    next_input_ = 0;
    actual_count_ = 0;
    overflow_ = false;
    deferred_crc_ = nullptr;
  }

  // Compares what the firmware produced in the step with the recording. Outside the measured
  // window: during the step the Board only stores outputs, as a real driver would.
  void End() {
    if (step_ == nullptr) return;
    FinishNvCrc();
    const std::size_t expected_count = step_->output_count;
    const std::size_t common = actual_count_ < expected_count ? actual_count_ : expected_count;
    for (std::size_t i = 0; i < common; ++i) {
      Output compared = actual_[i];
      compared.status = step_->outputs[i].status;  // the firmware does not choose the status
      if (!OutputsEqual(step_->outputs[i], compared)) {
        Note(MismatchKind::kDifferent, i, step_->outputs[i], actual_[i]);
      }
    }
    outputs_compared_ += common;
    if (overflow_ || actual_count_ > expected_count) {
      Note(MismatchKind::kExtraOutput, common, Output{},
           actual_count_ > common ? actual_[common] : Output{});
    } else if (actual_count_ < expected_count) {
      Note(MismatchKind::kMissingOutput, common, step_->outputs[common], Output{});
    } else if (next_input_ < step_->input_count) {
      Note(MismatchKind::kInputNotConsumed, common, Output{}, Output{});
    }
    step_ = nullptr;
    ++step_index_;
    ++steps_compared_;
  }

  // Board callbacks -------------------------------------------------------------------
  hal::Status NextInput(hal::CanFrame& out) {
    if (step_ == nullptr || next_input_ >= step_->input_count) return hal::Status::kNotFound;
    out = step_->inputs[next_input_++];
    return hal::Status::kOk;
  }

  // The slot the Board fills for the firmware's next output, kept for End(). The Board sets
  // the tag and the fields that tag compares (OutputsEqual), nothing else: the measured
  // window holds a driver-like store, not the comparison.
  Output& NextOutput() {
    if (step_ == nullptr || actual_count_ >= kMaxOutputsPerStep) {
      overflow_ = true;
      return scratch_;
    }
    return actual_[actual_count_++];
  }
  // The status the recorded Board returned for the output just stored (kOk if none).
  [[nodiscard]] hal::Status RecordedStatus() const {
    if (step_ == nullptr || overflow_ || actual_count_ == 0 ||
        actual_count_ > step_->output_count) {
      return hal::Status::kOk;
    }
    return step_->outputs[actual_count_ - 1].status;
  }

  // An NV write the image took whole: its CRC-32 (what the output compares) is computed from
  // the image in End() or before the next write, outside the measured window: inside it the
  // Board only copies the bytes, as a driver programming them would.
  void DeferNvCrc(Output& o) { deferred_crc_ = &o; }
  void FinishNvCrc() {
    if (deferred_crc_ == nullptr) return;
    deferred_crc_->crc = Crc32Of(nv_ + deferred_crc_->value, deferred_crc_->length);
    deferred_crc_ = nullptr;
  }

  [[nodiscard]] std::uint64_t now_us() const {
    return step_ != nullptr ? step_->now_us : last_now_us_;
  }
  [[nodiscard]] const std::uint8_t* nv() const { return nv_; }
  [[nodiscard]] std::uint8_t* nv() { return nv_; }
  [[nodiscard]] std::size_t nv_size() const { return nv_size_; }
  [[nodiscard]] const Mismatch& first_mismatch() const { return first_; }
  [[nodiscard]] std::uint32_t mismatch_count() const { return mismatches_; }
  [[nodiscard]] std::uint32_t steps_compared() const { return steps_compared_; }
  [[nodiscard]] std::size_t outputs_compared() const { return outputs_compared_; }
  // Time outside a step (Init): the first step's time, set by SetIdleTime.
  void SetIdleTime(std::uint64_t now) { last_now_us_ = now; }

 private:
  void Note(MismatchKind kind, std::size_t output_index, const Output& expected,
            const Output& actual) {
    if (mismatches_++ == 0) {
      first_.kind = kind;
      first_.step_index = step_index_;
      first_.output_index = output_index;
      first_.expected = expected;
      first_.actual = actual;
    }
  }

  const Step* step_ = nullptr;
  std::size_t next_input_ = 0;
  Output actual_[kMaxOutputsPerStep]{};
  std::size_t actual_count_ = 0;
  bool overflow_ = false;           // outputs beyond the buffer, or outside a step
  Output scratch_{};                // written when overflowing (the step is already a mismatch)
  Output* deferred_crc_ = nullptr;  // the step's NV write whose CRC is still to be computed
  std::uint32_t step_index_ = 0;
  std::uint32_t steps_compared_ = 0;
  std::size_t outputs_compared_ = 0;
  std::uint32_t mismatches_ = 0;
  std::uint64_t last_now_us_ = 0;
  Mismatch first_{};
  std::uint8_t nv_[kMaxNvBytes] = {};
  std::size_t nv_size_ = 0;
};

// Board members -------------------------------------------------------------------------

class ReplayCan {
 public:
  explicit ReplayCan(ReplaySession& s) : s_(s) {}
  hal::Status Send(const hal::CanFrame& frame) {
    Output& o = s_.NextOutput();
    o.tag = Tag::kSent;
    o.frame = frame;
    return s_.RecordedStatus();
  }
  hal::Status Receive(hal::CanFrame& out) { return s_.NextInput(out); }
  // Recorded frames already passed the recording Board's filters.
  hal::Status SetAcceptanceFilter(std::uint8_t index, std::uint32_t, std::uint32_t) {
    return index < hal::kCanAcceptanceFilterCount ? hal::Status::kOk
                                                  : hal::Status::kInvalidArgument;
  }

 private:
  ReplaySession& s_;
};

class ReplayTick {
 public:
  explicit ReplayTick(ReplaySession& s) : s_(s) {}
  [[nodiscard]] std::uint64_t NowUs() const { return s_.now_us(); }

 private:
  ReplaySession& s_;
};

class ReplaySolenoids {
 public:
  explicit ReplaySolenoids(ReplaySession& s) : s_(s) {}
  hal::Status SetCurrentCommand(hal::SolenoidChannel channel, std::uint32_t current_uA) {
    Output& o = s_.NextOutput();
    o.tag = Tag::kSolenoid;
    o.channel = static_cast<std::uint8_t>(channel);
    o.value = current_uA;
    return s_.RecordedStatus();
  }

 private:
  ReplaySession& s_;
};

class ReplayWatchdog {
 public:
  explicit ReplayWatchdog(ReplaySession& s) : s_(s) {}
  void Kick() { s_.NextOutput().tag = Tag::kWatchdogKick; }
  // Recordings are of sessions that start at power-on (the SIL board's cause).
  [[nodiscard]] hal::ResetCause LastResetCause() const { return hal::ResetCause::kPowerOn; }

 private:
  ReplaySession& s_;
};

class ReplayNv {
 public:
  explicit ReplayNv(ReplaySession& s) : s_(s) {}
  [[nodiscard]] std::size_t size() const { return s_.nv_size(); }
  hal::Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
    if (offset > s_.nv_size() || length > s_.nv_size() - offset) return hal::Status::kOutOfRange;
    for (std::size_t i = 0; i < length; ++i) dst[i] = s_.nv()[offset + i];
    return hal::Status::kOk;
  }
  hal::Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length) {
    Output& o = s_.NextOutput();
    o.tag = Tag::kNvWrite;
    o.value = static_cast<std::uint32_t>(offset);
    o.length = static_cast<std::uint32_t>(length);
    const hal::Status recorded = s_.RecordedStatus();
    s_.FinishNvCrc();  // an earlier write of this step, before its bytes can be overwritten
    if (recorded == hal::Status::kOk && offset <= s_.nv_size() && length <= s_.nv_size() - offset) {
      for (std::size_t i = 0; i < length; ++i) s_.nv()[offset + i] = src[i];
      s_.DeferNvCrc(o);
    } else {
      o.crc = Crc32Of(src, length);
    }
    return recorded;
  }

 private:
  ReplaySession& s_;
};

struct ReplayBoard {
  explicit ReplayBoard(ReplaySession& s) : can(s), tick(s), solenoids(s), watchdog(s), nv(s) {}
  ReplayCan can;
  ReplayTick tick;
  ReplaySolenoids solenoids;
  ReplayWatchdog watchdog;
  ReplayNv nv;
};
static_assert(hal::IsBoard<ReplayBoard>(), "ReplayBoard must satisfy the HAL Board shape");

}  // namespace dct::replay
