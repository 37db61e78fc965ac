#pragma once
// Host side of the replay record (format: replay/format.hpp, docs/porting.md).
//
// Recorder collects steps in memory and writes the file on Close(). RecordingBoard wraps any
// host Board and reports every call the firmware makes to the Recorder, so the SIL's TCU
// process or a closed-loop test records a run with three lines:
//
//   replay::Recorder rec;
//   replay::RecordingBoard<MyBoard> board(my_board, rec);   // give this to Application
//   rec.Open(replay::Arithmetic::kFloat, nv_bytes, nv_size);
//   rec.BeginStep(now_us); app.Init(); rec.EndStep();       // step 0: Init()
//   each tick: rec.BeginStep(now_us); app.Poll(); rec.EndStep();
//   rec.Close("launch.rec");                                 // false + error() on failure
//
// NowUs() must not change inside a step (lockstep / simulated time): the record holds one
// time per step and the Recorder reports a step where it did.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dct/hal/board.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/solenoid_driver.hpp"
#include "dct/hal/status.hpp"
#include "dct/hal/watchdog.hpp"
#include "dct/replay/format.hpp"
#include "dct/replay/step.hpp"

namespace dct::replay {

class Recorder {
 public:
  // Starts a record; nv is the NvStorage content the firmware will read in Init().
  void Open(Arithmetic arithmetic, const std::uint8_t* nv, std::size_t nv_size);

  void BeginStep(std::uint64_t now_us);
  void Received(const hal::CanFrame& frame);
  void Sent(const hal::CanFrame& frame, hal::Status status);
  void Solenoid(hal::SolenoidChannel channel, std::uint32_t current_uA, hal::Status status);
  void WatchdogKick();
  void NvWrite(std::size_t offset, const std::uint8_t* bytes, std::size_t length,
               hal::Status status);
  void TickRead(std::uint64_t now_us);  // every NowUs() the firmware makes
  void EndStep();

  // Writes the record to path. False (with error()) when a step broke a limit, the record
  // was never opened, or the file cannot be written.
  [[nodiscard]] bool Close(const std::string& path);

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::uint32_t step_count() const { return step_count_; }
  [[nodiscard]] bool in_step() const { return in_step_; }

 private:
  Output& NextOutput();
  void Fail(const std::string& what);

  Header header_{};
  std::vector<std::uint8_t> bytes_;
  Step step_{};
  Output overflow_{};  // written to when a step is full (the record is already failed)
  bool open_ = false;
  bool in_step_ = false;
  std::uint32_t step_count_ = 0;
  std::string error_;
};

// Board wrappers ----------------------------------------------------------------------------

template <typename Inner>
class RecordingCan {
 public:
  RecordingCan(Inner& inner, Recorder& rec) : inner_(inner), rec_(rec) {}
  hal::Status Send(const hal::CanFrame& frame) {
    const hal::Status s = inner_.Send(frame);
    rec_.Sent(frame, s);
    return s;
  }
  hal::Status Receive(hal::CanFrame& out) {
    const hal::Status s = inner_.Receive(out);
    if (s == hal::Status::kOk) rec_.Received(out);
    return s;
  }
  hal::Status SetAcceptanceFilter(std::uint8_t index, std::uint32_t id, std::uint32_t mask) {
    return inner_.SetAcceptanceFilter(index, id, mask);
  }

 private:
  Inner& inner_;
  Recorder& rec_;
};

template <typename Inner>
class RecordingTick {
 public:
  RecordingTick(Inner& inner, Recorder& rec) : inner_(inner), rec_(rec) {}
  [[nodiscard]] std::uint64_t NowUs() const {
    const std::uint64_t now = inner_.NowUs();
    rec_.TickRead(now);
    return now;
  }

 private:
  Inner& inner_;
  Recorder& rec_;
};

template <typename Inner>
class RecordingSolenoids {
 public:
  RecordingSolenoids(Inner& inner, Recorder& rec) : inner_(inner), rec_(rec) {}
  hal::Status SetCurrentCommand(hal::SolenoidChannel channel, std::uint32_t current_uA) {
    const hal::Status s = inner_.SetCurrentCommand(channel, current_uA);
    rec_.Solenoid(channel, current_uA, s);
    return s;
  }

 private:
  Inner& inner_;
  Recorder& rec_;
};

template <typename Inner>
class RecordingWatchdog {
 public:
  RecordingWatchdog(Inner& inner, Recorder& rec) : inner_(inner), rec_(rec) {}
  void Kick() {
    inner_.Kick();
    rec_.WatchdogKick();
  }
  // Replay boards answer kPowerOn (replay_board.hpp): a recording starts at power-on.
  [[nodiscard]] hal::ResetCause LastResetCause() const { return inner_.LastResetCause(); }

 private:
  Inner& inner_;
  Recorder& rec_;
};

template <typename Inner>
class RecordingNv {
 public:
  RecordingNv(Inner& inner, Recorder& rec) : inner_(inner), rec_(rec) {}
  [[nodiscard]] std::size_t size() const { return inner_.size(); }
  hal::Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
    return inner_.Read(offset, dst, length);
  }
  hal::Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length) {
    const hal::Status s = inner_.Write(offset, src, length);
    rec_.NvWrite(offset, src, length, s);
    return s;
  }

 private:
  Inner& inner_;
  Recorder& rec_;
};

template <typename InnerBoard>
struct RecordingBoard {
  RecordingBoard(InnerBoard& b, Recorder& rec)
      : can(b.can, rec),
        tick(b.tick, rec),
        solenoids(b.solenoids, rec),
        watchdog(b.watchdog, rec),
        nv(b.nv, rec) {}
  RecordingCan<decltype(InnerBoard::can)> can;
  RecordingTick<decltype(InnerBoard::tick)> tick;
  RecordingSolenoids<decltype(InnerBoard::solenoids)> solenoids;
  RecordingWatchdog<decltype(InnerBoard::watchdog)> watchdog;
  RecordingNv<decltype(InnerBoard::nv)> nv;
};

}  // namespace dct::replay
