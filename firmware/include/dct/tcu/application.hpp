#pragma once
// The TCU application: thin glue (PX4 module shape) around the pure algorithms. It owns the
// fixed-step scheduler, receive supervision, the calibration, the launch controller and the
// transmit path, and is bound to its hardware at compile time through a Board (hal/board.hpp).
//
// HOW TO INSTANTIATE (SIL TCU process, MCU replay target, tests):
//   float build:        link dct_firmware_float;  tcu::Application<MyBoard, tcu::FloatArith>
//   fixed-point build:  link dct_firmware_fixed;  tcu::Application<MyBoard, tcu::FixedArith>
//   tcu::Application<MyBoard> uses tcu::BuildArith: FixedArith when DCT_TCU_ARITH_FIXED is
//   defined (dct_firmware_fixed defines it for its users), FloatArith otherwise. A binary that
//   links both libraries must name the arithmetic explicitly.
//
//   MyBoard board;                       // members can, tick, solenoids, watchdog, nv
//   tcu::Application<MyBoard, tcu::FloatArith> app(board);
//   if (!hal::IsOk(app.Init())) { ... }  // a bad calibration is already the safe state
//   each 1 ms of tick time: push received frames into board.can, advance board.tick, app.Poll()
//
// Scheduling: the first Poll() runs the 1 ms task at once (at whatever NowUs() says, t = 0 in
// the SIL) and every 1000 us of tick time after that. One 1 ms run per Poll at most: periods
// that passed without a run are counted as overruns (TCU_STATUS.OverrunCount) and skipped,
// never caught up in a burst. The cadence follows tick time, not the count of runs: period k
// (k = runs + overruns) belongs to 10 ms window k / 10, and the strategy task runs, before the
// clutch task, on the first run in each window (periods 0, 10, 20 ... when none is missed; a
// missed period 10 moves it to period 11, never to period 20), so overruns do not stretch it.
//
// Order inside a 1 ms run: drain received frames (the secured ones wait for their MAC check) ->
// MAC checks (none in a strategy run) -> timeouts -> (10 ms) strategy -> clutch task -> solenoid
// currents -> (1st / 2nd run after the strategy) TCU_ENGINE_REQUEST / TCU_STATUS -> adaptation
// (adaptation.hpp; TCU_ADAPTATION every 100 ms, adaptation_frame.hpp) -> thermal derating and
// TCU_CLUTCH_THERMAL (slot 7, thermal.hpp) -> diagnostics
// (dct/tcu/diagnostic_port.hpp: UDS on 0x7E1 / 0x7E9 and 0x7DF, at most one frame a run) ->
// task check-in -> watchdog kick. The kick is withheld when a task did not check in
// (dct/tcu/task_supervisor.hpp): that latches TASK_SUPERVISION, and on a target the watchdog
// then resets the core; a start after a watchdog reset latches WATCHDOG_RESET (the safe state
// for that operation cycle: a TCU that reset itself does not launch again until the next
// power-on or ECUReset). Plausibility (plausibility.hpp, frozen_signal.hpp) runs after the
// clutch task. A fault found in a run sets the safe state in that same run: currents 0 at once,
// or the safe ramp (safe_ramp.hpp) for the faults whose reaction is the ramp
// (fault_reaction.hpp). An accepted ECUReset restarts the application at the start of the run after
// its response went out, as a power-on would (the fault memory and the SecOC freshness are kept).
//
// SecOC (docs/secoc.md): ENGINE_STATUS and VEHICLE_STATUS arrive as 12-byte CAN FD frames with
// a 24-bit CMAC; the MAC is checked before E2E, and a frame failing it is dropped and counted
// (ENGINE_/VEHICLE_STATUS_WRONG_MAC latched after kMacStrikesToLatch). The keys come from the
// NV key store (key_store_nv.hpp); without a valid one Init latches KEY_STORE. One MAC costs
// about 700 instructions on the Cortex-M4 (docs/porting.md, section 4), so the strategy run
// computes none, no other run more than two, and a diagnostic request is served only in a run
// without one: a received frame is checked in the
// first run after it was drained that is not a strategy run (the SIL's ECM and ESP send them
// 8 and 4 ms after it), and the two frames the strategy packs go out secured in the two runs
// after it.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "dct/bytes/little_endian.hpp"
#include "dct/can/messages.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/hal/assert.hpp"
#include "dct/hal/board.hpp"
#include "dct/hal/status.hpp"
#include "dct/secoc/key_store.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/secoc/secured_pdu.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/adaptation_frame.hpp"
#include "dct/tcu/adaptation_nv.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/diagnostic.hpp"
#include "dct/tcu/diagnostic_port.hpp"
#include "dct/tcu/fault_reaction.hpp"
#include "dct/tcu/frozen_signal.hpp"
#include "dct/tcu/key_store_nv.hpp"
#include "dct/tcu/launch_controller.hpp"
#include "dct/tcu/plausibility.hpp"
#include "dct/tcu/rx_monitor.hpp"
#include "dct/tcu/safe_ramp.hpp"
#include "dct/tcu/signal_scale.hpp"
#include "dct/tcu/task_periods.hpp"
#include "dct/tcu/task_supervisor.hpp"
#include "dct/tcu/thermal.hpp"
#include "dct/tcu/tx_frames.hpp"
#include "dct/uds/live_data.hpp"

