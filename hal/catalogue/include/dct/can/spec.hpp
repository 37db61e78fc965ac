#pragma once
// The shapes of the CAN message catalogue: what a signal and a message declare.
// Freestanding C++17: included by the firmware and by every host tool alike.

#include <cstddef>
#include <cstdint>

namespace dct::can {

// Every signal in this catalogue is Intel (little-endian) byte order: start_bit is the LSB
// position counted from bit 0 of byte 0, as in DBC "@1".
enum class ByteOrder : std::uint8_t { kLittleEndian };

// The ECUs that send and receive messages, named for what they stand for. In the SIL the plant
// process (dct-plant) plays every node but the TCU; the last two exist only on the bench
// (dct/can/bench_messages.hpp).
enum class Node : std::uint8_t {
  kTcu,       // TCU: transmission control unit, the firmware (in SIL: dct-tcu)
  kEcm,       // ECM: engine control module (engine speed and torque, throttle)
  kEsp,       // ESP: brake and stability control (wheel speed, brake switch)
  kDctIo,     // DCT_IO: the transmission's sensors and solenoid driver (the SIL's I/O stand-in)
  kSilPlant,  // bench only: the plant process closing a lockstep tick
  kSilTcu,    // bench only: the TCU process acknowledging a tick
  kTester,  // a diagnostic tester (scan tool) on the vehicle bus (dct/can/diagnostic_messages.hpp)
};

// The DBC node name (BU_).
[[nodiscard]] constexpr const char* NodeName(Node n) {
  switch (n) {
    case Node::kTcu:
      return "TCU";
    case Node::kEcm:
      return "ECM";
    case Node::kEsp:
      return "ESP";
    case Node::kDctIo:
      return "DCT_IO";
    case Node::kSilPlant:
      return "SIL_PLANT";
    case Node::kSilTcu:
      return "SIL_TCU";
    case Node::kTester:
      return "TESTER";
  }
  return "?";
}

// One entry of a signal's value table (DBC VAL_): the meaning of a raw value.
struct ValueName {
  std::uint32_t raw;
  const char* name;  // upper-case identifier, e.g. "SAFE"
};

struct SignalSpec {
  const char* name;          // DBC signal name
  std::uint8_t start_bit;    // LSB position, Intel numbering
  std::uint8_t length_bits;  // 1..32
  bool is_signed;            // two's complement raw value
  double scale;              // physical = raw * scale + offset
  double offset;
  double minimum;  // physical range the sender guarantees; outside = invalid
  double maximum;
  const char* unit;  // SI unit of the physical value ("" when dimensionless)
  ByteOrder byte_order = ByteOrder::kLittleEndian;
  const ValueName* values = nullptr;  // value table of an enumerated signal (else null)
  std::size_t value_count = 0;
};

// A signal with a value table: every raw value it may carry has a name.
template <std::size_t N>
[[nodiscard]] constexpr SignalSpec Enumerated(SignalSpec s, const ValueName (&values)[N]) {
  s.values = values;
  s.value_count = N;
  return s;
}

// AUTOSAR E2E profile 01 placement used by every protected message here:
// CRC-8 SAE J1850 in byte 0, 4-bit alive counter in the low nibble of byte 1.
inline constexpr std::uint8_t kE2eCrcStartBit = 0;
inline constexpr std::uint8_t kE2eCounterStartBit = 8;

struct MessageSpec {
  const char* name;          // DBC message name
  std::uint16_t id;          // 11-bit identifier
  std::uint8_t dlc;          // payload bytes
  std::uint16_t cycle_ms;    // nominal transmission period
  std::uint16_t timeout_ms;  // receiver declares the message lost after this age
  Node sender;
  Node receiver;  // the node that acts on it (the TCU listens to every other node's frames)
  bool has_e2e;   // CRC + counter per AUTOSAR E2E profile 01
  std::uint16_t e2e_data_id;  // folded into the CRC, never sent
  const SignalSpec* const* signals;
  std::size_t signal_count;
  const char* comment;
  // A vehicle-network message authenticated SecOC style (docs/secoc.md): sent as a 12-byte
  // CAN FD frame, the dlc bytes above zero-padded to 8, then 8 freshness bits and a 24-bit
  // truncated AES-128-CMAC (kSecuredFrameBytes). dlc stays the E2E-protected payload.
  bool secured = false;
  // A wiring stand-in (docs/can-bus.md, "Bus"): on a board a wire between the TCU and the
  // transmission, in the SIL a frame on a shared host bus. Secured like the vehicle frames,
  // but its MAC is made and checked at the SIL's boundary (the TCU process's I/O adapter,
  // dct/sil/board/stand_in_secoc.hpp, and the plant), never by the firmware, which gets and
  // gives the classic frame as a board's I/O would (docs/secoc.md, "The wiring stand-ins").
  bool wiring_stand_in = false;
};

// The layout of a secured message's frame (docs/secoc.md, "Frames on the bus").
inline constexpr std::uint8_t kSecuredAuthenticBytes = 8;  // the authentic PDU, zero-padded
inline constexpr std::uint8_t kSecuredFreshnessBit = 64;   // FV mod 2^8, byte 8
inline constexpr std::uint8_t kSecuredMacBit = 72;         // MAC bits 0..23, bytes 9..11
inline constexpr std::uint8_t kSecuredFrameBytes = 12;     // a CAN FD length

// The length of the message's frame on the bus: 12 (CAN FD) when secured, else its dlc.
[[nodiscard]] constexpr std::uint8_t FrameLength(const MessageSpec& m) {
  return m.secured ? kSecuredFrameBytes : m.dlc;
}

}  // namespace dct::can
