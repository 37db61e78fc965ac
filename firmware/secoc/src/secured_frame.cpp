// SecOC frames of the catalogue's secured messages; see dct/secoc/secured_frame.hpp.

#include "dct/secoc/secured_frame.hpp"

namespace dct::secoc {

hal::Status SecureFrame(Transmitter& tx, const can::MessageSpec& spec, hal::CanFrame& frame) {
  if (!spec.secured || frame.fd || frame.dlc != spec.dlc || frame.id != spec.id ||
      spec.dlc > can::kSecuredAuthenticBytes) {
    return hal::Status::kInvalidArgument;
  }
  std::uint8_t pdu[can::kSecuredAuthenticBytes] = {};
  for (std::uint8_t i = 0; i < spec.dlc; ++i) pdu[i] = frame.data[i];
  std::uint8_t secured[can::kSecuredFrameBytes] = {};
  const hal::Status s = tx.Protect(pdu, sizeof pdu, secured, sizeof secured);
  if (!hal::IsOk(s)) return s;
  for (std::uint8_t i = 0; i < can::kSecuredFrameBytes; ++i) frame.data[i] = secured[i];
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