namespace dct::tcu {

#if defined(DCT_TCU_ARITH_FIXED)
using BuildArith = FixedArith;
#else
using BuildArith = FloatArith;
#endif

inline constexpr std::size_t kMaxRxFramesPerRun = 16;   // bounded drain per 1 ms run
inline constexpr std::uint32_t kDtcRecordPhase = 5;     // fault memory on the 6th, 16th ... run
inline constexpr std::uint32_t kPlausibilityPhase = 3;  // signal checks on the 4th, 14th ... run
// Frames without a valid MAC (or not even the secured frame's length) on one secured message
// before its WRONG_MAC diagnostic is latched: a single corrupted frame is dropped and counted,
// a forger's stream is a fault (assumed, docs/secoc.md: at 10 ms per genuine frame, 3 strikes
// are a few frames of an attack, and one bit error on a CAN bus is already rare).
inline constexpr std::uint32_t kMacStrikesToLatch = 3;
// Accepted frames of that message that clear its strikes (1 s of genuine traffic).
inline constexpr std::uint32_t kMacStrikeClearFrames = 100;

// The secured messages the TCU receives (index into the SecOC state), and their counts.
enum class SecuredRx : std::uint8_t { kEngineStatus = 0, kVehicleStatus = 1 };
inline constexpr std::uint8_t kSecuredRxCount = 2;
struct SecOcRxCounts {
  std::uint32_t accepted = 0;
  std::uint32_t wrong_mac = 0;     // forged, corrupted or out of synchronisation
  std::uint32_t stale = 0;         // a genuine MAC for an old freshness value: a replay
  std::uint32_t wrong_length = 0;  // not a 12-byte CAN FD frame
  std::uint32_t superseded = 0;    // a newer frame arrived before this one was checked
};

template <class Board, class Arith = BuildArith>
class Application {
  static_assert(hal::IsBoard<Board>(), "Board must provide can, tick, solenoids, watchdog, nv");

 public:
  using A = Arith;

  explicit Application(Board& board) : board_(board) {}

  // Reads and checks the calibration from board.nv, derives the controller parameters and
  // sets the CAN acceptance filters. A bad block: safe state with the diagnostic latched,
  // returns kDataLoss (the application keeps running and reporting; it never crashes). The
  // first Init after a watchdog reset: WATCHDOG_RESET latched, returns kFailedPrecondition.
  [[nodiscard]] hal::Status Init();

  // Runs whatever is due at board.tick.NowUs(); see the scheduling notes above.
  void Poll();

  // --- observers (tests, SIL traces) -------------------------------------------------------
  [[nodiscard]] Phase phase() const { return ctl_.state().phase; }
  [[nodiscard]] LaunchMode mode() const { return ctl_.state().mode; }
  [[nodiscard]] std::uint8_t diagnostic() const { return diagnostic_; }
  [[nodiscard]] bool fault_latched() const { return fault_latched_; }
  // clutch: 0 or 1 (anything else is a programmer error: DCT_ASSERT).
  [[nodiscard]] typename A::Torque clutch_torque_target(int clutch) const {
    DCT_ASSERT(clutch == 0 || clutch == 1);
    return ctl_.state().clutch_torque[clutch];
  }
  [[nodiscard]] std::uint32_t current_command_uA(int clutch) const {
    DCT_ASSERT(clutch == 0 || clutch == 1);
    return current_uA_[clutch];
  }
  [[nodiscard]] typename A::Ratio throttle_request() const { return ctl_.state().throttle; }
  [[nodiscard]] bool throttle_request_active() const { return ctl_.state().throttle_active; }
  [[nodiscard]] std::uint32_t overrun_count() const { return overruns_; }
  [[nodiscard]] std::uint32_t strategy_runs() const { return strategy_runs_; }
  [[nodiscard]] std::uint32_t withheld_kicks() const { return withheld_kicks_; }
  [[nodiscard]] const TaskSupervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] std::uint32_t clutch_task_runs() const { return runs_; }
  [[nodiscard]] std::uint32_t send_failures() const { return send_failures_; }
  [[nodiscard]] const SensorInputs<A>& inputs() const { return rx_.inputs(); }
  [[nodiscard]] const RxMonitor<A>& rx() const { return rx_; }
  [[nodiscard]] const ControllerState<A>& controller() const { return ctl_.state(); }
  [[nodiscard]] const ControllerParams<A>& params() const { return params_; }
  [[nodiscard]] const CalibrationBlock& calibration() const { return calibration_; }
  [[nodiscard]] const Adaptation<A>& adaptation() const { return adapt_; }
  [[nodiscard]] AdaptationSource adaptation_source() const { return adapt_source_; }
  [[nodiscard]] const Thermal<A>& thermal() const { return thermal_; }
  [[nodiscard]] const DiagnosticPort& diagnostics() const { return diag_; }
  [[nodiscard]] std::uint32_t launches() const { return launches_; }
  [[nodiscard]] const Plausibility<A>& plausibility() const { return plaus_; }
  [[nodiscard]] const FrozenSignals& frozen() const { return frozen_; }
  [[nodiscard]] bool safe_ramping() const { return ramp_.ramping(); }
  [[nodiscard]] bool keys_ok() const { return keys_ok_; }
  [[nodiscard]] SecOcRxCounts secoc_counts(SecuredRx m) const;

