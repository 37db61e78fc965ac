#pragma once
// The launch strategy and clutch control: a pure algorithm (PX4's RateControl shape). It takes
// decoded inputs and parameters, keeps its own state, and returns actuator commands; it reads
// no clock, no bus and no global. Two entry points, called by the scheduler:
//
//   StrategyStep (10 ms): driver-driven transitions (ready -> fill, aborts, stall guard),
//                         the engine speed target from the pedal, the throttle request.
//   ClutchStep   (1 ms):  control-driven transitions (fill -> slip -> sync -> locked,
//                         abort -> ready), engine speed control through the clutch torque,
//                         the torque split between the clutches and the actuation chain.
//
// Phases (TCU_STATUS.Phase): see docs/controller.md for the equations.

#include <cstdint>

#include "dct/can/values.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/sensor_inputs.hpp"

namespace dct::tcu {

// Defined once, with its value table, in the catalogue (TCU_STATUS.Phase).
using Phase = can::LaunchPhase;

inline constexpr int kRateWindowTicks = 40;  // slip and hub speeds averaged over 40 ms

template <class A>
struct ControllerState {
  using Speed = typename A::Speed;
  using Torque = typename A::Torque;
  Phase phase = Phase::kReady;
  LaunchMode mode = LaunchMode::kOneClutch;
  std::uint32_t phase_ticks = 0;         // 1 ms ticks since entering the phase
  std::uint32_t fill_ticks[2] = {0, 0};  // 1 ms ticks since the fill of clutch k began
  bool prefill = false;                  // comfort: clutches filled to the kiss point in ready
  bool preload = false;                  // comfort: fill phase launched from a pre-fill (preload)
  Torque preload_ramp{};                 // Nm, comfort: the preload's ramp so far
  Torque hold_torque{};  // Nm, comfort: learned roll-back holding torque (hill-hold)
  // strategy (10 ms)
  Speed target_final{};    // rad/s, from the pedal table
  Torque engine_torque{};  // Nm, latest ECU estimate
  // speed control (1 ms)
  Speed target{};                   // rad/s, rate-limited engine speed target
  typename A::Accel target_rate{};  // rad/s^2, its derivative (feed-forward)
  Torque total_torque{};            // Nm, both clutches at the drum
  Torque rise_step{};               // Nm per tick, present rise-rate limit (S-shaped rise)
  Torque clutch_torque[2]{};        // Nm, targets
  bool engaged[2] = {false, false};
  typename A::Ratio share{};         // clutch 2 fraction of the total
  typename A::Ratio share_target{};  // comfort: what the share moves to in slip (road load)
  Speed balance_speed{};    // rad/s, comfort: drum speed low-passed (the cap's balance bound)
  Torque balance_clutch{};  // Nm, comfort: clutch torque commanded, low-passed alike
  typename ControllerParams<A>::SpeedPi speed_pi{};
  // synchronisation
  Speed sync_slip0{};
  typename A::Time sync_duration{};
  typename A::InverseTime sync_inv_duration{};  // 1 / sync_duration, once at entry
  typename A::Time sync_elapsed{};
  Speed micro_slip{};             // rad/s, comfort: the slip the trajectory ends at, still to close
  std::uint32_t micro_ticks = 0;  // 1 ms ticks the micro-slip has been held
  std::uint32_t lock_ticks = 0;
  // rate estimation rings (clutch 1 slip and hub 1 speed)
  Speed slip_ring[kRateWindowTicks]{};  // samples / kRateWindowTicks
  Speed hub_ring[kRateWindowTicks]{};
  Speed slip_mean{};  // rad/s, mean over the ring
  Speed hub_mean{};
  Speed slip_rebuild{};  // the rings' sums so far in this 40-tick cycle (the next means)
  Speed hub_rebuild{};
  std::uint8_t ring_index = 0;
  std::uint8_t ring_fill = 0;
  // closed-loop pressure (comfort)
  typename ControllerParams<A>::PressurePi pressure_pi[2]{};
  std::uint32_t pressure_implausible_ticks[2] = {0, 0};
  bool pressure_open_loop[2] = {false, false};  // latched fallback after an implausible sensor
  // comfort pre-fill: the solenoid's gain against the table, identified at standstill
  typename A::Ratio vfs_inverse_gain[2]{};  // table current / current giving it (1: as the table)
  typename A::Pressure vfs_probe_sum[2]{};  // Pa, sum of the probe's last samples
  std::uint8_t vfs_probe_ticks[2] = {0, 0};
  // outputs
  typename A::Pressure pressure_target[2]{};  // Pa, what the actuation aims at (0: exhaust)
  typename A::Current current[2]{};
  typename A::Ratio throttle{};
  bool throttle_active = false;
  TorqueRequestType torque_request_type = TorqueRequestType::kNone;  // engine intervention
  Torque torque_request{};                                           // Nm, net engine torque
  // comfort: engine torque held after lock-up ('set' request)
  bool torque_hold = false;
  bool handback_slow = false;             // the hold ended by time: hand back at the comfort rate
  std::uint32_t torque_hold_runs = 0;     // 10 ms runs since lock-up
  typename A::Ratio torque_hold_pedal{};  // pedal at lock-up: a change ends the hold
};

template <class A>
class LaunchController {
 public:
  using Speed = typename A::Speed;
  using Torque = typename A::Torque;

