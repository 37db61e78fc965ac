#pragma once
// The lockstep protocol over any CAN transport (docs/sil.md, "Lockstep protocol").
//
// Per 1 ms tick k the plant sends its sensor frames, then SIL_SYNC{Tick = k mod 2^16,
// FramesInTick = n}. The TCU collects frames until SIL_SYNC; when the tick number is the
// one it expects and it holds exactly n frames, it steps the firmware once, sends its frames
// and SIL_ACK{Tick = k} (plus FramesInTick when the catalogue's SIL_ACK has that field).
// The plant integrates only after the matching ACK.
//
// Diagnostic frames (dct/can/diagnostic_messages.hpp: a tester's requests on 0x7DF / 0x7E1,
// the TCU's responses on 0x7E9) are no part of a tick: the TCU link keeps every request that
// arrives and delivers it with the next tick's frames, after the plant's, so the firmware sees
// it between two ticks like any frame and a run without requests is the same bit for bit; the
// TCU's responses go out once, before the tick's answer, are not counted in SIL_ACK and are
// never resent. Both sides count them (diagnostic_frames).
//
// Losses are detected, never ignored: a count mismatch or a missing ACK makes the plant
// resend the whole tick (identical bytes, so E2E counters do not advance); a SYNC for the
// tick the TCU already stepped means its answer was lost, so it resends the stored answer.
// Frames of an older tick (late duplicates) are recognised by their ACK's tick number and
// dropped. Every such event is counted. Bounded: after max_resends for one tick (or the
// startup timeout for the first) the link fails with a message naming the tick.

#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "dct/hal/can_frame.hpp"
#include "dct/hal_host/transport.hpp"

namespace dct::sil {

struct LockstepOptions {
  std::chrono::microseconds ack_timeout{50'000};          // wall time before a tick is resent
  int max_resends = 40;                                   // per tick once the TCU has answered
  std::chrono::microseconds startup_timeout{15'000'000};  // for the TCU's first answer
  // > 0: no faster than this many times real time (for people watching the bus live);
  // pacing only delays ticks, so results are the same at any speed.
  double max_speed = 0.0;
};

struct LockstepCounters {
  std::uint64_t ticks = 0;                 // ticks completed
  std::uint64_t resends = 0;               // ticks sent again (plant side)
  std::uint64_t ack_timeouts = 0;          // no matching ACK within ack_timeout
  std::uint64_t count_mismatches = 0;      // frames received != FramesInTick
  std::uint64_t stale_acks = 0;            // ACKs (and their frames) of an older tick, dropped
  std::uint64_t duplicate_ticks = 0;       // TCU side: SYNC of a tick already stepped
  std::uint64_t out_of_sequence = 0;       // TCU side: SYNC of an unexpected tick
  std::uint64_t foreign_frames = 0;        // frames of an id no node sends (an unknown source)
  std::uint64_t diagnostic_frames = 0;     // UDS / ISO-TP frames seen (not part of any tick)
  std::uint64_t injected_losses = 0;       // frames the fault injection kept off the wire
  std::uint64_t second_senders = 0;        // frames of an id this side sends, or of a peer's id
                                           // from another source than the peer's (udp)
  std::uint64_t out_of_sequence_acks = 0;  // plant side: SIL_ACK of a tick not yet sent
};

// A frame the link did not take from its peer (docs/sil.md, "Frames that are not the
// peer's"): counted, kept for bus.log (plant side), the first few described in metrics.json.
struct Intrusion {
  std::uint64_t tick = 0;  // the tick being exchanged when it arrived
  const char* what = "";   // "second sender", "unknown id", "SIL_ACK out of sequence", ...
  hal::CanFrame frame;
  std::uint64_t source = 0;  // CanTransport::last_source() (0: the medium cannot tell)
};

// The intrusions a link saw: counts per kind are in LockstepCounters; the first kMaxKept in
// full, and (plant side) the frames of the current tick for bus.log.
class IntrusionLog {
 public:
  static constexpr std::size_t kMaxKept = 16;
  static constexpr std::size_t kMaxPerTick = 64;
  void Add(const Intrusion& i);
  [[nodiscard]] const std::vector<Intrusion>& first() const { return first_; }
  [[nodiscard]] std::uint64_t total() const { return total_; }
  // The frames since the last call, in arrival order (at most kMaxPerTick).
  [[nodiscard]] std::vector<hal::CanFrame> TakeTickFrames();

 private:
  std::vector<Intrusion> first_;
  std::vector<hal::CanFrame> tick_frames_;
  std::uint64_t total_ = 0;
};

// kTimeout: the peer went silent (no frame from it during the tick's resends) or never
// answered; kStuck: it answered but the tick never completed (see error()).
enum class LinkResult : std::uint8_t { kOk, kTimeout, kStuck, kTransportError };

// Plant side: drives time.
class LockstepPlantLink {
 public:
  // Runs the peer in the same thread (in-process SIL) while the link waits.
  using Pump = std::function<void()>;

