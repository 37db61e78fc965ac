#include "dct/sil/lockstep.hpp"

#include <algorithm>
#include <cstdio>

#include "dct/can/bench_messages.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"

namespace dct::sil {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint64_t kTickModulo = 1U << 16;  // SIL_SYNC / SIL_ACK Tick field
constexpr int kIdlePumpsBeforeResend = 2;        // in-process: peer had its chance
constexpr std::size_t kMaxPendingFrames = 64;    // a tick has 3 sensor frames
constexpr std::size_t kMaxTesterFrames = 64;     // requests between two ticks (ISO-TP BS 8)

std::string HexId(std::uint32_t id) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s = "0x";
  for (int shift = 8; shift >= 0; shift -= 4) s += kDigits[(id >> shift) & 0xFU];
  return s;
}

bool AckCarriesCount() {
  return can::bench::kSilAck.signal_count >= 2;
}

// A tick field `field` is ahead of `want` (mod 2^16, by less than half the range).
bool IsAhead(std::uint16_t field, std::uint16_t want) {
  const auto d = static_cast<std::uint16_t>(field - want);
  return d != 0 && d < kTickModulo / 2;
}

const char* NameOf(std::uint32_t id) {
  if (const can::MessageSpec* m = can::FindMessage(id)) return m->name;
  if (const can::MessageSpec* m = can::bench::FindMessage(id)) return m->name;
  if (const auto* m = can::diag::FindMessage(id)) return m->name;
  return "unknown id";
}

// A frame from `source` is the peer's unless the peer's source is known and differs (the
// medium must tell sources apart: udp does, CAN and inproc do not).
bool FromPeer(std::uint64_t peer, std::uint64_t source) {
  return peer == 0 || source == 0 || source == peer;
}

}  // namespace

void IntrusionLog::Add(const Intrusion& i) {
  ++total_;
  if (first_.size() < kMaxKept) first_.push_back(i);
  if (tick_frames_.size() < kMaxPerTick) tick_frames_.push_back(i.frame);
}

std::vector<hal::CanFrame> IntrusionLog::TakeTickFrames() {
  std::vector<hal::CanFrame> frames;
  frames.swap(tick_frames_);
  return frames;
}

std::string DescribeIntrusion(const Intrusion& i) {
  return "tick " + std::to_string(i.tick) + ": " + i.what + ", " + HexId(i.frame.id) + " " +
         NameOf(i.frame.id) + " from " + hal_host::DescribeSource(i.source);
}

hal::CanFrame MakeSync(std::uint64_t tick, std::size_t frames_in_tick) {
  hal::CanFrame f;
  f.id = can::bench::kSilSync.id;
  f.dlc = can::bench::kSilSync.dlc;
  can::InsertRaw(f.data, can::bench::sil_sync::kTick,
                 static_cast<std::uint32_t>(tick % kTickModulo));
  can::InsertRaw(f.data, can::bench::sil_sync::kFramesInTick,
                 static_cast<std::uint32_t>(frames_in_tick));
  return f;
}

hal::CanFrame MakeAck(std::uint64_t tick, std::size_t frames_in_tick) {
  hal::CanFrame f;
  f.id = can::bench::kSilAck.id;
  f.dlc = can::bench::kSilAck.dlc;
  can::InsertRaw(f.data, can::bench::sil_ack::kTick,
                 static_cast<std::uint32_t>(tick % kTickModulo));
  if (AckCarriesCount()) {
    can::InsertRaw(f.data, *can::bench::kSilAck.signals[1],
                   static_cast<std::uint32_t>(frames_in_tick));
  }
  return f;
}

std::uint16_t FrameTick(const hal::CanFrame& frame) {
  return static_cast<std::uint16_t>(can::ExtractRaw(frame.data, can::bench::sil_sync::kTick));
}

int FrameCount(const hal::CanFrame& frame) {
  if (frame.id == can::bench::kSilSync.id && frame.dlc >= can::bench::kSilSync.dlc) {
    return static_cast<int>(can::ExtractRaw(frame.data, can::bench::sil_sync::kFramesInTick));
  }
  if (frame.id == can::bench::kSilAck.id && AckCarriesCount() &&
      frame.dlc >= can::bench::kSilAck.dlc) {
    return static_cast<int>(can::ExtractRaw(frame.data, *can::bench::kSilAck.signals[1]));
  }
  return -1;
}