 private:
  void Latch(std::uint8_t code);
  void Restart();
  void FillLiveData(uds::LiveData& v) const;
  void DrainReceived(std::uint64_t now_us);
  // rx_.Accept, and the frozen-signal check fed with every frame it accepted.
  void AcceptFrame(const hal::CanFrame& frame, std::uint64_t now_us,
                   std::uint8_t skipped_by_receiver = 0);
  [[nodiscard]] Diagnostic LoadKeys();
  bool AuthenticateOne(std::uint64_t now_us);
  void SendSecured(hal::CanFrame& frame, secoc::Transmitter& tx, const can::MessageSpec& spec);
  void WriteSolenoids();
  void SendSlowFrames();
  void LoadAdaptation();
  void Adapt(const SensorInputs<A>& in, bool strategy_ran, bool light_run, bool quiet_run);
  void SuperviseAndKick();
  void CheckPlausibility(const SensorInputs<A>& in, std::uint32_t window_slot);

  Board& board_;
  CalibrationBlock calibration_ = DefaultCalibration();
  ControllerParams<A> params_{};
  RxMonitor<A> rx_{};
  Plausibility<A> plaus_{};
  FrozenSignals frozen_{};
  SafeRamp ramp_{};
  LaunchController<A> ctl_{};
  Adaptation<A> adapt_{};
  AdaptationSource adapt_source_ = AdaptationSource::kCalibration;
  bool adapt_apply_pending_ = false;   // a launch moved the estimates: apply them in ready
  AdaptationNvWriter adapt_writer_{};  // ... and write them to NV, over quiet runs
  can::E2eSender engine_request_tx_{};
  can::E2eSender status_tx_{};
  can::E2eSender adaptation_tx_{};
  can::E2eSender mu_slope_tx_{};
  Thermal<A> thermal_{};
  can::E2eSender thermal_tx_{};
  // SecOC: the keys (TCU's own to send, ECM's and ESP's to check), one receiver per secured
  // message received and one transmitter per secured message sent. Their freshness values
  // survive an ECUReset; a power-on starts them at 0 (docs/secoc.md, "Synchronisation").
  bool keys_ok_ = false;
  crypto::Cmac tcu_key_{};
  crypto::Cmac ecm_key_{};
  crypto::Cmac esp_key_{};
  secoc::Receiver auth_rx_[kSecuredRxCount] = {
      secoc::Receiver{ecm_key_, can::kEngineStatus.e2e_data_id},
      secoc::Receiver{esp_key_, can::kVehicleStatus.e2e_data_id}};
  secoc::Transmitter request_auth_{tcu_key_, can::kTcuEngineRequest.e2e_data_id};
  secoc::Transmitter status_auth_{tcu_key_, can::kTcuStatus.e2e_data_id};
  hal::CanFrame pending_rx_[kSecuredRxCount]{};  // drained, MAC not yet checked
  bool pending_rx_valid_[kSecuredRxCount] = {false, false};
  std::uint32_t superseded_[kSecuredRxCount] = {0, 0};
  // Superseded since the last authentic frame: the E2E check must not count them as lost.
  std::uint8_t unchecked_since_accept_[kSecuredRxCount] = {0, 0};
  std::uint32_t mac_strikes_[kSecuredRxCount] = {0, 0};
  std::uint32_t accepted_since_strike_[kSecuredRxCount] = {0, 0};
  hal::CanFrame pending_request_{};  // packed by the strategy run, sent secured after it
  hal::CanFrame pending_status_{};
  bool request_due_ = false;
  bool status_due_ = false;
  bool initialised_ = false;
  bool fault_latched_ = false;
  std::uint8_t diagnostic_ = static_cast<std::uint8_t>(Diagnostic::kNone);
  bool started_ = false;
  std::uint64_t next_due_us_ = 0;
  std::uint32_t runs_ = 0;
  std::uint32_t overruns_ = 0;
  std::uint32_t next_strategy_period_ = 0;  // first period of the next 10 ms window
  std::uint32_t strategy_runs_ = 0;
  std::uint32_t withheld_kicks_ = 0;
  TaskSupervisor supervisor_{{1, kStrategyDivider}};
  bool reset_cause_checked_ = false;  // the reset cause is a power-on question, asked once
  std::uint32_t send_failures_ = 0;
  std::uint32_t current_uA_[2] = {0, 0};
  // Diagnostics. diag_ms_ counts 1 ms periods since power-on and is never reset (the UDS
  // timers, e.g. the security delay, run across an ECUReset).
  DiagnosticPort diag_{};
  std::uint32_t diag_ms_ = 0;
  std::uint32_t calibration_crc_ = 0;
  std::uint32_t launches_ = 0;
  Phase last_phase_ = Phase::kReady;
};

// ---------------------------------------------------------------------------------------

