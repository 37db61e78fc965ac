// SecOC frames of the catalogue's secured messages; see dct/secoc/secured_frame.hpp.

#include "dct/secoc/secured_frame.hpp"

namespace dct::secoc {

hal::Status SecureFrame(Transmitter& tx, const can::MessageSpec& spec, hal::CanFrame& frame) {
  if (!spec.secured || frame.fd || frame.dlc != spec.dlc || frame.id != spec.id ||
      spec.dlc > can::kSecuredAuthenticBytes) {
    return hal::Status::kInvalidArgument;
  }
  if (tx.last_sent() == kFreshnessMax) return hal::Status::kResourceExhausted;  // unchanged
  // In place: the authentic PDU is the payload zero-padded to 8 bytes, the authenticator
  // follows it (no copies of the frame on the MAC path).
  for (std::uint8_t i = spec.dlc; i < can::kSecuredAuthenticBytes; ++i) frame.data[i] = 0;
  const hal::Status s =
      tx.Protect(frame.data, can::kSecuredAuthenticBytes, frame.data, sizeof frame.data);
  if (!hal::IsOk(s)) return s;
  frame.dlc = can::kSecuredFrameBytes;
  frame.fd = true;
  return hal::Status::kOk;
}

Verification OpenFrame(Receiver& rx, const can::MessageSpec& spec, hal::CanFrame& frame) {
  if (!frame.fd || frame.dlc != can::kSecuredFrameBytes) return rx.CountWrongLength();
  const Verification v = rx.Verify(frame.data, can::kSecuredFrameBytes);
  if (v != Verification::kOk) return v;
  for (std::uint8_t i = spec.dlc; i < hal::kCanFdMaxLength; ++i) frame.data[i] = 0;
  frame.dlc = spec.dlc;
  frame.fd = false;
  return v;
}

}  // namespace dct::secoc
