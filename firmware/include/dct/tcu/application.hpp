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
// Order inside a 1 ms run: drain and check received frames -> timeouts -> (10 ms) strategy ->
// clutch task -> solenoid currents -> (10 ms) TCU_ENGINE_REQUEST, TCU_STATUS -> diagnostics
// (dct/tcu/diagnostic_port.hpp: UDS on 0x7E1 / 0x7E9 and 0x7DF, at most one frame a run) ->
// task check-in -> watchdog kick. The kick is withheld when a task did not check in
// (dct/tcu/task_supervisor.hpp): that latches TASK_SUPERVISION, and on a target the watchdog
// then resets the core; a start after a watchdog reset latches WATCHDOG_RESET (the safe state
// for that operation cycle: a TCU that reset itself does not launch again until the next
// power-on or ECUReset). Plausibility (plausibility.hpp, frozen_signal.hpp) runs after the
// clutch task. A fault found in a run sets the safe state in that same run: currents 0 at once,
// or the safe ramp (safe_ramp.hpp) for the faults whose reaction is the ramp
// (fault_reaction.hpp). An accepted ECUReset restarts the application at the start of the run after
// its response went out, as a power-on would (the fault memory is kept).

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "dct/bytes/little_endian.hpp"
#include "dct/can/messages.hpp"
#include "dct/hal/assert.hpp"
#include "dct/hal/board.hpp"
#include "dct/hal/status.hpp"
#include "dct/tcu/adaptation.hpp"
#include "dct/tcu/adaptation_nv.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/diagnostic.hpp"
#include "dct/tcu/diagnostic_port.hpp"
#include "dct/tcu/fault_reaction.hpp"
#include "dct/tcu/frozen_signal.hpp"
#include "dct/tcu/launch_controller.hpp"
#include "dct/tcu/plausibility.hpp"
#include "dct/tcu/rx_monitor.hpp"
#include "dct/tcu/safe_ramp.hpp"
#include "dct/tcu/signal_scale.hpp"
#include "dct/tcu/task_supervisor.hpp"
#include "dct/tcu/tx_frames.hpp"
#include "dct/uds/live_data.hpp"

namespace dct::tcu {

#if defined(DCT_TCU_ARITH_FIXED)
using BuildArith = FixedArith;
#else
using BuildArith = FloatArith;
#endif

// Task periods are bus facts: the 1 ms clutch task runs on each PT_CLUTCH_FAST cycle and sends
// TCU_SOLENOID_CMD; the 10 ms strategy task sends TCU_ENGINE_REQUEST and TCU_STATUS.
inline constexpr std::uint64_t kClutchTaskPeriod_us =
    std::uint64_t{can::kPtClutchFast.cycle_ms} * 1000U;
inline constexpr std::uint32_t kStrategyDivider =  // 10 ms task every 10th 1 ms run
    std::uint32_t{can::kTcuStatus.cycle_ms} / can::kPtClutchFast.cycle_ms;
static_assert(can::kTcuSolenoidCmd.cycle_ms == can::kPtClutchFast.cycle_ms &&
                  can::kTcuEngineRequest.cycle_ms == can::kTcuStatus.cycle_ms &&
                  can::kTcuStatus.cycle_ms % can::kPtClutchFast.cycle_ms == 0,
              "the two tasks' periods come from these messages' cycles");
inline constexpr std::size_t kMaxRxFramesPerRun = 16;   // bounded drain per 1 ms run
inline constexpr std::uint32_t kDtcRecordPhase = 5;     // fault memory on the 6th, 16th ... run
inline constexpr std::uint32_t kPlausibilityPhase = 3;  // signal checks on the 4th, 14th ... run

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
  [[nodiscard]] const DiagnosticPort& diagnostics() const { return diag_; }
  [[nodiscard]] std::uint32_t launches() const { return launches_; }
  [[nodiscard]] const Plausibility<A>& plausibility() const { return plaus_; }
  [[nodiscard]] const FrozenSignals& frozen() const { return frozen_; }
  [[nodiscard]] bool safe_ramping() const { return ramp_.ramping(); }

