#pragma once
// The diagnostic frames of the vehicle bus: ISO 15765-2 (ISO-TP) frames carrying ISO 14229-1
// (UDS) between a tester and the TCU (docs/diagnostics.md). Event-driven (cycle 0: sent only
// while a tester talks), no E2E (ISO-TP has its own sequence numbers and timeouts) and no
// signals of their own: every byte is ISO-TP protocol control information or UDS data. Kept
// apart from the cyclic messages of dct/can/messages.hpp so the cyclic bus load, the E2E
// receivers and the plant's frames say nothing of them; docs/dct.dbc lists both.
//
// Identifiers (ISO 15765-4): 0x7DF functional request to every ECU, 0x7E1 the physical request
// to the transmission, 0x7E9 its response (request + 8). Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "dct/can/spec.hpp"

namespace dct::can::diag {

inline constexpr MessageSpec kFunctionalRequest{
    "DIAG_FUNCTIONAL_REQ",
    0x7DF,
    8,
    0,
    0,
    Node::kTester,
    Node::kTcu,
    false,
    0,
    nullptr,
    0,
    "UDS functional request to all ECUs (ISO-TP single frames only)"};
inline constexpr MessageSpec kTcuRequest{
    "DIAG_TCU_REQ",
    0x7E1,
    8,
    0,
    0,
    Node::kTester,
    Node::kTcu,
    false,
    0,
    nullptr,
    0,
    "UDS physical request to the TCU, ISO-TP; also the tester's flow control"};
inline constexpr MessageSpec kTcuResponse{
    "DIAG_TCU_RESP",
    0x7E9,
    8,
    0,
    0,
    Node::kTcu,
    Node::kTester,
    false,
    0,
    nullptr,
    0,
    "UDS response of the TCU, ISO-TP (padding 0xCC); also the TCU's flow control"};

inline constexpr const MessageSpec* kAllMessages[] = {&kFunctionalRequest, &kTcuRequest,
                                                      &kTcuResponse};
inline constexpr std::size_t kMessageCount = sizeof(kAllMessages) / sizeof(kAllMessages[0]);

// Null when the id is not a diagnostic frame.
constexpr const MessageSpec* FindMessage(std::uint32_t id) {
  for (const MessageSpec* m : kAllMessages) {
    if (m->id == id) return m;
  }
  return nullptr;
}

// A request the TCU serves (functional or physical).
[[nodiscard]] constexpr bool IsRequest(std::uint32_t id) {
  return id == kFunctionalRequest.id || id == kTcuRequest.id;
}

}  // namespace dct::can::diag