  LockstepPlantLink(hal_host::CanTransport& bus, LockstepOptions options);

  // Sends the tick and waits for the TCU's answer; tcu_frames gets its frames (not the ACK).
  [[nodiscard]] LinkResult ExchangeTick(std::uint64_t tick, std::span<const hal::CanFrame> frames,
                                        std::vector<hal::CanFrame>& tcu_frames,
                                        const Pump& pump = {});

  // Fault injection: the first transmission of frame `id` in tick `tick` is not sent, as if
  // the bus lost it. The protocol must notice and resend.
  void LoseOnce(std::uint32_t id, std::uint64_t tick);

  [[nodiscard]] const LockstepCounters& counters() const { return counters_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] IntrusionLog& intrusions() { return intrusions_; }
  [[nodiscard]] const IntrusionLog& intrusions() const { return intrusions_; }

 private:
  enum class Wait : std::uint8_t { kAcked, kResend, kError };
  void Intrude(std::uint64_t tick, const char* what, const hal::CanFrame& f);
  [[nodiscard]] bool SendTick(std::uint64_t tick, std::span<const hal::CanFrame> frames,
                              bool first_attempt);
  [[nodiscard]] Wait AwaitAck(std::uint64_t tick, std::vector<hal::CanFrame>& tcu_frames,
                              const Pump& pump);

  hal_host::CanTransport& bus_;
  LockstepOptions options_;
  LockstepCounters counters_;
  bool peer_seen_ = false;
  std::uint64_t peer_source_ = 0;  // the TCU's source, from its first matching SIL_ACK
  bool heard_peer_ = false;        // a frame from the TCU arrived since the tick's first resend
  std::vector<std::pair<std::uint32_t, std::uint64_t>> lose_once_;
  IntrusionLog intrusions_;
  std::string error_;
};

// TCU side: steps once per tick.
class LockstepTcuLink {
 public:
  explicit LockstepTcuLink(hal_host::CanTransport& bus);

  // Waits up to `timeout` (0: only what is already received) for the next complete tick.
  // kOk: `frames` holds the plant's frames of tick `tick()`; then call CompleteTick.
  [[nodiscard]] LinkResult WaitTick(std::vector<hal::CanFrame>& frames,
                                    std::chrono::microseconds timeout);
  // Sends the firmware's frames of the tick, then SIL_ACK; keeps them for a resend.
  [[nodiscard]] LinkResult CompleteTick(std::span<const hal::CanFrame> outputs);

  [[nodiscard]] std::uint64_t tick() const { return current_; }
  [[nodiscard]] const LockstepCounters& counters() const { return counters_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const IntrusionLog& intrusions() const { return intrusions_; }

 private:
  enum class Sync : std::uint8_t { kDeliver, kIgnored, kError };
  void Intrude(const char* what, const hal::CanFrame& f);
  [[nodiscard]] Sync OnSync(const hal::CanFrame& sync, std::vector<hal::CanFrame>& frames);
  [[nodiscard]] bool SendAnswer();

  hal_host::CanTransport& bus_;
  LockstepCounters counters_;
  std::uint64_t expected_ = 0;  // next tick to step
  std::uint64_t current_ = 0;   // tick being stepped (valid between WaitTick and Complete)
  bool have_answer_ = false;
  std::vector<hal::CanFrame> pending_;  // plant frames since the last SYNC
  std::vector<hal::CanFrame> tester_;   // diagnostic requests for the next tick
  std::vector<hal::CanFrame> answer_;   // last tick's outputs + ACK
  std::uint64_t peer_source_ = 0;       // the plant's source, from its first complete tick
  IntrusionLog intrusions_;
  std::string error_;
};

// metrics.json "intrusions": the first few, described ("tick", "what", "id", "name", "source").
[[nodiscard]] std::string DescribeIntrusion(const Intrusion& i);

// Frame builders and readers for SIL_SYNC / SIL_ACK.
[[nodiscard]] hal::CanFrame MakeSync(std::uint64_t tick, std::size_t frames_in_tick);
[[nodiscard]] hal::CanFrame MakeAck(std::uint64_t tick, std::size_t frames_in_tick);
[[nodiscard]] std::uint16_t FrameTick(const hal::CanFrame& sync_or_ack);
// FramesInTick of a SYNC, or of an ACK whose catalogue entry carries it; -1 when absent.
[[nodiscard]] int FrameCount(const hal::CanFrame& sync_or_ack);

}  // namespace dct::sil