// ---------------------------------------------------------------------------------------
// Plant side
// ---------------------------------------------------------------------------------------

LockstepPlantLink::LockstepPlantLink(hal_host::CanTransport& bus, LockstepOptions options)
    : bus_(bus), options_(options) {}

void LockstepPlantLink::LoseOnce(std::uint32_t id, std::uint64_t tick) {
  lose_once_.emplace_back(id, tick);
}

bool LockstepPlantLink::SendTick(std::uint64_t tick, std::span<const hal::CanFrame> frames,
                                 bool first_attempt) {
  for (const hal::CanFrame& f : frames) {
    const auto lost = std::find(lose_once_.begin(), lose_once_.end(), std::make_pair(f.id, tick));
    if (first_attempt && lost != lose_once_.end()) {
      ++counters_.injected_losses;
      continue;
    }
    if (bus_.Send(f) != hal::Status::kOk) {
      error_ = "lockstep: sending frame " + HexId(f.id) + " of tick " + std::to_string(tick) +
               " failed: " + bus_.last_error();
      return false;
    }
  }
  const auto lost_sync = std::find(lose_once_.begin(), lose_once_.end(),
                                   std::make_pair(std::uint32_t{can::bench::kSilSync.id}, tick));
  if (first_attempt && lost_sync != lose_once_.end()) {
    ++counters_.injected_losses;
    return true;
  }
  if (bus_.Send(MakeSync(tick, frames.size())) != hal::Status::kOk) {
    error_ = "lockstep: sending SIL_SYNC of tick " + std::to_string(tick) +
             " failed: " + bus_.last_error();
    return false;
  }
  return true;
}

LockstepPlantLink::Wait LockstepPlantLink::AwaitAck(std::uint64_t tick,
                                                    std::vector<hal::CanFrame>& tcu_frames,
                                                    const Pump& pump) {
  const std::uint16_t want = static_cast<std::uint16_t>(tick % kTickModulo);
  // In-process runs pace by pump rounds and never read the clock on the hot path.
  const auto deadline = pump ? Clock::time_point{} : Clock::now() + options_.ack_timeout;
  int idle_pumps = 0;
  tcu_frames.clear();
  for (;;) {
    hal::CanFrame f;
    hal::Status st;
    if (pump) {
      st = bus_.TryReceive(f);
      if (st == hal::Status::kNotFound) {
        if (idle_pumps++ >= kIdlePumpsBeforeResend) return Wait::kResend;
        pump();
        continue;
      }
    } else {
      const auto now = Clock::now();
      if (now >= deadline) return Wait::kResend;
      st = bus_.Receive(f, std::chrono::duration_cast<std::chrono::microseconds>(deadline - now));
      if (st == hal::Status::kNotFound) continue;
    }
    if (st != hal::Status::kOk) {
      error_ =
          "lockstep: receive failed at tick " + std::to_string(tick) + ": " + bus_.last_error();
      return Wait::kError;
    }
    idle_pumps = 0;
    const std::uint64_t source = bus_.last_source();
    if (!FromPeer(peer_source_, source)) {
      // Another node on the bus: a tester's traffic is expected, anything else is named.
      if (can::diag::FindMessage(f.id) != nullptr) {
        ++counters_.diagnostic_frames;
      } else if (can::bench::IsSentBy(f.id, can::bench::Side::kTcu) ||
                 can::bench::IsSentBy(f.id, can::bench::Side::kPlant)) {
        ++counters_.second_senders;
        Intrude(tick, "second sender (not the TCU's source)", f);
      } else {
        ++counters_.foreign_frames;
        Intrude(tick, "unknown id from an unknown source", f);
      }
      continue;
    }
    if (can::bench::IsSentBy(f.id, can::bench::Side::kPlant)) {
      ++counters_.second_senders;  // the plant is the only sender of these ids
      Intrude(tick, "second sender of an id the plant sends", f);
      continue;
    }
    if (f.id == can::bench::kSilAck.id) {
      heard_peer_ = true;
      if (FrameTick(f) != want) {
        if (IsAhead(FrameTick(f), want)) {
          ++counters_.out_of_sequence_acks;  // a tick never sent: not from this protocol
          Intrude(tick, "SIL_ACK of a tick not yet sent", f);
        } else {
          ++counters_.stale_acks;  // a late duplicate after a resend: the protocol's own
        }
        tcu_frames.clear();
        continue;
      }
      const int count = FrameCount(f);
      if (count >= 0 && static_cast<std::size_t>(count) != tcu_frames.size()) {
        ++counters_.count_mismatches;
        return Wait::kResend;
      }
      if (peer_source_ == 0) peer_source_ = source;
      return Wait::kAcked;
    }
    if (can::bench::IsSentBy(f.id, can::bench::Side::kTcu)) {
      heard_peer_ = true;
      tcu_frames.push_back(f);
    } else if (can::diag::FindMessage(f.id) != nullptr) {
      ++counters_.diagnostic_frames;
    } else {
      ++counters_.foreign_frames;
      Intrude(tick, "unknown id", f);
    }
  }
}