template <class Board, class Arith>
hal::Status Application<Board, Arith>::Init() {
  rx_.Reset(board_.tick.NowUs());
  fault_latched_ = false;
  diagnostic_ = static_cast<std::uint8_t>(Diagnostic::kNone);
  initialised_ = false;
  std::uint8_t bytes[kCalibrationBlockBytes] = {};
  Diagnostic d = Diagnostic::kNone;
  if (board_.nv.size() < kCalibrationBlockBytes ||
      !hal::IsOk(board_.nv.Read(0, bytes, kCalibrationBlockBytes))) {
    d = Diagnostic::kCalibrationReadFailed;
    calibration_ = DefaultCalibration();
  } else {
    d = ParseCalibration(bytes, kCalibrationBlockBytes, calibration_);
    calibration_crc_ = dct::bytes::GetU32(&bytes[kCalibrationBlockBytes - 4]);
  }
  const Diagnostic key_diagnostic = LoadKeys();
  if (d == Diagnostic::kNone) d = key_diagnostic;
  const std::uint16_t ids[kRxMessageCount] = {can::kPtClutchFast.id, can::kEngineStatus.id,
                                              can::kVehicleStatus.id};
  for (std::uint8_t i = 0; i < kRxMessageCount; ++i) {
    hal::IgnoreError(board_.can.SetAcceptanceFilter(i, ids[i], hal::kCanStandardIdMax));
  }
  hal::IgnoreError(board_.can.SetAcceptanceFilter(kRxMessageCount, can::diag::kTcuRequest.id,
                                                  hal::kCanStandardIdMax));
  hal::IgnoreError(board_.can.SetAcceptanceFilter(
      kRxMessageCount + 1, can::diag::kFunctionalRequest.id, hal::kCanStandardIdMax));
  hal::IgnoreError(board_.can.SetAcceptanceFilter(kRxMessageCount + 2, can::kPtClutchThermal.id,
                                                  hal::kCanStandardIdMax));
  diag_.RecordInit(static_cast<std::uint8_t>(d));
  params_ = DeriveParams<A>(calibration_);  // the defaults when the block was bad
  plaus_.Reset(params_);
  frozen_.Reset();
  ramp_.Cut();
  adapt_.Reset(calibration_, params_);
  if (d == Diagnostic::kNone) LoadAdaptation();
  thermal_.Reset(params_, board_.tick.NowUs());
  ctl_.Reset(params_);
  supervisor_.Reset();
  if (d != Diagnostic::kNone) {
    Latch(static_cast<std::uint8_t>(d));
    return hal::Status::kDataLoss;
  }
  if (!reset_cause_checked_) {
    reset_cause_checked_ = true;
    const bool bitten = board_.watchdog.LastResetCause() == hal::ResetCause::kWatchdog;
    diag_.RecordResetCause(bitten);
    if (bitten) {
      Latch(static_cast<std::uint8_t>(Diagnostic::kWatchdogReset));
      return hal::Status::kFailedPrecondition;
    }
  }
  initialised_ = true;
  return hal::Status::kOk;
}

// The SecOC keys from the NV key store: the TCU's own and those of the ECM and ESP, or
// KEY_STORE (no frame can then be sent or accepted: the safe state).
template <class Board, class Arith>
Diagnostic Application<Board, Arith>::LoadKeys() {
  keys_ok_ = false;
  std::uint8_t bytes[secoc::kKeyStoreRecordBytes] = {};
  secoc::KeyFile keys;
  if (board_.nv.size() < kKeyStoreNvOffset + secoc::kKeyStoreRecordBytes ||
      !hal::IsOk(board_.nv.Read(kKeyStoreNvOffset, bytes, sizeof bytes)) ||
      secoc::ParseKeyStore(bytes, keys) != secoc::KeyStoreResult::kOk) {
    return Diagnostic::kKeyStore;
  }
  const crypto::Aes128Key* tcu = keys.Find(can::kTcuStatus.sender);
  const crypto::Aes128Key* ecm = keys.Find(can::kEngineStatus.sender);
  const crypto::Aes128Key* esp = keys.Find(can::kVehicleStatus.sender);
  if (tcu == nullptr || ecm == nullptr || esp == nullptr) return Diagnostic::kKeyStore;
  tcu_key_.SetKey(*tcu);
  ecm_key_.SetKey(*ecm);
  esp_key_.SetKey(*esp);
  keys_ok_ = true;
  return Diagnostic::kNone;
}

// The stored adaptation (adaptation_nv.hpp) if its block and every value pass their checks;
// otherwise the calibration's values stand.
template <class Board, class Arith>
void Application<Board, Arith>::LoadAdaptation() {
  std::uint8_t bytes[kAdaptationBlockBytes] = {};
  adapt_source_ = AdaptationSource::kCalibration;
  if (board_.nv.size() < kAdaptationNvOffset + kAdaptationBlockBytes ||
      !hal::IsOk(board_.nv.Read(kAdaptationNvOffset, bytes, kAdaptationBlockBytes))) {
    return;
  }
  ClutchAdaptationRecord records[2];
  adapt_source_ = ParseAdaptation(bytes, records);
  if (adapt_source_ != AdaptationSource::kStored) return;
  if (!adapt_.Load(records)) {
    adapt_source_ = AdaptationSource::kRejected;
    return;
  }
  adapt_.Apply(params_);
}

// After the clutch task: the 10 ms observation; new estimates are applied in ready (never
// under a launch) and written to NV. Neither the lock-up fit nor the write is done whole in one
// run (docs/porting.md, "The adapting launch"): the fit advances one stage in each light run
// (no strategy task, no MAC: slots 3, 5, 6, 7, 9 in the SIL; 5 stages per clutch fitted), the
// write one stage in each quiet run (light, and neither the plausibility checks nor the
// fault-memory record: slots 6, 7, 9) without a fit stage, once the fit is done. The fit
// advances after a fault too, so what is adapted never depends on when it was computed.
template <class Board, class Arith>
void Application<Board, Arith>::Adapt(const SensorInputs<A>& in, bool strategy_ran, bool light_run,
                                      bool quiet_run) {
  const bool fit_now = light_run && adapt_.fit_pending();
  if (fit_now && adapt_.FitStep() == FitStatus::kUpdated) {
    adapt_apply_pending_ = true;
    adapt_writer_.Request();
  }
  if (fault_latched_) return;
  if (strategy_ran && adapt_.ObserveDeferred(in, ctl_.state())) {  // finished a late fit
    adapt_apply_pending_ = true;
    adapt_writer_.Request();
  }
  if (adapt_apply_pending_ && ctl_.state().phase == Phase::kReady) {
    adapt_.Apply(params_);
    adapt_apply_pending_ = false;
  }
  if (quiet_run && !fit_now && adapt_writer_.busy() && !adapt_.fit_pending() &&
      adapt_writer_.Step(adapt_, board_.nv) == NvWriteStatus::kFailed) {
    ++send_failures_;
  }
}

