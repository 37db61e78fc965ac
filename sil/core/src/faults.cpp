#include "dct/sil/faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "dct/can/bench_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {
namespace {

constexpr double kTicksPerSecond = 1.0e6 / static_cast<double>(kTickPeriod_us);
constexpr double kMaxFaultTime_s = 1.0e5;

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

}  // namespace

ParsedFault ParseFault(const std::string& text) {
  const std::string usage = "fault '" + text +
                            "': expected KIND:ID@TIME_S, KIND one of "
                            "drop, corrupt, lose (e.g. drop:PT_CLUTCH_FAST@1.5)";
  const std::size_t colon = text.find(':');
  const std::size_t at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) return {{}, usage};
  const std::string kind = text.substr(0, colon);
  const std::string id_text = text.substr(colon + 1, at - colon - 1);
  const std::string time_text = text.substr(at + 1);
  FaultSpec f;
  f.text = text;
  if (kind == "drop") {
    f.kind = FaultKind::kDrop;
  } else if (kind == "corrupt") {
    f.kind = FaultKind::kCorrupt;
  } else if (kind == "lose") {
    f.kind = FaultKind::kLose;
  } else {
    return {{}, usage};
  }
  const auto id = ParseId(id_text);
  if (!id)
    return {{}, "fault '" + text + "': '" + id_text + "' is not a catalogue message name or 0xID"};
  if (*id == can::bench::kSilSync.id) {
    // The bench's own frame: losing one is a lockstep fault the protocol must recover from;
    // dropping or corrupting it would test nothing but the run's end.
    if (f.kind != FaultKind::kLose) {
      return {{}, "fault '" + text + "': SIL_SYNC can only be lost once (lose:SIL_SYNC@T)"};
    }
  } else if (const can::MessageSpec* m = can::FindMessage(*id);
             m == nullptr || can::bench::SideOf(m->sender) != can::bench::Side::kPlant) {
    return {{},
            "fault '" + text + "': '" + id_text +
                "' is not a frame the plant sends (PT_CLUTCH_FAST, ENGINE_STATUS, "
                "VEHICLE_STATUS, or SIL_SYNC for lose)"};
  }
  f.id = *id;
  double t = 0.0;
  const auto r = std::from_chars(time_text.data(), time_text.data() + time_text.size(), t);
  if (r.ec != std::errc{} || r.ptr != time_text.data() + time_text.size() || !std::isfinite(t) ||
      t < 0.0 || t > kMaxFaultTime_s) {
    return {{}, "fault '" + text + "': time '" + time_text + "' is not a number of seconds >= 0"};
  }
  f.tick = static_cast<std::uint64_t>(std::llround(t * kTicksPerSecond));
  return {f, ""};
}

std::vector<std::uint32_t> FaultInjector::Apply(std::uint64_t tick,
                                                std::vector<hal::CanFrame>& frames) {
  std::vector<std::uint32_t> lose;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (tick < f.tick) continue;
    if (f.id == can::bench::kSilSync.id) {  // sent after the frames, by the lockstep link
      if (!fired_[i]) {
        lose.push_back(f.id);
        fired_[i] = true;
      }
      continue;
    }
    const auto it = std::find_if(frames.begin(), frames.end(),
                                 [&](const hal::CanFrame& fr) { return fr.id == f.id; });
    if (it == frames.end()) continue;
    switch (f.kind) {
      case FaultKind::kDrop:
        frames.erase(it);
        ++dropped_;
        break;
      case FaultKind::kCorrupt:
        if (!fired_[i]) {
          it->data[0] = static_cast<std::uint8_t>(~it->data[0]);
          fired_[i] = true;
          ++corrupted_;
        }
        break;
      case FaultKind::kLose:
        if (!fired_[i]) {
          lose.push_back(f.id);
          fired_[i] = true;
        }
        break;
    }
  }
  return lose;
}

}  // namespace dct::sil