  void Reset(const ControllerParams<A>& p);
  // Latches the safe state: both currents 0, throttle request active at idle (0).
  void EnterSafe();
  // Degraded (plausibility.hpp): clutch k's pressure sensor is not believed any more; that
  // clutch runs on the VFS table (open loop) until the next Init, as the comfort loop's own
  // fallback does.
  void DistrustPressureSensor(int k) { s_.pressure_open_loop[k == 0 ? 0 : 1] = true; }
  void StrategyStep(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void ClutchStep(const SensorInputs<A>& in, const ControllerParams<A>& p);

  [[nodiscard]] const ControllerState<A>& state() const { return s_; }

 private:
  void Enter(Phase phase);
  void UpdateRings(const SensorInputs<A>& in);
  void SpeedControl(const SensorInputs<A>& in, const ControllerParams<A>& p, Speed error,
                    Torque feedforward);
  [[nodiscard]] Torque FollowJerkLimited(Torque demand, const ControllerParams<A>& p) const;
  [[nodiscard]] typename A::Ratio HubTorqueFactor(const ControllerParams<A>& p) const;
  [[nodiscard]] typename A::Accel ModelSlipRate(const ControllerParams<A>& p) const;
  void StepReady(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void StepFill(const SensorInputs<A>& in, const ControllerParams<A>& p);
  [[nodiscard]] Torque HillHold(const ControllerParams<A>& p);
  // Advances the fill of the engaged clutches; true once all of them are at the kiss point.
  bool AdvanceFill(const ControllerParams<A>& p);
  void StepSlip(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void StepSync(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void StepLocked(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void StepAbort(const ControllerParams<A>& p);
  void Actuate(const SensorInputs<A>& in, const ControllerParams<A>& p);
  [[nodiscard]] typename A::Current PrefillCurrent(int k, typename A::Pressure measured,
                                                   const ControllerParams<A>& p);
  [[nodiscard]] typename A::Current ClosedLoopCurrent(int k, typename A::Pressure measured,
                                                      const ControllerParams<A>& p);
  void ShapeTarget(const SensorInputs<A>& in, const ControllerParams<A>& p);
  [[nodiscard]] bool comfort(const ControllerParams<A>& p) const {
    return p.strategy == Strategy::kComfort;
  }
  void Throttle(const SensorInputs<A>& in, const ControllerParams<A>& p);
  void LoadShare(const ControllerParams<A>& p);

  ControllerState<A> s_{};
};

}  // namespace dct::tcu