void LockstepPlantLink::Intrude(std::uint64_t tick, const char* what, const hal::CanFrame& f) {
  intrusions_.Add({tick, what, f, bus_.last_source()});
}

LinkResult LockstepPlantLink::ExchangeTick(std::uint64_t tick,
                                           std::span<const hal::CanFrame> frames,
                                           std::vector<hal::CanFrame>& tcu_frames,
                                           const Pump& pump) {
  Clock::time_point started{};  // read only once a resend is needed
  const LockstepCounters before = counters_;
  for (int attempt = 0;; ++attempt) {
    // Heard since the first resend: a TCU that sent part of the tick's frames and then
    // stopped (SIGSTOP, a crash mid-tick) answered none of the resends and went silent; one
    // that answers resends, wrongly, is stuck.
    if (attempt <= 1) heard_peer_ = false;
    if (!SendTick(tick, frames, attempt == 0)) return LinkResult::kTransportError;
    const Wait w = AwaitAck(tick, tcu_frames, pump);
    if (w == Wait::kError) return LinkResult::kTransportError;
    if (w == Wait::kAcked) {
      peer_seen_ = true;
      ++counters_.ticks;
      return LinkResult::kOk;
    }
    ++counters_.ack_timeouts;
    if (attempt == 0) started = Clock::now();
    const bool starting = !peer_seen_ && Clock::now() - started < options_.startup_timeout;
    if (starting || (peer_seen_ && attempt < options_.max_resends)) {
      ++counters_.resends;
      continue;
    }
    const double waited_s = std::chrono::duration<double>(Clock::now() - started).count() +
                            std::chrono::duration<double>(options_.ack_timeout).count();
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.2f s", waited_s);
    if (!peer_seen_) {
      error_ = "lockstep: no answer from a TCU on " + bus_.name() + " within " +
               std::to_string(options_.startup_timeout.count() / 1000) +
               " ms; is dct-tcu running on the same bus?";
      return LinkResult::kTimeout;
    }
    std::string traffic;
    if (intrusions_.total() > 0) {
      traffic = "; the bus carried " + std::to_string(intrusions_.total()) +
                " frames that were not the TCU's (first: " +
                DescribeIntrusion(intrusions_.first().front()) + ")";
    }
    if (!heard_peer_) {
      error_ = "lockstep: the TCU went silent at tick " + std::to_string(tick) +
               ": no frame from it in " + seconds + " (" + std::to_string(attempt) +
               " resends of the tick); it exited, hung or was stopped" + traffic;
      return LinkResult::kTimeout;
    }
    error_ = "lockstep: tick " + std::to_string(tick) + " could not complete in " + seconds + " (" +
             std::to_string(attempt) + " resends) although the TCU answered: " +
             std::to_string(counters_.count_mismatches - before.count_mismatches) +
             " answers with another frame count than their SIL_ACK, " +
             std::to_string(counters_.stale_acks - before.stale_acks) + " stale SIL_ACKs, " +
             std::to_string(counters_.out_of_sequence_acks - before.out_of_sequence_acks) +
             " SIL_ACKs of ticks not yet sent" + traffic;
    return LinkResult::kStuck;
  }
}

// ---------------------------------------------------------------------------------------
// TCU side
// ---------------------------------------------------------------------------------------

LockstepTcuLink::LockstepTcuLink(hal_host::CanTransport& bus) : bus_(bus) {}

