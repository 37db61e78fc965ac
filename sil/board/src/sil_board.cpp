#include "dct/sil/board/sil_board.hpp"

#include <cstring>

#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"

namespace dct::sil {

hal::Status SilCan::Send(const hal::CanFrame& frame) {
  if (!hal::IsWellFormed(frame)) return hal::Status::kInvalidArgument;
  if (tx_.size() >= kTxCapacity) {
    ++tx_overflow_;
    return hal::Status::kResourceExhausted;
  }
  tx_.push_back(frame);
  return hal::Status::kOk;
}

hal::Status SilCan::Receive(hal::CanFrame& out) {
  return rx_.Pop(out);
}

hal::Status SilCan::SetAcceptanceFilter(std::uint8_t index, std::uint32_t id, std::uint32_t mask) {
  return filters_.Set(index, id, mask);
}

bool SilCan::Push(const hal::CanFrame& frame) {
  if (!filters_.Accepts(frame.id)) return false;
  if (!hal::IsOk(rx_.Push(frame))) {
    ++rx_overflow_;
    return false;
  }
  return true;
}

hal::Status SilSolenoids::SetCurrentCommand(hal::SolenoidChannel channel,
                                            std::uint32_t current_uA) {
  const auto index = static_cast<std::size_t>(channel);
  if (index >= current_uA_.size()) return hal::Status::kInvalidArgument;
  hal::Status status = hal::Status::kOk;
  if (current_uA > hal::kSolenoidCurrentMax_uA) {
    current_uA = hal::kSolenoidCurrentMax_uA;
    status = hal::Status::kOutOfRange;
  }
  current_uA_[index] = current_uA;
  updated_ = true;
  return status;
}

bool SilSolenoids::PackFrame(hal::CanFrame& frame) {
  if (!updated_) return false;
  updated_ = false;
  constexpr double kAmpsPerMicroamp = 1e-6;
  frame = {};
  frame.id = can::kTcuSolenoidCmd.id;
  frame.dlc = can::kTcuSolenoidCmd.dlc;
  // The driver limit (2 A) is inside the signal range, so these never saturate.
  can::EncodeInto(frame.data, can::tcu_solenoid_cmd::kSolenoid1Current,
                  static_cast<double>(current_uA_[0]) * kAmpsPerMicroamp);
  can::EncodeInto(frame.data, can::tcu_solenoid_cmd::kSolenoid2Current,
                  static_cast<double>(current_uA_[1]) * kAmpsPerMicroamp);
  sender_.Protect(can::kTcuSolenoidCmd, frame);
  return true;
}

hal::Status SilNv::Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const {
  if (offset > kSize || length > kSize - offset) return hal::Status::kOutOfRange;
  std::memcpy(dst, bytes_.data() + offset, length);
  return hal::Status::kOk;
}

hal::Status SilNv::Write(std::size_t offset, const std::uint8_t* src, std::size_t length) {
  if (offset > kSize || length > kSize - offset) return hal::Status::kOutOfRange;
  std::memcpy(bytes_.data() + offset, src, length);
  return hal::Status::kOk;
}

}  // namespace dct::sil
