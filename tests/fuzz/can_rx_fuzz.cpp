// Fuzz target: catalogue decode and E2E checks on a stream of received frames, on both sides
// of the bus: the firmware's RxMonitor (length, E2E CRC / counter, range, decode into
// SensorInputs), in the float and the fixed-point build, the TCU process's I/O adapter for the
// wiring stand-ins (sil::StandInSecOc::Open: PT_CLUTCH_FAST / PT_CLUTCH_THERMAL's MAC and
// freshness, then the opened classic frame into both monitors, as the SIL board gets it) and
// the plant's PlantBridge (TCU commands and reports). Each 4-byte record header chooses a message
// (or any id), flags and a time step, then the payload follows. Flags can seal the frame with a
// correct E2E counter and CRC, so the decode behind the CRC is reached as often as the CRC check
// itself. Properties: both arithmetics give every frame the same verdict and latch the same first
// fault; every accepted value is finite and the two builds decode it to the same number; the
// plant's actuator inputs stay finite; the adapter passes a stand-in frame only as the classic
// frame of its message and counts every frame it drops, and accepts no more frames of a
// stand-in than its sender sealed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/sil/board/stand_in_secoc.hpp"
#include "dct/sil/bridge/plant_bridge.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/rx_monitor.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

using dct::tcu::FixedArith;
using dct::tcu::FloatArith;

double AsDouble(float v) {
  return static_cast<double>(v);
}
template <int kFrac>
double AsDouble(dct::tcu::fx::Q<kFrac> v) {
  return std::ldexp(static_cast<double>(v.raw()), -kFrac);
}

// The float value is finite and the fixed-point one the same number, to the float's precision.
template <typename F, typename X>
void CheckSame(F f, X x) {
  const double a = AsDouble(f);
  const double b = AsDouble(x);
  DCT_FUZZ_CHECK(std::isfinite(a));
  DCT_FUZZ_CHECK(std::fabs(a - b) <= 1e-4 * (1.0 + std::fabs(a)));
}

void CheckInputs(const dct::tcu::SensorInputs<FloatArith>& f,
                 const dct::tcu::SensorInputs<FixedArith>& x) {
  CheckSame(f.clutch1_pressure, x.clutch1_pressure);
  CheckSame(f.clutch2_pressure, x.clutch2_pressure);
  CheckSame(f.drum_speed, x.drum_speed);
  CheckSame(f.shaft1_speed, x.shaft1_speed);
  CheckSame(f.engine_speed, x.engine_speed);
  CheckSame(f.engine_torque, x.engine_torque);
  CheckSame(f.throttle_position, x.throttle_position);
  CheckSame(f.shaft2_speed, x.shaft2_speed);
  CheckSame(f.output_speed, x.output_speed);
  CheckSame(f.wheel_speed, x.wheel_speed);
  CheckSame(f.pedal, x.pedal);
  DCT_FUZZ_CHECK(f.idle_governor_active == x.idle_governor_active);
  DCT_FUZZ_CHECK(f.brake_pressed == x.brake_pressed);
  DCT_FUZZ_CHECK(f.launch_mode_request == x.launch_mode_request);
  DCT_FUZZ_CHECK(f.pedal >= 0.0F && f.pedal <= 1.0F);
  DCT_FUZZ_CHECK(f.throttle_position >= 0.0F && f.throttle_position <= 1.0F);
}

// The bridge's SecOC keys: from a fixed seed, so every run of an input is the same.
dct::secoc::KeyFile FuzzKeys() {
  std::mt19937 rng(13);
  dct::secoc::KeyFile keys;
  for (const dct::can::Node node :
       {dct::can::Node::kTcu, dct::can::Node::kEcm, dct::can::Node::kEsp, dct::can::Node::kDctIo}) {
    dct::secoc::NodeKey& k = keys.keys[keys.count++];
    k.node = node;
    for (std::uint8_t& b : k.key) b = static_cast<std::uint8_t>(rng() | 1U);
  }
  return keys;
}

constexpr std::uint8_t kFdLengths[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16};

