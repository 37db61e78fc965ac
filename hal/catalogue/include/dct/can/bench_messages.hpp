#pragma once
// The bench catalogue: frames that exist only on the SIL bench, never on a vehicle bus. They
// close a lockstep tick (docs/sil.md). Kept apart from the vehicle catalogue
// (dct/can/messages.hpp) so the vehicle's contract, its DBC (docs/dct.dbc) and its bus load
// say nothing of the bench; the bench has its own DBC (docs/sil-bench.dbc).
//
// Identifiers: 0x6F0 / 0x6F8, outside the OBD/UDS diagnostic range 0x7DF..0x7EF (ISO 15765-4:
// 0x7DF functional request, 0x7E0..0x7E7 physical requests, 0x7E8..0x7EF responses; the TCU
// answers diagnostics on 0x7E1 / 0x7E9) and below 0x700, so that the bench never takes an
// address a diagnostic tool uses. Higher than every vehicle frame: on a shared bus they lose
// arbitration to the vehicle's traffic. Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "dct/can/bus.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/spec.hpp"

namespace dct::can::bench {

// 0x6F0 SIL_SYNC, 1 ms: closes a lockstep tick. Sent after that tick's sensor frames; carries
// the tick number and how many frames the plant sent in the tick. In real time the plant sends
// it too, as its clock for the TCU's bench (nothing waits for it; docs/sil.md).
namespace sil_sync {
inline constexpr SignalSpec kTick{"Tick", 0, 16, false, 1, 0, 0, 65535, ""};
inline constexpr SignalSpec kFramesInTick{"FramesInTick", 16, 8, false, 1, 0, 0, 255, ""};
inline constexpr const SignalSpec* kSignals[] = {&kTick, &kFramesInTick};
}  // namespace sil_sync
inline constexpr MessageSpec kSilSync{
    "SIL_SYNC",
    0x6F0,
    3,
    1,
    0,
    Node::kSilPlant,
    Node::kSilTcu,
    false,
    0,
    sil_sync::kSignals,
    sizeof(sil_sync::kSignals) / sizeof(void*),
    "Lockstep: end of the plant's frames for a tick (tick number modulo 2^16)"};

// 0x6F8 SIL_ACK, 1 ms: the TCU has stepped the tick and sent its frames (tick number modulo
// 2^16 and the count, so the plant detects a lost TCU frame).
namespace sil_ack {
inline constexpr SignalSpec kTick{"Tick", 0, 16, false, 1, 0, 0, 65535, ""};
inline constexpr SignalSpec kFramesInTick{"FramesInTick", 16, 8, false, 1, 0, 0, 255, ""};
inline constexpr const SignalSpec* kSignals[] = {&kTick, &kFramesInTick};
}  // namespace sil_ack
inline constexpr MessageSpec kSilAck{
    "SIL_ACK",
    0x6F8,
    3,
    1,
    0,
    Node::kSilTcu,
    Node::kSilPlant,
    false,
    0,
    sil_ack::kSignals,
    sizeof(sil_ack::kSignals) / sizeof(void*),
    "Lockstep: the TCU has stepped the tick; carries how many frames it sent in the tick"};

inline constexpr const MessageSpec* kAllMessages[] = {&kSilSync, &kSilAck};
inline constexpr std::size_t kMessageCount = sizeof(kAllMessages) / sizeof(kAllMessages[0]);

// Null when the id is not a bench frame.
constexpr const MessageSpec* FindMessage(std::uint32_t id) {
  for (const MessageSpec* m : kAllMessages) {
    if (m->id == id) return m;
  }
  return nullptr;
}

// The two processes of the bench: the TCU process (firmware and its lockstep stepper) and the
// plant process, which plays every other node.
enum class Side : std::uint8_t { kTcu, kPlant };
[[nodiscard]] constexpr Side SideOf(Node n) {
  return n == Node::kTcu || n == Node::kSilTcu ? Side::kTcu : Side::kPlant;
}

// Which process sends the frame with this id; false when no catalogue (vehicle or bench)
// knows the id.
[[nodiscard]] constexpr bool IsSentBy(std::uint32_t id, Side side) {
  const MessageSpec* m = can::FindMessage(id);
  if (m == nullptr) m = FindMessage(id);
  return m != nullptr && SideOf(m->sender) == side;
}

// Worst-case load of the SIL bus: the vehicle's messages plus the bench frames.
[[nodiscard]] constexpr double WorstCaseBusLoad(
    std::uint32_t bitrate_bit_s = kNominalBitrate_bit_s) {
  double load = 0.0;
  for (const MessageSpec* m : kAllMessages) load += WorstCaseLoad(*m, bitrate_bit_s);
  return can::WorstCaseBusLoad(bitrate_bit_s) + load;
}

}  // namespace dct::can::bench
