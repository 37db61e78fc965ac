#pragma once
// The plant's side of the bus: turns plant outputs and driver inputs into the catalogue's
// sensor frames, and the TCU's command frames into plant inputs. It stands for the engine
// ECU's, the chassis unit's and the smart solenoid driver's CAN interfaces, so it checks
// every TCU frame (SecOC MAC and freshness for the secured ones, TCU_SOLENOID_CMD included:
// the SIL's boundary authenticates the wiring stand-ins, docs/secoc.md; then length, E2E CRC
// and counter, range) and applies their timeouts:
//   TCU_SOLENOID_CMD lost  -> both currents 0 (normally-low VFS: clutches open),
//   TCU_ENGINE_REQUEST lost -> request inactive (the ECU follows the pedal) and no engine
//                              torque intervention.
// No CAN transport here: callers move the frames (in-process, UDP, SocketCAN).

#include <cstddef>
#include <cstdint>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/plant/plant_io.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/secoc/secured_pdu.hpp"
#include "dct/sil/tick.hpp"

namespace dct::sil {

inline constexpr std::size_t kMaxSensorFramesPerTick = 3;

// What the TCU last reported in TCU_STATUS (for traces and metrics).
struct TcuStatusView {
  bool received = false;
  std::uint8_t phase = 0;
  std::uint8_t launch_mode = 0;
  bool fault_latched = false;
  std::uint8_t diagnostic_code = 0;
  std::uint8_t overrun_count = 0;
  double clutch1_torque_target_Nm = 0.0;
  double clutch2_torque_target_Nm = 0.0;
};

// What the TCU last reported in TCU_ADAPTATION (metrics.json tcu_adaptation), per clutch.
struct TcuAdaptationView {
  bool received = false;
  double kiss_pressure_Pa[2] = {0.0, 0.0};
  double friction_factor[2] = {0.0, 0.0};
  std::uint8_t adapted_launches[2] = {0, 0};
};

// What the TCU last reported in TCU_MU_SLOPE (metrics.json tcu_mu_slope), per clutch.
struct TcuMuSlopeView {
  bool received = false;
  double mu_slope_per_rad_s[2] = {0.0, 0.0};
  bool judder_prone[2] = {false, false};
  std::uint8_t slope_launches[2] = {0, 0};
};

// What the TCU last reported in TCU_CLUTCH_THERMAL (metrics.json tcu_thermal).
struct TcuThermalView {
  bool received = false;
  double temperature_C[2] = {0.0, 0.0};  // the pack temperatures the TCU last received
  bool derated[2] = {false, false};
  double launch_derating = 1.0;  // the factor on the engine speed target's excess over idle
  bool temperature_valid = false;
};

enum class TcuFrameResult : std::uint8_t {
  kApplied,       // a TCU command, status or report frame, accepted
  kUnknownId,     // not a TCU frame of the catalogue (ignored)
  kWrongLength,   // dlc differs from the catalogue
  kE2eRejected,   // CRC, counter or sequence check failed (ignored)
  kOutOfRange,    // a signal outside its declared range (ignored)
  kNotAuthentic,  // SecOC: no valid MAC for a fresh freshness value (forged or corrupted)
  kReplayed,      // SecOC: a valid MAC for an old freshness value (a replay or reorder)
};

struct BridgeCounters {
  std::uint32_t applied = 0;
  std::uint32_t unknown_id = 0;
  std::uint32_t wrong_length = 0;
  std::uint32_t e2e_rejected = 0;
  std::uint32_t out_of_range = 0;
  std::uint32_t not_authentic = 0;            // SecOC MAC failed (or not a secured frame's length)
  std::uint32_t replayed = 0;                 // SecOC: stale freshness
  std::uint32_t engine_status_sent = 0;       // secured ENGINE_STATUS frames put on the bus
  std::uint32_t vehicle_status_sent = 0;      // secured VEHICLE_STATUS frames put on the bus
  std::uint32_t pt_clutch_fast_sent = 0;      // secured PT_CLUTCH_FAST (wiring stand-in)
  std::uint32_t pt_clutch_thermal_sent = 0;   // secured PT_CLUTCH_THERMAL (wiring stand-in)
  std::uint32_t solenoid_accepted = 0;        // TCU_SOLENOID_CMD authentic (then E2E, range)
  std::uint32_t solenoid_not_authentic = 0;   // TCU_SOLENOID_CMD of those not authentic
  std::uint32_t solenoid_replayed = 0;        // TCU_SOLENOID_CMD of those replayed
  std::uint32_t solenoid_timeouts = 0;        // transitions into "solenoid command lost"
  std::uint32_t engine_request_timeouts = 0;  // transitions into "engine request lost"
};

// The TCU's engine torque intervention (TCU_ENGINE_REQUEST.TorqueRequestType / TorqueRequest)
// as last accepted; type 0 none, 1 limit, 2 set. UpdateActuators writes it into
// PlantInputs::engine_torque_request_type / engine_torque_request_Nm (the ECU model's input).
struct EngineTorqueRequestView {
  std::uint8_t type = 0;
  double torque_Nm = 0.0;
};

// Driver-side inputs the bus carries that are not plant physics.
struct DriverSwitches {
  std::uint8_t launch_mode_request = 0;  // raw can::LaunchMode (VEHICLE_STATUS)
};

class PlantBridge {
 public:
  // `keys` must hold the ECM's, the ESP's and DCT_IO's keys (this side sends as them) and the
  // TCU's (it checks the TCU's secured frames); HasKeys() tells. Not copyable: the SecOC state
  // refers to the prepared keys.
  explicit PlantBridge(const secoc::KeyFile& keys);
  PlantBridge(const PlantBridge&) = delete;
  PlantBridge& operator=(const PlantBridge&) = delete;
  [[nodiscard]] static bool HasKeys(const secoc::KeyFile& keys);

