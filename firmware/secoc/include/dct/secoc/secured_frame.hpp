#pragma once
// A catalogue message's SecOC frame (docs/secoc.md, "Frames on the bus"): the classic frame of
// a secured message (dlc bytes, E2E protected) becomes a 12-byte CAN FD frame
//
//   bytes 0..7   the authentic PDU: the dlc payload bytes, zero-padded to 8
//   byte  8      freshness value mod 2^8
//   bytes 9..11  AES-128-CMAC bits 0..23 over Data ID || bytes 0..7 || 32-bit freshness
//
// and back. The Data ID is the message's E2E Data ID (= its CAN id). Freestanding C++17.

#include <cstdint>

#include "dct/can/spec.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"
#include "dct/secoc/secured_pdu.hpp"

namespace dct::secoc {

static_assert(can::kSecuredAuthenticBytes + kAuthenticatorBytes == can::kSecuredFrameBytes &&
                  hal::IsCanFdLength(can::kSecuredFrameBytes) &&
                  can::kSecuredFreshnessBit == 8 * can::kSecuredAuthenticBytes &&
                  can::kSecuredMacBit == can::kSecuredFreshnessBit + 8,
              "the catalogue's secured layout is profile 1 over 8 authentic bytes");

// Turns `frame` (the message's classic frame, signals and E2E in place) into its secured
// CAN FD frame. kInvalidArgument when the message is not secured or the frame is not its
// classic frame; kResourceExhausted when the freshness counter is spent. On error the frame
// is unchanged.
hal::Status SecureFrame(Transmitter& tx, const can::MessageSpec& spec, hal::CanFrame& frame);

// Checks a received frame of a secured message. On kOk `frame` becomes the classic frame the
// E2E check and the decoder expect (dlc bytes, not FD); a frame that is not a 12-byte FD
// frame is kWrongLength; otherwise the receiver's result (nothing changes on failure).
[[nodiscard]] Verification OpenFrame(Receiver& rx, const can::MessageSpec& spec,
                                     hal::CanFrame& frame);

}  // namespace dct::secoc
