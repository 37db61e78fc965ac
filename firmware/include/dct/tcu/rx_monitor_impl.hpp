#pragma once
// RxMonitor definitions; included only by the per-arithmetic instantiation sources.

#include "dct/can/messages.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/rx_monitor.hpp"
#include "dct/tcu/signal_scale.hpp"

namespace dct::tcu {

namespace rx_detail {
inline constexpr const can::MessageSpec* kSpecs[kRxMessageCount] = {
    &can::kPtClutchFast, &can::kEngineStatus, &can::kVehicleStatus};
inline constexpr std::uint8_t kDiagnosticBase[kRxMessageCount] = {
    kDiagnosticPtClutchFastBase, kDiagnosticEngineStatusBase, kDiagnosticVehicleStatusBase};

// Reads one signal into a physical value; false when its raw value is out of range.
template <const can::SignalSpec& kSpec, class T>
constexpr bool Read(std::uint64_t word, T& out) {
  std::int32_t raw = 0;
  if (!ReadRaw<kSpec>(word, raw)) return false;
  out = FromScaled<T, SignalScale<kSpec>>(raw);
  return true;
}
template <const can::SignalSpec& kSpec>
constexpr bool ReadFlag(std::uint64_t word, bool& out) {
  std::int32_t raw = 0;
  if (!ReadRaw<kSpec>(word, raw)) return false;
  out = raw != 0;
  return true;
}
}  // namespace rx_detail

template <class A>
void RxMonitor<A>::Reset(std::uint64_t now_us) {
  *this = RxMonitor{};
  start_us_ = now_us;
}

template <class A>
FrameFault RxMonitor<A>::Fail(RxMessage m, FrameFault f) {
  RxHealth& h = health_[static_cast<std::uint8_t>(m)];
  ++h.rejected;
  if (h.fault == FrameFault::kNone) h.fault = f;
  if (first_fault_code_ == 0) {
    first_fault_code_ =
        FrameDiagnostic(rx_detail::kDiagnosticBase[static_cast<std::uint8_t>(m)], f);
  }
  return f;
}

template <class A>
FrameFault RxMonitor<A>::Accept(const hal::CanFrame& frame, std::uint64_t now_us,
                                std::uint8_t skipped_by_receiver) {
  std::uint8_t index = kRxMessageCount;
  for (std::uint8_t i = 0; i < kRxMessageCount; ++i) {
    if (frame.id == rx_detail::kSpecs[i]->id) index = i;
  }
  if (index == kRxMessageCount) {
    ++ignored_;
    return FrameFault::kNone;
  }
  const RxMessage m = static_cast<RxMessage>(index);
  const can::MessageSpec& spec = *rx_detail::kSpecs[index];
  if (frame.dlc != spec.dlc || frame.fd) return Fail(m, FrameFault::kWrongLength);
  const can::E2eStatus e2e = e2e_[index].Check(spec, frame, skipped_by_receiver);
  if (e2e == can::E2eStatus::kWrongCrc) return Fail(m, FrameFault::kWrongCrc);
  if (e2e == can::E2eStatus::kWrongSequence) return Fail(m, FrameFault::kWrongSequence);
  RxHealth& h = health_[index];
  if (e2e == can::E2eStatus::kRepeated) {
    ++h.repeated;
    return FrameFault::kNone;
  }
  // Decode into locals so that a frame with one bad signal changes nothing (only this
  // message's signals: a copy of all the inputs would cost more than the decode).
  const std::uint64_t word = can::LoadPayload(frame.data);
  SensorInputs<A>& in = inputs_;
  if (m == RxMessage::kPtClutchFast) {
    namespace s = can::pt_clutch_fast;
    typename A::Pressure p1{}, p2{};
    typename A::Speed drum{}, shaft1{};
    if (!(rx_detail::Read<s::kClutch1Pressure>(word, p1) &&
          rx_detail::Read<s::kClutch2Pressure>(word, p2) &&
          rx_detail::Read<s::kDrumSpeed>(word, drum) &&
          rx_detail::Read<s::kInputShaft1Speed>(word, shaft1))) {
      return Fail(m, FrameFault::kOutOfRange);
    }
    in.clutch1_pressure = p1;
    in.clutch2_pressure = p2;
    in.drum_speed = drum;
    in.shaft1_speed = shaft1;
  } else if (m == RxMessage::kEngineStatus) {
    namespace s = can::engine_status;
    typename A::Speed speed{};
    typename A::Torque torque{};
    typename A::Ratio throttle{};
    bool idle = false;
    if (!(rx_detail::Read<s::kEngineSpeed>(word, speed) &&
          rx_detail::Read<s::kEngineTorque>(word, torque) &&
          rx_detail::Read<s::kThrottlePosition>(word, throttle) &&
          rx_detail::ReadFlag<s::kIdleGovernorActive>(word, idle))) {
      return Fail(m, FrameFault::kOutOfRange);
    }
    in.engine_speed = speed;
    in.engine_torque = torque;
    in.throttle_position = throttle;
    in.idle_governor_active = idle;
  } else {
    namespace s = can::vehicle_status;
    typename A::Speed shaft2{}, output{}, wheel{};
    typename A::Ratio pedal{};
    bool brake = false;
    std::int32_t mode = 0;
    if (!(rx_detail::Read<s::kInputShaft2Speed>(word, shaft2) &&
          rx_detail::Read<s::kOutputShaftSpeed>(word, output) &&
          rx_detail::Read<s::kWheelSpeed>(word, wheel) &&
          rx_detail::Read<s::kPedalPosition>(word, pedal) &&
          rx_detail::ReadFlag<s::kBrakePressed>(word, brake) &&
          ReadRaw<s::kLaunchModeRequest>(word, mode))) {
      return Fail(m, FrameFault::kOutOfRange);
    }
    in.shaft2_speed = shaft2;
    in.output_speed = output;
    in.wheel_speed = wheel;
    in.pedal = pedal;
    in.brake_pressed = brake;
    in.launch_mode_request = static_cast<std::uint8_t>(mode);
  }
  h.last_good_us = now_us;
  h.ever_good = true;
  ++h.accepted;
  ++accepted_;
  return FrameFault::kNone;
}

template <class A>
void RxMonitor<A>::CheckTimeouts(std::uint64_t now_us) {
  for (std::uint8_t i = 0; i < kRxMessageCount; ++i) {
    const RxHealth& h = health_[i];
    const std::uint64_t since = h.ever_good ? h.last_good_us : start_us_;
    const std::uint64_t timeout_us = std::uint64_t{rx_detail::kSpecs[i]->timeout_ms} * 1000U;
    if (h.fault != FrameFault::kTimeout && now_us > since && now_us - since > timeout_us) {
      Fail(static_cast<RxMessage>(i), FrameFault::kTimeout);
    }
  }
}

}  // namespace dct::tcu
