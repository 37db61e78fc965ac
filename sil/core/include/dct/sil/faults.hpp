#pragma once
// Fault injection on the plant's side of the bus (tests, the fault campaign, demonstrations),
// from command-line specs KIND:TARGET@T[,VALUE] (docs/sil.md, "Fault injection"):
//   drop:ID@T            from T (s) on, frame ID is no longer sent (a lost ECU / sensor frame)
//   corrupt:ID@T         the first frame ID at or after T has its E2E CRC byte inverted
//   lose:ID@T            the first frame ID at or after T is kept off the wire once; lockstep
//                        must detect the loss and resend, so the run's results do not change
//   delay:ID@T,D         from T on every frame ID reaches the bus D s late (in order)
//   freeze:ID@T          from T on frame ID repeats the signals of its last frame before T,
//                        counter and CRC still advancing (a sender whose data stopped)
//   range:ID.SIGNAL@T    the first frame ID at or after T carries SIGNAL at a raw value just
//                        outside its declared range, E2E intact (a sender's invalid value)
//   offset:ID.SIGNAL@T,X from T on SIGNAL reads X (its unit) above the truth, clamped to its
//                        range, E2E intact (a biased sensor: implausible, not invalid)
//   forge:ID@T           from T on, 2 ms after each genuine frame ID, a foreign node's forgery
//                        with a correct E2E CRC and counter and the next freshness value but
//                        no valid MAC (the SecOC-secured messages only, the wiring stand-ins
//                        included; a TCU frame, e.g. TCU_SOLENOID_CMD, at the plant's receiver)
//   replay:ID@T          from T on, 2 ms after each genuine frame ID, the genuine frame of
//                        5 frames before (50 ms for a 10 ms message), byte for byte (valid
//                        MAC, stale freshness); a TCU frame at the plant's receiver
//   silence:NODE@T       from T on node NODE (DCT_IO, ECM, ESP) sends nothing
//   flood:ID@T           from T on a babbling node sends ID back to back: every frame of the
//                        plant with a higher CAN id loses arbitration and is not sent
//   kill:dct-plant@T     the dct-plant process sends itself SIGKILL at tick T
//   stop:dct-plant@T     the dct-plant process sends itself SIGSTOP at tick T
//   kill:dct-tcu@T       the dct-tcu process sends itself SIGKILL at tick T (before it steps
//   stop:dct-tcu@T       the firmware), or SIGSTOP: a dead or hung TCU, found by the plant
// ID is a catalogue name (PT_CLUTCH_FAST) or a hexadecimal id (0x100). Only frames the plant
// sends can be named (forge and replay: also the TCU's secured ones); the bench's SIL_SYNC only
// with lose (the tick's frames arrive, the SYNC that completes them does not). Faults act on
// simulated time, so they are deterministic.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "dct/can/bench_messages.hpp"
#include "dct/can/spec.hpp"
#include "dct/hal/can_frame.hpp"

namespace dct::sil {

enum class FaultKind : std::uint8_t {
  kDrop,
  kCorrupt,
  kLose,
  kDelay,
  kFreeze,
  kRange,
  kOffset,
  kForge,
  kReplay,
  kSilence,
  kFlood,
  kKill,
  kStop,
};

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  std::uint32_t id = 0;                     // the frame (flood: the babbler's id)
  const can::SignalSpec* signal = nullptr;  // range, offset
  can::Node node = can::Node::kDctIo;       // silence
  double offset = 0.0;                      // offset: added to the physical value
  std::uint64_t delay_ticks = 0;            // delay
  std::uint64_t tick = 0;                   // 1 ms ticks
  bool on_tcu = false;                      // kill, stop: dct-tcu (else dct-plant)
  std::string text;                         // as given, for reports
};

// True for the faults that act on a process itself (kill, stop of dct-plant or dct-tcu): they
// need the two-process run and are refused in-process.
[[nodiscard]] bool IsProcessFault(const FaultSpec& f);
// kill or stop of dct-tcu: carried out by dct-tcu, not by the plant.
[[nodiscard]] bool IsTcuProcessFault(const FaultSpec& f);
// SIGKILL or SIGSTOP for a kill or stop fault, else 0.
[[nodiscard]] int ProcessFaultSignal(const FaultSpec& f);

struct ParsedFault {
  std::optional<FaultSpec> fault;
  std::string error;  // names what is wrong with the spec
};

[[nodiscard]] ParsedFault ParseFault(const std::string& text);

// What the injection did, for metrics.json "faults".
struct FaultCounters {
  std::uint64_t dropped = 0;    // drop and silence
  std::uint64_t corrupted = 0;  // corrupt
  std::uint64_t delayed = 0;    // delay: frames held back
  std::uint64_t frozen = 0;     // freeze: frames sent with stale signals
  std::uint64_t out_of_range = 0;
  std::uint64_t offset = 0;  // frames with a biased signal
  std::uint64_t forged = 0;
  std::uint64_t replayed = 0;
  std::uint64_t flooded = 0;  // frames that lost arbitration to the babbler
};

class FaultInjector {
 public:
  struct Held {  // a frame held back until its tick
    std::uint64_t due_tick;
    hal::CanFrame frame;
  };

  explicit FaultInjector(std::vector<FaultSpec> faults);

  // The sender-side faults on a tick's classic frames, before SecOC (in place; frames removed
  // or held back, delayed ones released). Returns the ids to lose once in this tick (for
  // LockstepPlantLink::LoseOnce).
  std::vector<std::uint32_t> Apply(std::uint64_t tick, std::vector<hal::CanFrame>& frames);
  // A foreign node's frames (forge, replay), on the frames as they go on the bus (secured):
  // appended to the tick they are due in.
  void ApplyOnBus(std::uint64_t tick, std::vector<hal::CanFrame>& frames);
  // A foreign node's frames of the TCU's ids (forge, replay of a secured TCU frame), on the
  // frames the plant received from the TCU in the tick: appended to the tick they are due in,
  // as if they had come over the bus after the TCU's (not logged in bus.log).
  void ApplyOnReceive(std::uint64_t tick, std::vector<hal::CanFrame>& frames);
  // SIGKILL or SIGSTOP when a fault of dct-plant's own process is due at `tick` (once each),
  // else 0 (dct-tcu's are dct-tcu's).
  [[nodiscard]] int ProcessSignalDue(std::uint64_t tick);

  [[nodiscard]] const FaultCounters& counters() const { return counters_; }
  [[nodiscard]] const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  struct State {
    bool fired = false;
    std::optional<hal::CanFrame> last_before;  // freeze: the frame the sender repeats
    std::deque<hal::CanFrame> history;         // replay: the last genuine frames
    std::deque<Held> held;                     // delay, forge, replay: frames still to send
  };

  void ApplyForeign(std::uint64_t tick, std::vector<hal::CanFrame>& frames,
                    can::bench::Side sender);

  std::vector<FaultSpec> faults_;
  std::vector<State> state_;
  FaultCounters counters_;
};

}  // namespace dct::sil
