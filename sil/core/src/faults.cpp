#include "dct/sil/faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstring>

#include "dct/can/bench_messages.hpp"
#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

constexpr double kTicksPerSecond = 1.0e6 / static_cast<double>(kTickPeriod_us);
constexpr double kMaxFaultTime_s = 1.0e5;
constexpr double kMaxDelay_s = 10.0;
constexpr std::uint32_t kMaxCanId = 0x7FF;           // 11-bit identifiers (the catalogue's)
constexpr std::uint64_t kForeignFrameLag_ticks = 2;  // forge, replay: 2 ms after the genuine
// replay: the genuine frame of this many cycles before (50 ms for a 10 ms message).
constexpr std::size_t kReplayAge_frames = 5;
constexpr double kForgedCurrent_A = 2.0;  // forge:TCU_SOLENOID_CMD, hal::kSolenoidCurrentMax_uA
constexpr const char* kPlantProcess = "dct-plant";
constexpr const char* kTcuProcess = "dct-tcu";

constexpr const char* kUsage =
    "expected KIND:ID@TIME_S, KIND one of drop, corrupt, lose, delay (delay:ID@T,SECONDS), "
    "freeze, range (range:ID.SIGNAL@T), offset (offset:ID.SIGNAL@T,VALUE), forge, replay, "
    "silence (silence:NODE@T), flood, kill or stop (kill:dct-plant@T, kill:dct-tcu@T); "
    "e.g. drop:PT_CLUTCH_FAST@1.5 (docs/sil.md, \"Fault injection\")";

std::optional<std::uint32_t> ParseId(const std::string& s) {
  for (const can::MessageSpec* m : can::kAllMessages) {
    if (s == m->name) return m->id;
  }
  for (const can::MessageSpec* m : can::bench::kAllMessages) {
    if (s == m->name) return m->id;
  }
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    std::uint32_t id = 0;
    const auto r = std::from_chars(s.data() + 2, s.data() + s.size(), id, 16);
    if (r.ec == std::errc{} && r.ptr == s.data() + s.size()) return id;
  }
  return std::nullopt;
}

bool ParseNumber(const std::string& s, double& value) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(value);
}

bool NeedsValue(FaultKind k) {
  return k == FaultKind::kDelay || k == FaultKind::kOffset;
}
bool IsForeign(FaultKind k) {  // a foreign node's frames: forge, replay
  return k == FaultKind::kForge || k == FaultKind::kReplay;
}
bool NeedsSignal(FaultKind k) {
  return k == FaultKind::kRange || k == FaultKind::kOffset;
}

std::optional<FaultKind> ParseKind(const std::string& s) {
  static constexpr struct {
    const char* name;
    FaultKind kind;
  } kKinds[] = {{"drop", FaultKind::kDrop},     {"corrupt", FaultKind::kCorrupt},
                {"lose", FaultKind::kLose},     {"delay", FaultKind::kDelay},
                {"freeze", FaultKind::kFreeze}, {"range", FaultKind::kRange},
                {"offset", FaultKind::kOffset}, {"forge", FaultKind::kForge},
                {"replay", FaultKind::kReplay}, {"silence", FaultKind::kSilence},
                {"flood", FaultKind::kFlood},   {"kill", FaultKind::kKill},
                {"stop", FaultKind::kStop}};
  for (const auto& k : kKinds) {
    if (s == k.name) return k.kind;
  }
  return std::nullopt;
}

// The raw value just outside the signal's declared range that its field can still carry.
std::optional<std::uint32_t> OutOfRangeRaw(const can::SignalSpec& s) {
  if (s.is_signed) return std::nullopt;
  const std::int64_t field_max = (std::int64_t{1} << s.length_bits) - 1;
  if (can::RawMaximum(s) < field_max) return static_cast<std::uint32_t>(can::RawMaximum(s) + 1);
  if (can::RawMinimum(s) > 0) return static_cast<std::uint32_t>(can::RawMinimum(s) - 1);
  return std::nullopt;
}

