#pragma once
// Frozen-value detection: a sender whose alive counter keeps running while the signals it
// sends never change (a stuck sensor behind a healthy gateway, a replayed payload with a
// fresh counter). Every accepted frame (new counter, all checks passed) is compared with the
// previous one of its message over every signal bit, i.e. the payload without the E2E CRC
// and counter (bits 0..11). The check counts only while the launch makes these frames move, so
// a car at rest with constant signals never trips it: PT_CLUTCH_FAST and VEHICLE_STATUS in
// slip and synchronisation with the car rolling (the hub and output speeds grow, the
// pressures follow the torque); ENGINE_STATUS only in synchronisation (the engine is pulled
// to the hub). In slip the speed loop holds the engine at its target, and the robustness
// campaign's slow 30 % launches sent 5 identical ENGINE_STATUS frames there. Limits in frames,
// per message (docs/controller.md, "Plausibility").

#include <cstdint>

#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/tcu/diagnostic.hpp"

namespace dct::tcu {

class FrozenSignals {
 public:
  static constexpr std::uint8_t kMessages = 3;  // PT_CLUTCH_FAST, ENGINE_STATUS, VEHICLE_STATUS
  // Identical frames in a row that fail the check: 50 ms, 100 ms, 200 ms. Assumed, because in
  // the standard launches and the robustness campaign the longest runs while the check counts
  // are far shorter (docs/controller.md gives the figures).
  static constexpr std::uint16_t kLimit[kMessages] = {50, 10, 20};
  static constexpr std::uint8_t kCode[kMessages] = {
      static_cast<std::uint8_t>(Diagnostic::kPtClutchFastFrozen),
      static_cast<std::uint8_t>(Diagnostic::kEngineStatusFrozen),
      static_cast<std::uint8_t>(Diagnostic::kVehicleStatusFrozen)};
  static constexpr std::uint16_t kId[kMessages] = {can::kPtClutchFast.id, can::kEngineStatus.id,
                                                   can::kVehicleStatus.id};
  static constexpr unsigned kSignalsFromBit = 12;  // after the CRC (8) and the counter (4)

  // An accepted frame; rolling: slip or synchronisation with the car rolling; syncing:
  // synchronisation with the car rolling.
  void OnAccepted(const hal::CanFrame& frame, bool rolling, bool syncing) {
    for (std::uint8_t m = 0; m < kMessages; ++m) {
      if (frame.id != kId[m]) continue;
      const bool moving = m == 1 ? syncing : rolling;
      const std::uint64_t signals = can::LoadPayload(frame.data) >> kSignalsFromBit;
      const bool same = seen_[m] && signals == last_[m];
      seen_[m] = true;
      last_[m] = signals;
      // repeats_ counts the frames equal to the one before: a run of N frames is N - 1.
      repeats_[m] = moving && same && repeats_[m] < 0xFFFFU
                        ? static_cast<std::uint16_t>(repeats_[m] + 1U)
                        : std::uint16_t{0};
      if (repeats_[m] > longest_[m]) longest_[m] = repeats_[m];
      if (repeats_[m] + 1U >= kLimit[m] && code_ == 0) code_ = kCode[m];
    }
  }
  void Reset() { *this = FrozenSignals{}; }

  // The first message found frozen (its diagnostic), 0 while none is.
  [[nodiscard]] std::uint8_t code() const { return code_; }
  // The longest run of identical frames of message m seen while moving (tests, docs).
  [[nodiscard]] std::uint32_t longest_run(std::uint8_t m) const {
    return m < kMessages ? longest_[m] + 1U : 0U;
  }

 private:
  std::uint64_t last_[kMessages] = {0, 0, 0};
  bool seen_[kMessages] = {false, false, false};
  std::uint16_t repeats_[kMessages] = {0, 0, 0};
  std::uint16_t longest_[kMessages] = {0, 0, 0};
  std::uint8_t code_ = 0;
};

}  // namespace dct::tcu