template <class Board, class Arith>
void Application<Board, Arith>::Latch(std::uint8_t code) {
  if (!fault_latched_) {
    fault_latched_ = true;
    diagnostic_ = code;
    if (ReactionOf(code) == FaultReaction::kSafeRamp) {
      // Half the torque each clutch carries, through the actuation chain and the solenoid
      // gain the pre-fill identified, never above the current last sent. Locked, the clutch
      // carries not its hold capacity but what accelerates the car with the engine:
      // T_c = T_e / (1 + J_e / J_v) (engine and car at one speed, road load left out).
      const ControllerState<A>& s = ctl_.state();
      const typename A::Torque zero{};
      constexpr typename A::Ratio kHalf = Lit<typename A::Ratio>(0.5);
      constexpr typename A::Ratio kOne = Lit<typename A::Ratio>(1.0);
      std::uint32_t half_uA[2];
      bool carrying[2];
      for (int k = 0; k < 2; ++k) {
        typename A::Torque carried = s.clutch_torque[k];
        if (s.phase == Phase::kLocked) {
          const typename A::Torque driving = Div<typename A::Torque>(
              Max(s.engine_torque, zero), kOne + params_.engine_over_vehicle_inertia);
          carried = Min(carried, driving);
        }
        carrying[k] = carried > zero;
        const ClutchActuationParams<A>& a = params_.clutch[k];
        const typename A::Current half = Cast<typename A::Current>(
            s.vfs_inverse_gain[k] *
            TorqueToCurrent<A>(Cast<typename A::Torque>(kHalf * carried), a));
        const auto uA = static_cast<std::uint32_t>(ToScaled<MicroampScale>(half));
        half_uA[k] = Min(uA, current_uA_[k]);
      }
      ramp_.Start(half_uA, carrying, params_.safe_ramp_ticks);
    } else {
      ramp_.Cut();
    }
  }
  ctl_.EnterSafe();
}

// After the clutch task, once every receive message has been seen: the plausibility checks
// (a safe-state failure latches, a degraded one takes that clutch's sensor out of the loop)
// and the frozen-signal check (fed by DrainReceived).
template <class Board, class Arith>
void Application<Board, Arith>::CheckPlausibility(const SensorInputs<A>& in,
                                                  std::uint32_t window_slot) {
  for (std::uint8_t m = 0; m < kRxMessageCount; ++m) {
    if (!rx_.health(static_cast<RxMessage>(m)).ever_good) return;
  }
  if (window_slot == kPlausibilityPhase) plaus_.StepSignals(in);
  plaus_.StepPressure(in, ctl_.state());
  for (int k = 0; k < 2; ++k) {
    if (plaus_.pressure_low(k)) ctl_.DistrustPressureSensor(k);
  }
  const std::uint8_t code = plaus_.safe_code() != 0 ? plaus_.safe_code() : frozen_.code();
  if (code != 0 && !fault_latched_) Latch(code);
}

template <class Board, class Arith>
void Application<Board, Arith>::Restart() {
  started_ = false;
  runs_ = 0;
  overruns_ = 0;
  next_strategy_period_ = 0;
  send_failures_ = 0;
  current_uA_[0] = current_uA_[1] = 0;
  engine_request_tx_ = can::E2eSender{};
  status_tx_ = can::E2eSender{};
  adaptation_tx_ = can::E2eSender{};
  mu_slope_tx_ = can::E2eSender{};
  thermal_tx_ = can::E2eSender{};
  request_due_ = status_due_ = false;
  for (std::uint8_t i = 0; i < kSecuredRxCount; ++i) {
    pending_rx_valid_[i] = false;
    unchecked_since_accept_[i] = 0;
    mac_strikes_[i] = accepted_since_strike_[i] = 0;
  }
  launches_ = 0;
  last_phase_ = Phase::kReady;
  adapt_writer_.Cancel();    // a write not finished: the stored record stays the previous one
  diag_.OnReset(diag_ms_);   // a new operation cycle before Init records the calibration's tests
  hal::IgnoreError(Init());  // a bad block is the safe state again, as at power-on
}