// The message's CRC after its payload was changed: a sender's own fault keeps E2E intact.
void ReprotectCrc(const can::MessageSpec& m, hal::CanFrame& f) {
  f.data[0] = can::E2eCrc(f.data, m.dlc, m.e2e_data_id);
}

// The signals of `from` (all but CRC and counter) into `to`, CRC recomputed.
void CopySignals(const can::MessageSpec& m, const hal::CanFrame& from, hal::CanFrame& to) {
  to.data[1] = static_cast<std::uint8_t>((from.data[1] & 0xF0U) | (to.data[1] & 0x0FU));
  for (std::size_t i = 2; i < m.dlc; ++i) to.data[i] = from.data[i];
  ReprotectCrc(m, to);
}

// A forgery of a genuine secured frame by a node without the key: what the attacker
// sent (VEHICLE_STATUS: pedal 100 %, brake released; TCU_SOLENOID_CMD: both valves at 2 A;
// PT_CLUTCH_FAST: both pressures 0; other messages their genuine signals),
// the next E2E counter with a correct CRC, the next freshness value's low byte, and the
// genuine frame's MAC bits inverted: a guess without the key, right by chance 1 in 2^24 per
// frame, as any forger's (the campaign's forge cells would then show the forgery accepted).
hal::CanFrame Forge(const can::MessageSpec& m, const hal::CanFrame& genuine) {
  hal::CanFrame f = genuine;
  if (m.id == can::kVehicleStatus.id) {
    can::InsertRaw(
        f.data, can::vehicle_status::kPedalPosition,
        static_cast<std::uint32_t>(can::RawMaximum(can::vehicle_status::kPedalPosition)));
    can::InsertRaw(f.data, can::vehicle_status::kBrakePressed, 0);
  } else if (m.id == can::kTcuSolenoidCmd.id) {
    // Both valves driven at the driver's 2 A limit: the attack closed clutch 1.
    (void)can::EncodeInto(f.data, can::tcu_solenoid_cmd::kSolenoid1Current, kForgedCurrent_A);
    (void)can::EncodeInto(f.data, can::tcu_solenoid_cmd::kSolenoid2Current, kForgedCurrent_A);
  } else if (m.id == can::kPtClutchFast.id) {
    // Both pressure sensors read 0: the TCU's pressure loops would drive the currents up.
    (void)can::EncodeInto(f.data, can::pt_clutch_fast::kClutch1Pressure, 0.0);
    (void)can::EncodeInto(f.data, can::pt_clutch_fast::kClutch2Pressure, 0.0);
  }
  const auto counter =
      static_cast<std::uint8_t>((can::E2eCounter(f.data) + 1U) % can::kE2eCounterModulo);
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0xF0U) | counter);
  ReprotectCrc(m, f);
  constexpr std::size_t kFv = can::kSecuredFreshnessBit / 8U;
  constexpr std::size_t kMac = can::kSecuredMacBit / 8U;
  f.data[kFv] = static_cast<std::uint8_t>(f.data[kFv] + 1U);
  for (std::size_t i = kMac; i < can::kSecuredFrameBytes; ++i) {
    f.data[i] = static_cast<std::uint8_t>(~f.data[i]);
  }
  return f;
}

// Appends the held frames due by `tick` (in the order they were held).
void Release(std::deque<FaultInjector::Held>& held, std::uint64_t tick,
             std::vector<hal::CanFrame>& frames) {
  while (!held.empty() && held.front().due_tick <= tick) {
    hal::CanFrame f = held.front().frame;
    f.timestamp_us = tick * kTickPeriod_us;
    frames.push_back(f);
    held.pop_front();
  }
}

template <class Pred>
std::uint64_t EraseIf(std::vector<hal::CanFrame>& frames, Pred pred) {
  const auto end = std::remove_if(frames.begin(), frames.end(), pred);
  const auto n = static_cast<std::uint64_t>(frames.end() - end);
  frames.erase(end, frames.end());
  return n;
}

}  // namespace

bool IsProcessFault(const FaultSpec& f) {
  return f.kind == FaultKind::kKill || f.kind == FaultKind::kStop;
}

bool IsTcuProcessFault(const FaultSpec& f) {
  return IsProcessFault(f) && f.on_tcu;
}