  // Frames that report the plant's state at the end of exchange period `tick` (time
  // tick * 1 ms): PT_CLUTCH_FAST every tick, ENGINE_STATUS when tick % 10 == 8,
  // VEHICLE_STATUS when tick % 10 == 4 and PT_CLUTCH_THERMAL when tick % 100 == 7. Returns
  // how many frames were written (at most kMaxSensorFramesPerTick). The frames
  // are the classic, E2E-protected ones: Secure() makes the secured ones what goes on the
  // bus, after fault injection (so an injected E2E fault is the sender's own, under a valid
  // MAC, and is found by the TCU's E2E check as before).
  std::size_t PackSensorFrames(std::uint64_t tick, const plant::PlantOutputs& outputs,
                               const plant::PlantInputs& driver, const DriverSwitches& switches,
                               hal::CanFrame (&frames)[kMaxSensorFramesPerTick]);

  // Turns the classic frame of a secured message into its 12-byte CAN FD SecOC frame (other
  // messages' frames are left as they are). False when it cannot (freshness spent).
  bool Secure(hal::CanFrame& frame);

  // One frame from the TCU, received at now_us.
  TcuFrameResult ApplyTcuFrame(const hal::CanFrame& frame, std::uint64_t now_us);

  // Writes the actuator fields of `inputs` (currents, throttle request) and the TCU's reported
  // clutch torques (TCU_STATUS, for the ESP's hill-hold) from the last accepted frames,
  // applying the timeouts at now_us. Driver and road fields are untouched.
  void UpdateActuators(std::uint64_t now_us, plant::PlantInputs& inputs);

  [[nodiscard]] const TcuStatusView& tcu_status() const { return status_; }
  [[nodiscard]] const TcuAdaptationView& tcu_adaptation() const { return adaptation_; }
  [[nodiscard]] const TcuThermalView& tcu_thermal() const { return thermal_; }
  [[nodiscard]] const TcuMuSlopeView& tcu_mu_slope() const { return mu_slope_; }
  // The torque intervention in force at the last UpdateActuators (none once the request
  // timed out).
  [[nodiscard]] const EngineTorqueRequestView& engine_torque_request() const {
    return torque_request_in_force_;
  }
  [[nodiscard]] const BridgeCounters& counters() const { return counters_; }

 private:
  struct Command {
    bool received = false;
    std::uint64_t time_us = 0;
    bool timed_out = false;
  };

  TcuFrameResult ApplySolenoidCmd(const hal::CanFrame& frame, std::uint64_t now_us);
  TcuFrameResult ApplyEngineRequest(const hal::CanFrame& frame, std::uint64_t now_us);
  TcuFrameResult ApplyStatus(const hal::CanFrame& frame, std::uint64_t now_us);
  TcuFrameResult ApplyAdaptation(const hal::CanFrame& frame);
  TcuFrameResult ApplyThermal(const hal::CanFrame& frame);
  TcuFrameResult ApplyMuSlope(const hal::CanFrame& frame);
  TcuFrameResult Count(TcuFrameResult r);

  crypto::Cmac tcu_key_;
  crypto::Cmac ecm_key_;
  crypto::Cmac esp_key_;
  crypto::Cmac io_key_;
  secoc::Transmitter engine_auth_{ecm_key_, can::kEngineStatus.e2e_data_id};
  secoc::Transmitter vehicle_auth_{esp_key_, can::kVehicleStatus.e2e_data_id};
  secoc::Transmitter fast_auth_{io_key_, can::kPtClutchFast.e2e_data_id};
  secoc::Transmitter thermal_auth_{io_key_, can::kPtClutchThermal.e2e_data_id};
  secoc::Receiver solenoid_auth_{tcu_key_, can::kTcuSolenoidCmd.e2e_data_id};
  secoc::Receiver request_auth_{tcu_key_, can::kTcuEngineRequest.e2e_data_id};
  secoc::Receiver status_auth_{tcu_key_, can::kTcuStatus.e2e_data_id};
  can::E2eSender fast_sender_;
  can::E2eSender engine_sender_;
  can::E2eSender vehicle_sender_;
  can::E2eSender thermal_sender_;
  can::E2eReceiver solenoid_receiver_;
  can::E2eReceiver engine_request_receiver_;
  can::E2eReceiver status_receiver_;
  can::E2eReceiver adaptation_receiver_;
  can::E2eReceiver thermal_receiver_;
  can::E2eReceiver mu_slope_receiver_;

  Command solenoid_;
  double solenoid1_current_A_ = 0.0;
  double solenoid2_current_A_ = 0.0;
  Command engine_request_;
  double throttle_request_ = 0.0;
  bool throttle_request_active_ = false;
  EngineTorqueRequestView torque_request_;
  EngineTorqueRequestView torque_request_in_force_;
  TcuStatusView status_;
  std::uint64_t status_time_us_ = 0;  // when the last TCU_STATUS was accepted
  TcuAdaptationView adaptation_;
  TcuThermalView thermal_;
  TcuMuSlopeView mu_slope_;
  BridgeCounters counters_;
};

}  // namespace dct::sil