template <class Board, class Arith>
void Application<Board, Arith>::Poll() {
  if (diag_.reset_due()) Restart();
  const std::uint64_t now = board_.tick.NowUs();
  if (!started_) {
    started_ = true;
    next_due_us_ = now;
  }
  if (now < next_due_us_) return;
  const std::uint64_t missed = (now - next_due_us_) / kClutchTaskPeriod_us;
  if (missed > 0) {
    overruns_ += static_cast<std::uint32_t>(missed);
    diag_ms_ += static_cast<std::uint32_t>(missed);
    next_due_us_ += missed * kClutchTaskPeriod_us;
  }
  supervisor_.BeginRun();
  const std::uint32_t period = runs_ + overruns_;  // 1 ms periods since the start
  const std::uint32_t window_slot = period % kStrategyDivider;
  const bool strategy_due = period >= next_strategy_period_;
  if (strategy_due) next_strategy_period_ = (period / kStrategyDivider + 1) * kStrategyDivider;
  // The secured frames the last strategy run packed: TCU_ENGINE_REQUEST in the run after it,
  // TCU_STATUS in the one after that (a strategy run in between packs newer ones).
  const bool request_now = request_due_ && !strategy_due;
  const bool status_now = status_due_ && !request_due_ && !strategy_due;
  DrainReceived(now);
  // MAC checks never in the strategy run, at most two MACs in any other (docs/secoc.md).
  std::uint32_t macs = 0;
  if (!strategy_due) {
    if (AuthenticateOne(now)) ++macs;
    if (!request_now && !status_now && AuthenticateOne(now)) ++macs;
  }
  rx_.CheckTimeouts(now);
  if (!initialised_ && !fault_latched_)
    Latch(static_cast<std::uint8_t>(Diagnostic::kNotInitialised));
  if (rx_.faulted() && !fault_latched_) Latch(rx_.first_fault_code());
  const SensorInputs<A>& in = rx_.inputs();
  if (strategy_due) {
    ctl_.StrategyStep(in, params_);
    ++strategy_runs_;
  }
  ctl_.ClutchStep(in, params_);
  if (!fault_latched_) CheckPlausibility(in, window_slot);
  WriteSolenoids();
  supervisor_.CheckIn(SupervisedTask::kClutch);
  if (strategy_due) {
    SendSlowFrames();
    supervisor_.CheckIn(SupervisedTask::kStrategy);
  }
  if (request_now) {
    SendSecured(pending_request_, request_auth_, can::kTcuEngineRequest);
    request_due_ = false;
    ++macs;
  }
  if (status_now) {
    SendSecured(pending_status_, status_auth_, can::kTcuStatus);
    status_due_ = false;
    ++macs;
  }
  // Light runs carry no strategy task and no MAC; quiet ones neither the signal plausibility
  // checks nor the fault-memory record either: the lock-up fit advances in light runs, the
  // adaptation's NV write and the diagnostic requests go in quiet ones.
  const bool light_run = !strategy_due && macs == 0;
  const bool quiet_run =
      light_run && window_slot != kPlausibilityPhase && window_slot != kDtcRecordPhase;
  Adapt(in, strategy_due, light_run, quiet_run);
  // TCU_ADAPTATION every 100 ms, on the run with period % 100 == 57 (adaptation_frame.hpp);
  // the slot compare first keeps the modulo off nine runs in ten. A missed period 57 (an
  // overrun) skips that frame: the next one follows 100 ms later.
  if (window_slot == kAdaptationFramePhase % kStrategyDivider &&
      period % kAdaptationFrameDivider == kAdaptationFramePhase) {
    hal::CanFrame f = PackAdaptation<A>(adapt_, adaptation_tx_);
    if (!hal::IsOk(board_.can.Send(f))) ++send_failures_;
  }
  // TCU_MU_SLOPE likewise, on period % 100 == 37 (the same slot, another run).
  static_assert(kMuSlopeFramePhase % kStrategyDivider == kAdaptationFramePhase % kStrategyDivider,
                "slot 7 as TCU_ADAPTATION");
  if (window_slot == kMuSlopeFramePhase % kStrategyDivider &&
      period % kMuSlopeFrameDivider == kMuSlopeFramePhase) {
    hal::CanFrame f = PackMuSlope<A>(adapt_, mu_slope_tx_);
    if (!hal::IsOk(board_.can.Send(f))) ++send_failures_;
  }
  // Thermal derating (thermal.hpp) in ready, and TCU_CLUTCH_THERMAL every 100 ms, both on
  // slot 7 only (PT_CLUTCH_THERMAL lands on it in the SIL).
  if (window_slot == kThermalApplySlot) {
    (void)thermal_.Step(params_, ctl_.state().phase == Phase::kReady && !fault_latched_,
                        window_slot, now);
    if (period % kThermalFrameDivider == kThermalFramePhase) {
      hal::CanFrame f = PackThermal<A>(thermal_, thermal_tx_);
      if (!hal::IsOk(board_.can.Send(f))) ++send_failures_;
    }
  }
  if (ctl_.state().phase == Phase::kFill && last_phase_ != Phase::kFill) ++launches_;
  last_phase_ = ctl_.state().phase;
  if (window_slot == kDtcRecordPhase) {
    diag_.RecordMonitors(rx_, diagnostic_);
    diag_.RecordPlausibility(plaus_, frozen_.code());
  }
  // A request is served on a run without the strategy task, a MAC, the signal plausibility
  // checks or the fault-memory record (a few ms later at most), so its cost never adds to the
  // heavy runs; diagnostic frames are taken in and sent on runs without the strategy task or a
  // MAC (a MAC run with a consecutive frame was the fixed-point image's worst step: 5316).
  diag_.Step(board_.can, diag_ms_, quiet_run, light_run,
             [this](uds::LiveData& v) { FillLiveData(v); });
  ++diag_ms_;
  SuperviseAndKick();
  ++runs_;
  next_due_us_ += kClutchTaskPeriod_us;
}

// A task that did not check in: the safe state now (the clutches open in this run, before
// the watchdog's reset would open them) and no kick, so a target resets within the timeout.
template <class Board, class Arith>
void Application<Board, Arith>::SuperviseAndKick() {
  if (supervisor_.AllAlive()) {
    board_.watchdog.Kick();
    return;
  }
  ++withheld_kicks_;
  if (!fault_latched_) Latch(static_cast<std::uint8_t>(Diagnostic::kTaskSupervision));
  WriteSolenoids();  // latched: 0 A on both clutches in this run
}

