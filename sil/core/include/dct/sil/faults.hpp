#pragma once
// Fault injection on the plant's frames (tests and demonstrations), from command-line specs:
//   drop:ID@T     from time T (s) on, frame ID is no longer sent (a lost ECU / sensor frame)
//   corrupt:ID@T  the first frame ID sent at or after T has its E2E CRC byte inverted
//   lose:ID@T     the first frame ID at or after T is kept off the wire once; lockstep must
//                 detect the loss and resend, so the run's results do not change
// ID is a catalogue name (PT_CLUTCH_FAST) or a hexadecimal id (0x100). Only frames the plant
// sends can be named; the bench's SIL_SYNC only with lose (the tick's frames arrive, the
// SYNC that completes them does not). Faults act on simulated time, so they are deterministic.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dct/hal/can_frame.hpp"

namespace dct::sil {

enum class FaultKind : std::uint8_t { kDrop, kCorrupt, kLose };

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  std::uint32_t id = 0;
  std::uint64_t tick = 0;  // 1 ms ticks
  std::string text;        // as given, for reports
};

struct ParsedFault {
  std::optional<FaultSpec> fault;
  std::string error;  // names what is wrong with the spec
};

[[nodiscard]] ParsedFault ParseFault(const std::string& text);

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<FaultSpec> faults) : faults_(std::move(faults)) {
    fired_.assign(faults_.size(), false);
  }

  // Applies drop and corrupt faults to a tick's frames (in place; dropped frames removed).
  // Returns the ids to lose once in this tick (for LockstepPlantLink::LoseOnce).
  std::vector<std::uint32_t> Apply(std::uint64_t tick, std::vector<hal::CanFrame>& frames);

  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t corrupted() const { return corrupted_; }
  [[nodiscard]] const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  std::vector<FaultSpec> faults_;
  std::vector<bool> fired_;
  std::uint64_t dropped_ = 0;
  std::uint64_t corrupted_ = 0;
};

}  // namespace dct::sil
