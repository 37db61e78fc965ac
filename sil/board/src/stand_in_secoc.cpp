#include "dct/sil/board/stand_in_secoc.hpp"

#include "dct/hal/status.hpp"
#include "dct/secoc/secured_frame.hpp"

namespace dct::sil {
namespace {

static_assert(can::kPtClutchFast.secured && can::kPtClutchFast.wiring_stand_in &&
                  can::kPtClutchThermal.secured && can::kPtClutchThermal.wiring_stand_in &&
                  can::kTcuSolenoidCmd.secured && can::kTcuSolenoidCmd.wiring_stand_in,
              "the adapter handles the catalogue's three wiring stand-ins");
static_assert(can::kPtClutchFast.sender == can::Node::kDctIo &&
                  can::kPtClutchThermal.sender == can::Node::kDctIo &&
                  can::kTcuSolenoidCmd.sender == can::Node::kTcu,
              "each stand-in is secured with its sender's key");

void Count(secoc::Verification v, StandInRxCounts& c) {
  switch (v) {
    case secoc::Verification::kOk:
      ++c.accepted;
      break;
    case secoc::Verification::kWrongLength:
      ++c.wrong_length;
      break;
    case secoc::Verification::kWrongMac:
      ++c.wrong_mac;
      break;
    case secoc::Verification::kStaleFreshness:
      ++c.stale;
      break;
  }
}

}  // namespace

bool StandInSecOc::SetKeys(const secoc::KeyFile& keys) {
  const crypto::Aes128Key* tcu = keys.Find(can::Node::kTcu);
  const crypto::Aes128Key* io = keys.Find(can::Node::kDctIo);
  keyed_ = tcu != nullptr && io != nullptr;
  if (!keyed_) return false;
  tcu_key_.SetKey(*tcu);
  io_key_.SetKey(*io);
  return true;
}

bool StandInSecOc::Open(hal::CanFrame& frame) {
  const bool fast = frame.id == can::kPtClutchFast.id;
  if (!fast && frame.id != can::kPtClutchThermal.id) return true;
  StandInRxCounts& counts = fast ? fast_counts_ : thermal_counts_;
  if (!keyed_) {
    ++counts.unkeyed;
    return false;
  }
  const secoc::Verification v = fast ? secoc::OpenFrame(fast_rx_, can::kPtClutchFast, frame)
                                     : secoc::OpenFrame(thermal_rx_, can::kPtClutchThermal, frame);
  Count(v, counts);
  return v == secoc::Verification::kOk;
}

bool StandInSecOc::Secure(hal::CanFrame& frame) {
  if (!keyed_ || !hal::IsOk(secoc::SecureFrame(solenoid_tx_, can::kTcuSolenoidCmd, frame))) {
    ++solenoid_unsent_;
    return false;
  }
  ++solenoid_sent_;
  return true;
}

}  // namespace dct::sil