template <class Board, class Arith>
void Application<Board, Arith>::DrainReceived(std::uint64_t now_us) {
  hal::CanFrame frame;
  for (std::size_t i = 0; i < kMaxRxFramesPerRun; ++i) {
    if (!hal::IsOk(board_.can.Receive(frame))) break;
    if (DiagnosticPort::Handles(frame.id)) {
      diag_.OnFrame(frame, diag_ms_);
      continue;
    }
    if (frame.id == can::kPtClutchThermal.id) {  // thermal.hpp: checked and kept there
      thermal_.Accept(frame, now_us);
      continue;
    }
    const std::uint8_t secured = frame.id == can::kEngineStatus.id    ? 0U
                                 : frame.id == can::kVehicleStatus.id ? 1U
                                                                      : kSecuredRxCount;
    if (secured < kSecuredRxCount) {     // checked by AuthenticateOne, newest first
      if (pending_rx_valid_[secured]) {  // a burst (e.g. after a stall): only the newest is checked
        ++superseded_[secured];
        if (unchecked_since_accept_[secured] < 0xFFU) ++unchecked_since_accept_[secured];
      }
      pending_rx_[secured] = frame;
      pending_rx_valid_[secured] = true;
      continue;
    }
    AcceptFrame(frame, now_us);
  }
}

template <class Board, class Arith>
void Application<Board, Arith>::AcceptFrame(const hal::CanFrame& frame, std::uint64_t now_us,
                                            std::uint8_t skipped_by_receiver) {
  const std::uint32_t before = rx_.accepted_frames();
  const FrameFault f = rx_.Accept(frame, now_us, skipped_by_receiver);
  (void)f;  // kept in rx_ (first fault) and latched by Poll
  if (rx_.accepted_frames() != before) {
    // The signals must move: the clutch slips and the car rolls (output shaft over
    // 2 rad/s, ~0.16 m/s in 1st: every speed signal changes by more than its LSB per frame).
    constexpr typename A::Speed kRolling = Lit<typename A::Speed>(2.0);
    const Phase phase = ctl_.state().phase;
    const bool rolling = kRolling < Abs(rx_.inputs().output_speed);
    frozen_.OnAccepted(frame, rolling && (phase == Phase::kSlip || phase == Phase::kSync),
                       rolling && phase == Phase::kSync);
  }
}

// Checks the MAC of one waiting secured frame (ENGINE_STATUS first). An authentic frame goes
// on to the E2E, range and age checks as the classic frame it carries; any other is dropped,
// counted, and a strike against its message. True when a MAC was computed.
template <class Board, class Arith>
bool Application<Board, Arith>::AuthenticateOne(std::uint64_t now_us) {
  std::uint8_t i = 0;
  while (i < kSecuredRxCount && !pending_rx_valid_[i]) ++i;
  if (i == kSecuredRxCount) return false;
  pending_rx_valid_[i] = false;
  if (!keys_ok_) return false;  // KEY_STORE is latched: nothing can be authentic
  static constexpr const can::MessageSpec* kSpecs[kSecuredRxCount] = {&can::kEngineStatus,
                                                                      &can::kVehicleStatus};
  static constexpr std::uint8_t kBases[kSecuredRxCount] = {kDiagnosticEngineStatusBase,
                                                           kDiagnosticVehicleStatusBase};
  hal::CanFrame& frame = pending_rx_[i];
  const secoc::Verification v = secoc::OpenFrame(auth_rx_[i], *kSpecs[i], frame);
  if (v == secoc::Verification::kOk) {
    if (mac_strikes_[i] > 0 && ++accepted_since_strike_[i] >= kMacStrikeClearFrames) {
      mac_strikes_[i] = accepted_since_strike_[i] = 0;
    }
    AcceptFrame(frame, now_us, unchecked_since_accept_[i]);  // the classic frame (OpenFrame)
    unchecked_since_accept_[i] = 0;
    return true;
  }
  if (v == secoc::Verification::kStaleFreshness) return true;  // a replay: dropped, counted
  accepted_since_strike_[i] = 0;
  if (++mac_strikes_[i] >= kMacStrikesToLatch && !fault_latched_) {
    Latch(FrameDiagnostic(kBases[i], FrameFault::kWrongMac));
  }
  return v != secoc::Verification::kWrongLength;  // a wrong length costs no MAC
}

template <class Board, class Arith>
SecOcRxCounts Application<Board, Arith>::secoc_counts(SecuredRx m) const {
  const std::uint8_t i = static_cast<std::uint8_t>(m);
  const secoc::ReceiverCounts& c = auth_rx_[i].counts();
  SecOcRxCounts out;
  out.accepted = c.accepted;
  out.wrong_mac = c.wrong_mac;
  out.stale = c.stale;
  out.wrong_length = c.wrong_length;
  out.superseded = superseded_[i];
  return out;
}

template <class Board, class Arith>
void Application<Board, Arith>::SendSecured(hal::CanFrame& frame, secoc::Transmitter& tx,
                                            const can::MessageSpec& spec) {
  if (!keys_ok_ || !hal::IsOk(secoc::SecureFrame(tx, spec, frame)) ||
      !hal::IsOk(board_.can.Send(frame))) {
    ++send_failures_;
  }
}