int ProcessFaultSignal(const FaultSpec& f) {
  if (!IsProcessFault(f)) return 0;
  return f.kind == FaultKind::kKill ? SIGKILL : SIGSTOP;
}

ParsedFault ParseFault(const std::string& text) {
  const std::string bad = "fault '" + text + "': ";
  const std::string usage = bad + kUsage;
  const std::size_t colon = text.find(':');
  const std::size_t at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) return {{}, usage};
  const auto kind = ParseKind(text.substr(0, colon));
  if (!kind) return {{}, usage};
  std::string target = text.substr(colon + 1, at - colon - 1);
  std::string time_text = text.substr(at + 1);
  std::string value_text;
  if (const std::size_t comma = time_text.find(','); comma != std::string::npos) {
    value_text = time_text.substr(comma + 1);
    time_text.resize(comma);
    if (!NeedsValue(*kind)) {
      return {{}, bad + "'," + value_text + "': only delay and offset take a value"};
    }
  } else if (NeedsValue(*kind)) {
    return {{},
            bad + (*kind == FaultKind::kDelay
                       ? "delay needs its length: delay:ID@T,SECONDS (e.g. ,0.1)"
                       : "offset needs the value to add: offset:ID.SIGNAL@T,VALUE")};
  }
  FaultSpec f;
  f.kind = *kind;
  f.text = text;

  std::string signal_name;
  if (const std::size_t dot = target.find('.'); dot != std::string::npos) {
    signal_name = target.substr(dot + 1);
    target.resize(dot);
  }
  if (NeedsSignal(f.kind) && signal_name.empty()) {
    return {{},
            bad +
                "range and offset name a signal: KIND:MESSAGE.SIGNAL@T (e.g. "
                "range:VEHICLE_STATUS.PedalPosition@1.0)"};
  }
  if (!NeedsSignal(f.kind) && !signal_name.empty()) {
    return {{},
            bad + "'" + target + "." + signal_name +
                "': only range and offset name a signal; this kind takes a message"};
  }

  if (IsProcessFault(f)) {
    if (target != kPlantProcess && target != kTcuProcess) {
      return {{}, bad + "'" + target + "': kill and stop name the process dct-plant or dct-tcu"};
    }
    f.on_tcu = target == kTcuProcess;
  } else if (f.kind == FaultKind::kSilence) {
    bool known = false;
    for (const can::Node n : {can::Node::kDctIo, can::Node::kEcm, can::Node::kEsp}) {
      if (target == can::NodeName(n)) {
        f.node = n;
        known = true;
      }
    }
    if (!known) {
      return {{}, bad + "'" + target + "' is not a node the plant plays (DCT_IO, ECM, ESP)"};
    }
  } else if (f.kind == FaultKind::kFlood) {
    const auto id = ParseId(target);
    if (!id || *id > kMaxCanId) {
      return {{},
              bad + "'" + target +
                  "' is not an 11-bit CAN id (0x000 .. 0x7FF) or a "
                  "catalogue message name"};
    }
    f.id = *id;
  } else {
    const auto id = ParseId(target);
    if (!id) {
      return {{}, bad + "'" + target + "' is not a catalogue message name or 0xID"};
    }
    if (*id == can::bench::kSilSync.id) {
      // The bench's own frame: losing one is a lockstep fault the protocol must recover
      // from; anything else would test nothing but the run's end.
      if (f.kind != FaultKind::kLose) {
        return {{}, bad + "SIL_SYNC can only be lost once (lose:SIL_SYNC@T)"};
      }
    } else if (const can::MessageSpec* m = can::FindMessage(*id);
               m == nullptr ||
               (can::bench::SideOf(m->sender) != can::bench::Side::kPlant && !IsForeign(f.kind))) {
      return {{},
              bad + "'" + target +
                  "' is not a frame the plant sends (PT_CLUTCH_FAST, ENGINE_STATUS, "
                  "VEHICLE_STATUS, PT_CLUTCH_THERMAL, or SIL_SYNC for lose; forge and replay "
                  "also take the TCU's secured frames, at the plant's receiver)"};
    } else if (IsForeign(f.kind) && !m->secured) {
      return {{},
              bad + "'" + target +
                  "' is not SecOC-secured (forge and replay: the secured messages, e.g. "
                  "VEHICLE_STATUS, PT_CLUTCH_FAST, TCU_SOLENOID_CMD; an unsecured frame with a "
                  "valid E2E is offset or freeze)"};
    } else if (NeedsSignal(f.kind)) {
      for (std::size_t i = 0; i < m->signal_count; ++i) {
        if (signal_name == m->signals[i]->name) f.signal = m->signals[i];
      }
      if (f.signal == nullptr) {
        std::string names;
        for (std::size_t i = 2; i < m->signal_count; ++i) {  // past CRC and counter
          names += (names.empty() ? "" : ", ") + std::string(m->signals[i]->name);
        }
        return {{},
                bad + "'" + signal_name + "' is not a signal of " + m->name + " (" + names + ")"};
      }
      if (f.signal->start_bit < 12) {  // CRC (byte 0) and counter (low nibble of byte 1)
        return {{},
                bad + "'" + signal_name + "' is E2E protection, not data (corrupt breaks the CRC)"};
      }
      if (f.kind == FaultKind::kRange && !OutOfRangeRaw(*f.signal)) {
        return {{},
                bad + "'" + signal_name + "' has no raw value outside its declared range (" +
                    std::to_string(f.signal->minimum) + " .. " + std::to_string(f.signal->maximum) +
                    " " + f.signal->unit + " covers its whole field)"};
      }
      if (f.kind == FaultKind::kOffset && f.signal->values != nullptr) {
        return {{},
                bad + "'" + signal_name +
                    "' is an enumerated signal; offset needs a "
                    "physical one"};
      }
    }
    f.id = *id;
  }

  double t = 0.0;
  if (!ParseNumber(time_text, t) || t < 0.0 || t > kMaxFaultTime_s) {
    return {{}, bad + "time '" + time_text + "' is not a number of seconds >= 0"};
  }
  f.tick = static_cast<std::uint64_t>(std::llround(t * kTicksPerSecond));
  if (f.kind == FaultKind::kDelay) {
    double d = 0.0;
    if (!ParseNumber(value_text, d) || d < kTickPeriod_s || d > kMaxDelay_s) {
      return {{}, bad + "delay '" + value_text + "' is not a number of seconds from 0.001 to 10"};
    }
    f.delay_ticks = static_cast<std::uint64_t>(std::llround(d * kTicksPerSecond));
  } else if (f.kind == FaultKind::kOffset) {
    if (!ParseNumber(value_text, f.offset) || f.offset == 0.0) {
      return {{},
              bad + "offset '" + value_text + "' is not a finite number other than 0 (" +
                  f.signal->unit + ")"};
    }
  }
  return {f, ""};
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults)
    : faults_(std::move(faults)), state_(faults_.size()) {}