 private:
  void Latch(std::uint8_t code);
  void Restart();
  void FillLiveData(uds::LiveData& v) const;
  void DrainReceived(std::uint64_t now_us);
  [[nodiscard]] std::uint32_t AcceptedFrames() const {
    std::uint32_t n = 0;
    for (std::uint8_t m = 0; m < kRxMessageCount; ++m) {
      n += rx_.health(static_cast<RxMessage>(m)).accepted;
    }
    return n;
  }
  void WriteSolenoids();
  void SendSlowFrames();
  void LoadAdaptation();
  void Adapt(const SensorInputs<A>& in, bool strategy_ran, std::uint32_t window_slot);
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
  bool adapt_apply_pending_ = false;  // a launch moved the estimates: apply them in ready
  bool adapt_write_pending_ = false;  // ... and write them to NV (on a run without frames)
  can::E2eSender engine_request_tx_{};
  can::E2eSender status_tx_{};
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
  const std::uint16_t ids[kRxMessageCount] = {can::kPtClutchFast.id, can::kEngineStatus.id,
                                              can::kVehicleStatus.id};
  for (std::uint8_t i = 0; i < kRxMessageCount; ++i) {
    hal::IgnoreError(board_.can.SetAcceptanceFilter(i, ids[i], hal::kCanStandardIdMax));
  }
  hal::IgnoreError(board_.can.SetAcceptanceFilter(kRxMessageCount, can::diag::kTcuRequest.id,
                                                  hal::kCanStandardIdMax));
  hal::IgnoreError(board_.can.SetAcceptanceFilter(
      kRxMessageCount + 1, can::diag::kFunctionalRequest.id, hal::kCanStandardIdMax));
  diag_.RecordInit(static_cast<std::uint8_t>(d));
  params_ = DeriveParams<A>(calibration_);  // the defaults when the block was bad
  plaus_.Reset(params_);
  frozen_.Reset();
  ramp_.Cut();
  adapt_.Reset(calibration_, params_);
  if (d == Diagnostic::kNone) LoadAdaptation();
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
// under a launch) and written on a 1 ms run half-way between two strategy runs, so the CRC
// does not add to the run that sends the frames.
template <class Board, class Arith>
void Application<Board, Arith>::Adapt(const SensorInputs<A>& in, bool strategy_ran,
                                      std::uint32_t window_slot) {
  if (fault_latched_) return;
  if (strategy_ran && adapt_.Observe(in, ctl_.state())) {
    adapt_apply_pending_ = adapt_write_pending_ = true;
  }
  if (adapt_apply_pending_ && ctl_.state().phase == Phase::kReady) {
    adapt_.Apply(params_);
    adapt_apply_pending_ = false;
  }
  if (adapt_write_pending_ && window_slot == kStrategyDivider / 2) {
    ClutchAdaptationRecord records[2];
    adapt_.Store(records);
    std::uint8_t bytes[kAdaptationBlockBytes] = {};
    SerialiseAdaptation(records, bytes);
    if (board_.nv.size() < kAdaptationNvOffset + kAdaptationBlockBytes ||
        !hal::IsOk(board_.nv.Write(kAdaptationNvOffset, bytes, kAdaptationBlockBytes))) {
      ++send_failures_;
    }
    adapt_write_pending_ = false;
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
  launches_ = 0;
  last_phase_ = Phase::kReady;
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
  DrainReceived(now);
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
  Adapt(in, strategy_due, window_slot);
  if (ctl_.state().phase == Phase::kFill && last_phase_ != Phase::kFill) ++launches_;
  last_phase_ = ctl_.state().phase;
  if (window_slot == kDtcRecordPhase) {
    diag_.RecordMonitors(rx_, diagnostic_);
    diag_.RecordPlausibility(plaus_, frozen_.code());
  }
  // A request is served on a run without the strategy task, the signal plausibility checks or
  // the fault-memory record (at most 2 ms later), so its cost never adds to the heavy runs.
  const bool may_serve =
      !strategy_due && window_slot != kPlausibilityPhase && window_slot != kDtcRecordPhase;
  diag_.Step(board_.can, diag_ms_, may_serve, !strategy_due,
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
    const std::uint32_t before = AcceptedFrames();
    const FrameFault f = rx_.Accept(frame, now_us);
    (void)f;  // kept in rx_ (first fault) and latched by Poll
    if (AcceptedFrames() != before) {
      // The signals must move: the clutch slips and the car rolls (output shaft over
      // 2 rad/s, ~0.16 m/s in 1st: every speed signal changes by more than its LSB per frame).
      constexpr typename A::Speed kRolling = Lit<typename A::Speed>(2.0);
      const Phase phase = ctl_.state().phase;
      const bool rolling = kRolling < Abs(rx_.inputs().output_speed);
      frozen_.OnAccepted(frame, rolling && (phase == Phase::kSlip || phase == Phase::kSync),
                         rolling && phase == Phase::kSync);
    }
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
  const hal::CanFrame status_frame = PackStatus<A>(status, status_tx_);
  if (!hal::IsOk(board_.can.Send(request))) ++send_failures_;
  if (!hal::IsOk(board_.can.Send(status_frame))) ++send_failures_;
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