enum Flag : std::uint8_t {
  kSealCounter = 1U << 0U,   // write the next E2E counter of the message
  kSealCrc = 1U << 1U,       // write the correct E2E CRC
  kFd = 1U << 2U,            // a CAN FD frame
  kCatalogueDlc = 1U << 3U,  // the catalogue's length instead of the record's
  kSecure = 1U << 4U         // SecOC-secure a secured message's frame as its sender would
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dct::fuzz::FuzzInput in(data, size);
  dct::tcu::RxMonitor<FloatArith> float_rx;
  dct::tcu::RxMonitor<FixedArith> fixed_rx;
  static const dct::secoc::KeyFile kKeys = FuzzKeys();
  dct::sil::PlantBridge bridge(kKeys);
  dct::can::E2eSender senders[dct::can::kMessageCount];
  static const dct::crypto::Cmac kTcuKey(*kKeys.Find(dct::can::Node::kTcu));
  static const dct::crypto::Cmac kEcmKey(*kKeys.Find(dct::can::Node::kEcm));
  static const dct::crypto::Cmac kEspKey(*kKeys.Find(dct::can::Node::kEsp));
  static const dct::crypto::Cmac kIoKey(*kKeys.Find(dct::can::Node::kDctIo));
  dct::secoc::Transmitter authenticators[dct::can::kMessageCount] = {
      {kIoKey, dct::can::kPtClutchFast.e2e_data_id},  // wiring stand-in, DCT_IO's key
      {kEcmKey, dct::can::kEngineStatus.e2e_data_id},
      {kEspKey, dct::can::kVehicleStatus.e2e_data_id},
      {kIoKey, dct::can::kPtClutchThermal.e2e_data_id},  // wiring stand-in
      {kTcuKey, dct::can::kTcuSolenoidCmd.e2e_data_id},  // wiring stand-in, the TCU's key
      {kTcuKey, dct::can::kTcuEngineRequest.e2e_data_id},
      {kTcuKey, dct::can::kTcuStatus.e2e_data_id},
      {kTcuKey, 0},   // TCU_ADAPTATION: not secured
      {kTcuKey, 0},   // TCU_MU_SLOPE: not secured
      {kTcuKey, 0}};  // TCU_CLUTCH_THERMAL: not secured
  static_assert(dct::can::kMessageCount == 10,
                "one authenticator per message, in kAllMessages order");
  dct::sil::StandInSecOc stand_ins;
  DCT_FUZZ_CHECK(stand_ins.SetKeys(kKeys));
  std::uint64_t sealed_fast = 0;
  std::uint64_t sealed_thermal = 0;
  std::uint64_t now_us = 0;
  float_rx.Reset(now_us);
  fixed_rx.Reset(now_us);
  constexpr std::size_t kMaxFrames = 512;  // bounds the time per input
  for (std::size_t n = 0; n < kMaxFrames && !in.empty(); ++n) {
    const std::uint8_t selector = in.Byte();
    const std::uint8_t flags = in.Byte();
    const std::uint8_t length = in.Byte();
    now_us += std::uint64_t{in.Byte()} * 250U;
    dct::hal::CanFrame frame;
    const std::size_t index = selector % (dct::can::kMessageCount + 2U);  // 2 of 12: any id
    const dct::can::MessageSpec* spec =
        index < dct::can::kMessageCount ? dct::can::kAllMessages[index] : nullptr;
    frame.id = spec != nullptr ? spec->id : (in.U16() & dct::hal::kCanStandardIdMax);
    frame.fd = (flags & kFd) != 0;
    frame.dlc = frame.fd ? kFdLengths[length % sizeof(kFdLengths)]
                         : static_cast<std::uint8_t>(length % (dct::hal::kCanMaxDlc + 1U));
    if (spec != nullptr && (flags & kCatalogueDlc) != 0) frame.dlc = spec->dlc;
    in.Bytes(frame.data, frame.dlc);
    frame.timestamp_us = now_us;
    if (spec != nullptr && spec->has_e2e && (flags & kSealCounter) != 0) {
      senders[index].Protect(*spec, frame);  // counter and CRC
    }
    if (spec != nullptr && spec->has_e2e && (flags & kSealCrc) != 0) {
      frame.data[0] = dct::can::E2eCrc(frame.data, spec->dlc, spec->e2e_data_id);
    }
    if (spec != nullptr && spec->secured && (flags & kSecure) != 0 &&
        dct::hal::IsOk(dct::secoc::SecureFrame(authenticators[index], *spec, frame))) {
      sealed_fast += spec == &dct::can::kPtClutchFast ? 1U : 0U;
      sealed_thermal += spec == &dct::can::kPtClutchThermal ? 1U : 0U;
    }

    // The SIL's boundary for the stand-ins: what passes is the classic frame of its message.
    const bool stand_in =
        frame.id == dct::can::kPtClutchFast.id || frame.id == dct::can::kPtClutchThermal.id;
    dct::hal::CanFrame opened = frame;
    if (stand_in && stand_ins.Open(opened)) {
      const dct::can::MessageSpec& m = *dct::can::FindMessage(opened.id);
      DCT_FUZZ_CHECK(!opened.fd && opened.dlc == m.dlc);
      DCT_FUZZ_CHECK(float_rx.Accept(opened, now_us) == fixed_rx.Accept(opened, now_us));
    } else {
      DCT_FUZZ_CHECK(!stand_in || (opened.id == frame.id && opened.dlc == frame.dlc &&
                                   opened.fd == frame.fd));  // a dropped frame is unchanged
    }
    const dct::sil::StandInRxCounts& fc = stand_ins.pt_clutch_fast();
    const dct::sil::StandInRxCounts& tc = stand_ins.pt_clutch_thermal();
    DCT_FUZZ_CHECK(fc.accepted <= sealed_fast && tc.accepted <= sealed_thermal);
    DCT_FUZZ_CHECK(fc.unkeyed == 0 && tc.unkeyed == 0);

    const dct::tcu::FrameFault f = float_rx.Accept(frame, now_us);
    const dct::tcu::FrameFault x = fixed_rx.Accept(frame, now_us);
    DCT_FUZZ_CHECK(f == x);
    float_rx.CheckTimeouts(now_us);
    fixed_rx.CheckTimeouts(now_us);
    DCT_FUZZ_CHECK(float_rx.first_fault_code() == fixed_rx.first_fault_code());
    CheckInputs(float_rx.inputs(), fixed_rx.inputs());

    const dct::sil::TcuFrameResult r = bridge.ApplyTcuFrame(frame, now_us);
    const dct::sil::TcuStatusView& status = bridge.tcu_status();
    if (r == dct::sil::TcuFrameResult::kApplied) {
      DCT_FUZZ_CHECK(std::isfinite(status.clutch1_torque_target_Nm) &&
                     std::isfinite(status.clutch2_torque_target_Nm));
    }
    const dct::sil::TcuAdaptationView& adaptation = bridge.tcu_adaptation();
    for (int k = 0; k < 2; ++k) {  // what an accepted TCU_ADAPTATION left: finite, in range
      DCT_FUZZ_CHECK(std::isfinite(adaptation.kiss_pressure_Pa[k]) &&
                     std::isfinite(adaptation.friction_factor[k]) &&
                     adaptation.adapted_launches[k] <= 7U);
      DCT_FUZZ_CHECK(std::isfinite(bridge.tcu_thermal().temperature_C[k]));
      DCT_FUZZ_CHECK(std::isfinite(bridge.tcu_mu_slope().mu_slope_per_rad_s[k]) &&
                     bridge.tcu_mu_slope().slope_launches[k] <= 7U);
    }
    DCT_FUZZ_CHECK(std::isfinite(bridge.tcu_thermal().launch_derating));
    dct::plant::PlantInputs actuators;
    bridge.UpdateActuators(now_us, actuators);
    DCT_FUZZ_CHECK(std::isfinite(actuators.solenoid1_current_A) &&
                   std::isfinite(actuators.solenoid2_current_A) &&
                   std::isfinite(actuators.throttle_request) &&
                   std::isfinite(actuators.engine_torque_request_Nm));
  }
  return 0;
}