std::vector<std::uint32_t> FaultInjector::Apply(std::uint64_t tick,
                                                std::vector<hal::CanFrame>& frames) {
  std::vector<std::uint32_t> lose;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    State& s = state_[i];
    const auto of_id = [&](const hal::CanFrame& fr) { return fr.id == f.id; };
    if (tick < f.tick) {
      if (f.kind == FaultKind::kFreeze) {
        const auto it = std::find_if(frames.begin(), frames.end(), of_id);
        if (it != frames.end()) s.last_before = *it;
      }
      continue;
    }
    if (f.id == can::bench::kSilSync.id && f.kind == FaultKind::kLose) {
      if (!s.fired) {  // sent after the frames, by the lockstep link
        lose.push_back(f.id);
        s.fired = true;
      }
      continue;
    }
    const can::MessageSpec* m = can::FindMessage(f.id);
    const auto it = std::find_if(frames.begin(), frames.end(), of_id);
    switch (f.kind) {
      case FaultKind::kDrop:
        counters_.dropped += EraseIf(frames, of_id);
        break;
      case FaultKind::kCorrupt:
        if (!s.fired && it != frames.end()) {
          it->data[0] = static_cast<std::uint8_t>(~it->data[0]);
          s.fired = true;
          ++counters_.corrupted;
        }
        break;
      case FaultKind::kLose:
        if (!s.fired && it != frames.end()) {
          lose.push_back(f.id);
          s.fired = true;
        }
        break;
      case FaultKind::kDelay:
        for (const hal::CanFrame& fr : frames) {
          if (fr.id == f.id) s.held.push_back({tick + f.delay_ticks, fr});
        }
        counters_.delayed += EraseIf(frames, of_id);
        Release(s.held, tick, frames);
        break;
      case FaultKind::kFreeze:
        if (it != frames.end() && s.last_before) {
          CopySignals(*m, *s.last_before, *it);
          ++counters_.frozen;
        }
        break;
      case FaultKind::kRange:
        if (!s.fired && it != frames.end()) {
          can::InsertRaw(it->data, *f.signal, *OutOfRangeRaw(*f.signal));
          ReprotectCrc(*m, *it);
          s.fired = true;
          ++counters_.out_of_range;
        }
        break;
      case FaultKind::kOffset:
        if (it != frames.end()) {
          const double v = can::DecodePhysical<double>(it->data, *f.signal) + f.offset;
          (void)can::EncodeInto(it->data, *f.signal, v);  // clamped: a valid, wrong value
          ReprotectCrc(*m, *it);
          ++counters_.offset;
        }
        break;
      case FaultKind::kSilence:
        counters_.dropped += EraseIf(frames, [&](const hal::CanFrame& fr) {
          const can::MessageSpec* sent = can::FindMessage(fr.id);
          return sent != nullptr && sent->sender == f.node;
        });
        break;
      case FaultKind::kFlood:
        counters_.flooded += EraseIf(frames, [&](const hal::CanFrame& fr) { return fr.id > f.id; });
        break;
      case FaultKind::kForge:
      case FaultKind::kReplay:
      case FaultKind::kKill:
      case FaultKind::kStop:
        break;  // ApplyOnBus, ProcessSignalDue
    }
  }
  return lose;
}