LockstepTcuLink::Sync LockstepTcuLink::OnSync(const hal::CanFrame& sync,
                                              std::vector<hal::CanFrame>& frames) {
  const std::uint16_t t = FrameTick(sync);
  const int count = FrameCount(sync);
  if (t == static_cast<std::uint16_t>(expected_ % kTickModulo)) {
    if (count < 0 || static_cast<std::size_t>(count) != pending_.size()) {
      ++counters_.count_mismatches;  // a frame was lost: wait for the plant's resend
      pending_.clear();
      return Sync::kIgnored;
    }
    frames.swap(pending_);
    pending_.clear();
    frames.insert(frames.end(), tester_.begin(), tester_.end());
    tester_.clear();
    current_ = expected_;
    return Sync::kDeliver;
  }
  pending_.clear();
  if (have_answer_ && t == static_cast<std::uint16_t>((expected_ - 1) % kTickModulo)) {
    ++counters_.duplicate_ticks;  // our answer was lost
    return SendAnswer() ? Sync::kIgnored : Sync::kError;
  }
  ++counters_.out_of_sequence;
  Intrude("SIL_SYNC out of sequence", sync);
  return Sync::kIgnored;
}

LinkResult LockstepTcuLink::WaitTick(std::vector<hal::CanFrame>& frames,
                                     std::chrono::microseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    hal::CanFrame f;
    const auto now = Clock::now();
    const auto left = now >= deadline
                          ? std::chrono::microseconds{0}
                          : std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const hal::Status st = bus_.Receive(f, left);
    if (st == hal::Status::kNotFound) return LinkResult::kTimeout;
    if (st != hal::Status::kOk) {
      error_ = "lockstep: receive failed: " + bus_.last_error();
      return LinkResult::kTransportError;
    }
    const std::uint64_t source = bus_.last_source();
    if (can::diag::IsRequest(f.id)) {  // a tester, from wherever it is
      ++counters_.diagnostic_frames;
      if (tester_.size() < kMaxTesterFrames) tester_.push_back(f);
      continue;
    }
    if (!FromPeer(peer_source_, source)) {
      if (can::bench::IsSentBy(f.id, can::bench::Side::kPlant) ||
          can::bench::IsSentBy(f.id, can::bench::Side::kTcu)) {
        ++counters_.second_senders;
        Intrude("second sender (not the plant's source)", f);
      } else {
        ++counters_.foreign_frames;
        Intrude("unknown id from an unknown source", f);
      }
      continue;
    }
    if (f.id == can::bench::kSilSync.id) {
      const Sync s = OnSync(f, frames);
      if (s == Sync::kDeliver) {
        if (peer_source_ == 0) peer_source_ = source;
        return LinkResult::kOk;
      }
      if (s == Sync::kError) return LinkResult::kTransportError;
      continue;
    }
    if (can::bench::IsSentBy(f.id, can::bench::Side::kTcu)) {
      ++counters_.second_senders;  // the TCU is the only sender of these ids
      Intrude("second sender of an id the TCU sends", f);
      continue;
    }
    if (!can::bench::IsSentBy(f.id, can::bench::Side::kPlant)) {
      ++counters_.foreign_frames;
      Intrude("unknown id", f);
      continue;
    }
    if (pending_.size() < kMaxPendingFrames) pending_.push_back(f);
  }
}

void LockstepTcuLink::Intrude(const char* what, const hal::CanFrame& f) {
  intrusions_.Add({expected_, what, f, bus_.last_source()});
  (void)intrusions_.TakeTickFrames();  // the TCU writes no bus.log
}

bool LockstepTcuLink::SendAnswer() {
  for (const hal::CanFrame& f : answer_) {
    if (bus_.Send(f) != hal::Status::kOk) {
      error_ = "lockstep: sending the answer to tick " + std::to_string(current_) +
               " failed: " + bus_.last_error();
      return false;
    }
  }
  return true;
}

LinkResult LockstepTcuLink::CompleteTick(std::span<const hal::CanFrame> outputs) {
  answer_.clear();
  for (const hal::CanFrame& f : outputs) {
    if (can::diag::FindMessage(f.id) == nullptr) {
      answer_.push_back(f);
      continue;
    }
    ++counters_.diagnostic_frames;  // once, never part of a resent answer
    if (bus_.Send(f) != hal::Status::kOk) {
      error_ = "lockstep: sending a diagnostic response in tick " + std::to_string(current_) +
               " failed: " + bus_.last_error();
      return LinkResult::kTransportError;
    }
  }
  answer_.push_back(MakeAck(current_, answer_.size()));
  have_answer_ = true;
  expected_ = current_ + 1;
  ++counters_.ticks;
  return SendAnswer() ? LinkResult::kOk : LinkResult::kTransportError;
}

}  // namespace dct::sil