template <class Board, class Arith>
void Application<Board, Arith>::WriteSolenoids() {
  constexpr hal::SolenoidChannel kChannels[2] = {hal::SolenoidChannel::kClutch1,
                                                 hal::SolenoidChannel::kClutch2};
  if (fault_latched_) ramp_.Step(current_uA_);
  for (int k = 0; k < 2; ++k) {
    if (!fault_latched_) {
      current_uA_[k] = static_cast<std::uint32_t>(ToScaled<MicroampScale>(ctl_.state().current[k]));
    }
    if (!hal::IsOk(board_.solenoids.SetCurrentCommand(kChannels[k], current_uA_[k]))) {
      ++send_failures_;
    }
  }
}

template <class Board, class Arith>
void Application<Board, Arith>::SendSlowFrames() {
  const ControllerState<A>& s = ctl_.state();
  const hal::CanFrame request = PackEngineRequest<A>(
      s.throttle, s.throttle_active, s.torque_request_type, s.torque_request, engine_request_tx_);
  StatusFields<A> status;
  status.phase = static_cast<std::uint8_t>(s.phase);
  status.launch_mode = static_cast<std::uint8_t>(s.mode);
  status.fault_latched = fault_latched_;
  status.diagnostic_code = diagnostic_;
  status.overrun_count = overruns_;
  status.clutch1_torque_target = s.clutch_torque[0];
  status.clutch2_torque_target = s.clutch_torque[1];
  pending_status_ = PackStatus<A>(status, status_tx_);
  pending_request_ = request;
  request_due_ = status_due_ = true;  // secured and sent in the next two runs
}

// Integer views of the firmware's values for the DIDs (docs/diagnostics.md), only when a
// request is served.
namespace live_scale {
struct KiloPascal {
  static constexpr double kScale = 1000.0;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = 0;
  static constexpr std::int64_t kRawMax = 65535;
};
struct Tenth {  // 0.1 of the unit, unsigned 16 bit (rad/s, Nm)
  static constexpr double kScale = 0.1;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = 0;
  static constexpr std::int64_t kRawMax = 65535;
};
struct HundredthSigned {  // 0.01 of the unit, signed 16 bit (rad/s)
  static constexpr double kScale = 0.01;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = -32768;
  static constexpr std::int64_t kRawMax = 32767;
};
struct HalfPercent {
  static constexpr double kScale = 0.005;
  static constexpr double kOffset = 0.0;
  static constexpr std::int64_t kRawMin = 0;
  static constexpr std::int64_t kRawMax = 200;
};
}  // namespace live_scale

template <class Board, class Arith>
void Application<Board, Arith>::FillLiveData(uds::LiveData& v) const {
  const ControllerState<A>& s = ctl_.state();
  const SensorInputs<A>& in = rx_.inputs();
  constexpr typename A::Speed kStandstill = Lit<typename A::Speed>(0.5);  // rad/s, assumed
  v.vehicle_moving = kStandstill < Abs(in.wheel_speed) || kStandstill < Abs(in.output_speed);
  v.launch_active = s.phase != Phase::kReady && s.phase != Phase::kSafe;
  v.phase = static_cast<std::uint8_t>(s.phase);
  v.mode = static_cast<std::uint8_t>(s.mode);
  v.fault_latched = fault_latched_;
  v.diagnostic = diagnostic_;
  const typename A::Pressure measured[2] = {in.clutch1_pressure, in.clutch2_pressure};
  const typename A::Speed hub[2] = {in.shaft1_speed, in.shaft2_speed};
  for (int k = 0; k < 2; ++k) {
    v.clutch_pressure_kPa[k] =
        static_cast<std::uint16_t>(ToScaled<live_scale::KiloPascal>(measured[k]));
    v.pressure_target_kPa[k] =
        static_cast<std::uint16_t>(ToScaled<live_scale::KiloPascal>(s.pressure_target[k]));
    constexpr std::uint32_t kMaxTenthMilliamp = 65535;
    const std::uint32_t tenth_mA = current_uA_[k] / 100U;
    v.solenoid_current_100uA[k] =
        static_cast<std::uint16_t>(tenth_mA > kMaxTenthMilliamp ? kMaxTenthMilliamp : tenth_mA);
    v.slip_speed_10mrad_s[k] =
        static_cast<std::int16_t>(ToScaled<live_scale::HundredthSigned>(in.drum_speed - hub[k]));
    v.torque_target_100mNm[k] =
        static_cast<std::uint16_t>(ToScaled<live_scale::Tenth>(s.clutch_torque[k]));
  }
  v.engine_speed_100mrad_s =
      static_cast<std::uint16_t>(ToScaled<live_scale::Tenth>(in.engine_speed));
  v.output_speed_10mrad_s =
      static_cast<std::int16_t>(ToScaled<live_scale::HundredthSigned>(in.output_speed));
  v.wheel_speed_10mrad_s =
      static_cast<std::int16_t>(ToScaled<live_scale::HundredthSigned>(in.wheel_speed));
  v.pedal_half_percent = static_cast<std::uint8_t>(ToScaled<live_scale::HalfPercent>(in.pedal));
  v.brake_pressed = in.brake_pressed;
  v.clutch_task_runs = runs_;
  v.overruns = overruns_;
  v.send_failures = send_failures_;
  v.launches = static_cast<std::uint16_t>(launches_ > 0xFFFFU ? 0xFFFFU : launches_);
  v.arithmetic = std::is_same_v<A, FixedArith> ? 1U : 0U;
  v.calibration_version = calibration_.version;
  v.calibration_crc = calibration_crc_;
  v.strategy = static_cast<std::uint8_t>(calibration_.Get(Param::kLaunchStrategy));
  v.calibration_ok = initialised_;
}

}  // namespace dct::tcu