void FaultInjector::ApplyOnBus(std::uint64_t tick, std::vector<hal::CanFrame>& frames) {
  ApplyForeign(tick, frames, can::bench::Side::kPlant);
}

void FaultInjector::ApplyOnReceive(std::uint64_t tick, std::vector<hal::CanFrame>& frames) {
  ApplyForeign(tick, frames, can::bench::Side::kTcu);
}

void FaultInjector::ApplyForeign(std::uint64_t tick, std::vector<hal::CanFrame>& frames,
                                 can::bench::Side sender) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!IsForeign(f.kind)) continue;
    const can::MessageSpec* m = can::FindMessage(f.id);
    if (m == nullptr || can::bench::SideOf(m->sender) != sender) continue;
    State& s = state_[i];
    std::vector<hal::CanFrame> genuine;
    for (const hal::CanFrame& fr : frames) {
      if (fr.id == f.id && fr.fd) genuine.push_back(fr);
    }
    for (const hal::CanFrame& g : genuine) {
      if (f.kind == FaultKind::kForge) {
        if (tick >= f.tick) {
          s.held.push_back({tick + kForeignFrameLag_ticks, Forge(*m, g)});
          ++counters_.forged;
        }
        continue;
      }
      if (tick >= f.tick && s.history.size() == kReplayAge_frames) {
        s.held.push_back({tick + kForeignFrameLag_ticks, s.history.front()});
        ++counters_.replayed;
      }
      s.history.push_back(g);
      if (s.history.size() > kReplayAge_frames) s.history.pop_front();
    }
    Release(s.held, tick, frames);
  }
}

int FaultInjector::ProcessSignalDue(std::uint64_t tick) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!IsProcessFault(faults_[i]) || IsTcuProcessFault(faults_[i]) || state_[i].fired ||
        tick < faults_[i].tick) {
      continue;
    }
    state_[i].fired = true;
    return ProcessFaultSignal(faults_[i]);
  }
  return 0;
}

}  // namespace dct::sil
