#pragma once
// LaunchController definitions; included only by the per-arithmetic instantiation sources
// (firmware/src/instantiate_*.cpp), so each firmware library holds one arithmetic's code.

#include "dct/tcu/actuation.hpp"
#include "dct/tcu/interpolation.hpp"
#include "dct/tcu/launch_controller.hpp"
#include "dct/tcu/task_periods.hpp"

namespace dct::tcu {

namespace lc_detail {
inline constexpr std::uint32_t kMinSlipTicks = 50;  // slip phase lasts at least 50 ms
// Double, for the compile-time fixed-point literals below (exactly 1e-3).
inline constexpr double kClutchTaskPeriod_s = kClutchTaskPeriod_ms / 1000.0;
inline constexpr double kMinSlipDecel_rad_s2 = 1.0;  // floor of the sync-duration estimate
// Comfort pre-fill starts only with the car held and at rest (output shaft under 1 rad/s,
// about 0.08 m/s in 1st): a clutch still stroked after an abort gets no second fill pulse
// while the car moves. Assumed, because well above the speed signal's resolution.
inline constexpr double kPrefillMaxOutputSpeed_rad_s = 1.0;
// Comfort launch from a pre-fill: preload torque at the drum, ramped in over kPreloadTicks
// (the default fill + kiss hold time; a shorter fill time ends the ramp early). 6 Nm is about
// 0.19 m/s^2 in 1st on the flat (1 Nm ~ 0.032 m/s^2), above the 0.1 m/s^2 of the response-
// delay definition and small against the engine's torque, so the engine still flares as
// without it; 6 Nm over 85 ms is ~2.3 m/s^3. Assumed, because tuned on the closed-loop
// launches (launch_table).
inline constexpr double kPreloadTorque_Nm = 6.0;
inline constexpr std::uint32_t kPreloadTicks = 85;
// Comfort: the engine speed target leads the drum speed by at most 4 rad/s. A target that ran
// away from an engine at its torque limit made the speed loop unload the clutch to zero on
// the grade (seen: 100 % pedal, 10 %, two clutches, lock at 3.9 s). Tuned (launch_table).
inline constexpr double kTargetLeadMax_rad_s = 4.0;
// Comfort hill-hold on the roll-back speed (HillHold), all tuned on launch_table: deadband
// 0.1 rad/s at the hub (about 2 mm/s: ringing at rest stays under it), K_p 2 Nm/(rad/s),
// K_i 60 Nm/rad (the ~30 Nm of 10 % in about 0.1 s of roll-back), and the torque moves
// towards the floor (in ready: the brake released, pre-filled) or ramp + floor (preload) at
// most 150 Nm/s (210: up to 37.4 m/s^3 on 10 %; 110: response delay over 150 ms at 30 %).
inline constexpr double kHillHoldDeadband_rad_s = 0.1;
inline constexpr double kHillHoldKp = 2.0;   // Nm/(rad/s)
inline constexpr double kHillHoldKi = 60.0;  // Nm/rad
inline constexpr double kHillHoldRate_Nm_s = 150.0;
// Comfort pre-fill while braked (PrefillCurrent). Near the kiss point the VFS gives 2.1 kPa
// per mA, so a solenoid 15 % off the table (the campaign's spread) is +-60 kPa in open loop
// and, held in closed loop, the piston's stroke winds the loop up until it hits the pack. So:
// 1. probe: 30 ms at the table's current for 90 kPa, below the return spring's preload
//    (150 kPa) even for a solenoid 15 % strong (142 kPa), so the piston does not move and the
//    chamber settles at the valve's pressure; the mean of the last 10 ms against the table
//    gives the solenoid's gain g (bounded 0.7 .. 1.3), and every later current is divided by it;
// 2. the fill pulse, ended also once the pressure is 35 kPa below the kiss point (a 1.2 mm
//    clearance reaches the pack 10 kPa early; the flow after the pulse adds ~15 kPa);
// 3. the hold 8 kPa below the kiss point (the campaign's kiss-point spread, clearance
//    +-0.3 mm, is +-10 kPa: docs/plant-model.md section 15), with a slow integral-only trim on
//    the sensor (10 /s: 1/(Ki g) ~ 0.1 s, well behind the valve and the piston, so it does not
//    wind up over the stroke). All assumed, because derived from these spreads and tuned on
//    the bench's traces.
inline constexpr double kPrefillProbe_Pa = 90.0e3;
inline constexpr std::uint8_t kPrefillProbeTicks = 30;
inline constexpr std::uint8_t kPrefillProbeMeanTicks = 10;
inline constexpr double kPrefillGainMin = 0.7;
inline constexpr double kPrefillGainMax = 1.3;
inline constexpr double kPrefillPulseEnd_Pa = 35.0e3;
inline constexpr double kPrefillMargin_Pa = 14.0e3;
inline constexpr double kPrefillTrimKi_per_s = 10.0;
// Launch from the hold: the pressure command's boost while the piston still strokes, and how
// far below the kiss point it ends (tuned on the bench's launches).
inline constexpr double kStrokeBoost_Pa = 45.0e3;
inline constexpr double kStrokeBoostUntil_Pa = 2.0e3;
// Comfort torque hold after lock-up: a pedal move of more than 0.05 from its value at lock-up
// ends the hold (the driver asks for something else). Assumed, because well above the pedal
// signal's resolution and small against a deliberate pedal change.
inline constexpr double kTorqueHoldPedalBand = 0.05;
// Comfort synchronisation: clutch 1 counts as stuck once its 1 ms slip (drum minus input
// shaft 1, PT_CLUTCH_FAST) is under 0.5 rad/s, ten counts of the 0.05 rad/s speed resolution
// and a quarter of the 2 rad/s lock band; from then on the torque does not fall until the
// lock-up is confirmed. Before: a clutch with static above kinetic friction stuck early in
// synchronisation and the falling sync torque broke it loose again (judder_50_flat_one: 5
// slip-to-lock transitions). Assumed, because: far below the slip of a clutch crossing the
// lock band (the 40 ms mean passes 2 rad/s while the 1 ms slip still reads several rad/s),
// above the speed signals' quantisation. Tuned on launch_table: 1 rad/s also holds at a 1 ms
// dip of a clutch still slipping (30_flat_one: RMS jerk 4.07 -> 4.09), 2 rad/s more so (4.16).
inline constexpr double kStuckSlip_rad_s = 0.5;

inline constexpr LaunchMode EffectiveMode(std::uint8_t request, LaunchMode calibration) {
  if (request == can::Raw(LaunchMode::kOneClutch)) return LaunchMode::kOneClutch;
  if (request == can::Raw(LaunchMode::kTwoClutch)) return LaunchMode::kTwoClutch;
  return calibration;
}
}  // namespace lc_detail

template <class A>
void LaunchController<A>::Reset(const ControllerParams<A>& p) {
  s_ = ControllerState<A>{};
  s_.mode = p.default_mode;
  s_.vfs_inverse_gain[0] = s_.vfs_inverse_gain[1] = Lit<typename A::Ratio>(1.0);
}

template <class A>
void LaunchController<A>::EnterSafe() {
  Enter(Phase::kSafe);
  s_.total_torque = Torque{};
  for (int k = 0; k < 2; ++k) {
    s_.clutch_torque[k] = Torque{};
    s_.engaged[k] = false;
    s_.current[k] = typename A::Current{};
  }
  s_.throttle = typename A::Ratio{};
  s_.throttle_active = true;
  s_.torque_request_type = TorqueRequestType::kNone;  // no intervention: the idle governor rules
  s_.torque_request = Torque{};
  s_.prefill = false;
}

template <class A>
void LaunchController<A>::Enter(Phase phase) {
  s_.phase = phase;
  s_.phase_ticks = 0;
  s_.lock_ticks = 0;
}

// ---------------------------------------------------------------------------------------
// 10 ms strategy task
// ---------------------------------------------------------------------------------------
template <class A>
void LaunchController<A>::StrategyStep(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  if (s_.phase == Phase::kSafe) {
    EnterSafe();
    return;
  }
  s_.engine_torque = in.engine_torque;
  // The pedal's engine speed target is only used until synchronisation.
  if (s_.phase == Phase::kReady || s_.phase == Phase::kFill || s_.phase == Phase::kSlip) {
    s_.target_final = p.target.Lookup(in.pedal);
  }
  const LaunchMode requested = lc_detail::EffectiveMode(in.launch_mode_request, p.default_mode);
  switch (s_.phase) {
    case Phase::kReady:
      s_.mode = requested;
      if (!in.brake_pressed && in.pedal > p.pedal_launch) {
        // A pre-filled clutch carries on with its fill: no second fill pulse.
        if (!s_.prefill) s_.fill_ticks[0] = s_.fill_ticks[1] = 0;
        s_.preload = s_.prefill;
        s_.prefill = false;
        s_.preload_ramp = Torque{};
        if (!s_.preload) s_.hold_torque = Torque{};  // a pre-fill's hill-hold carries on
        Enter(Phase::kFill);
        s_.engaged[0] = true;
        s_.engaged[1] = s_.mode == LaunchMode::kTwoClutch;
        s_.clutch_torque[0] = s_.clutch_torque[1] = Torque{};
      }
      break;
    case Phase::kFill:
    case Phase::kSlip:
    case Phase::kSync:
      if (in.brake_pressed || in.pedal < p.pedal_release || requested != s_.mode) {
        Enter(Phase::kAbort);
      }
      break;
    case Phase::kLocked:
      if (in.engine_speed < p.idle_speed - p.stall_margin) Enter(Phase::kAbort);
      break;
    case Phase::kAbort:
    case Phase::kSafe:
      break;
  }
  if (s_.phase == Phase::kSlip && comfort(p)) LoadShare(p);
  Throttle(in, p);
}

// Comfort, two clutches, slip: clutch 2's share falls with the road load the hill-hold learned
// (H, the drum torque that held the car on the grade) against the engine's torque T_e,
//   sigma* = S max(0, 1 - H / (lambda_0 T_e)),
// because each newton metre clutch 2 carries moves the car only i2/i1 as much and slips
// faster: in the slip model (docs/controller.md, "Two clutches and the grade") the friction
// work per kinetic energy is (1 + a) / (1 - a - H / T_e), a = sigma (1 - i2/i1), and lambda_0
// keeps it at its flat-road value. On the flat (H = 0) the share is the calibration's.
template <class A>
void LaunchController<A>::LoadShare(const ControllerParams<A>& p) {
  using Ratio = typename A::Ratio;
  if (s_.mode != LaunchMode::kTwoClutch || p.share_zero_load == Ratio{} ||
      s_.hold_torque == Torque{}) {
    return;
  }
  const Torque zero_load = Cast<Torque>(p.share_zero_load * s_.engine_torque);
  if (s_.hold_torque >= zero_load) {
    s_.share_target = Ratio{};
    return;
  }
  const Ratio load = Div<Ratio>(s_.hold_torque, zero_load);
  s_.share_target = Cast<Ratio>(p.two_clutch_share * (Lit<Ratio>(1.0) - load));
}

template <class A>
void LaunchController<A>::Throttle(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  using Ratio = typename A::Ratio;
  if (s_.phase != Phase::kLocked) {  // the torque hold is only ever a locked-phase request
    s_.torque_hold = false;
    s_.handback_slow = false;
    s_.torque_request_type = TorqueRequestType::kNone;
    s_.torque_request = Torque{};
  }
  switch (s_.phase) {
    case Phase::kFill:
    case Phase::kSlip:
    case Phase::kSync: {
      const Speed reference = s_.phase == Phase::kFill ? s_.target_final : s_.target;
      const Speed flare = Max(in.engine_speed - (reference + p.flare_band), Speed{});
      const Speed stall = Max(p.idle_speed + p.stall_margin - in.engine_speed, Speed{});
      const Ratio base = Min(in.pedal, p.throttle_max);
      const Ratio request =
          base - Cast<Ratio>(p.flare_gain * flare) + Cast<Ratio>(p.stall_gain * stall);
      s_.throttle = Clamp(request, Ratio{}, p.throttle_max);
      s_.throttle_active = true;
      break;
    }
    case Phase::kLocked: {
      if (s_.torque_hold) {
        // Comfort torque hold after lock-up: the ECU holds the lock-up torque (set) while the
        // engine speeds up; the throttle request follows the throttle, so the hand-back below
        // starts where the hold left the throttle. A pedal change ends the hold at once.
        // The hold's end by time hands back slowly (the throttle gap is a wheel torque step);
        // a pedal move hands back at the baseline's rate (the driver asked for it).
        constexpr Ratio kPedalBand = Lit<Ratio>(lc_detail::kTorqueHoldPedalBand);
        ++s_.torque_hold_runs;
        const bool pedal_moved = Abs(in.pedal - s_.torque_hold_pedal) > kPedalBand;
        s_.torque_hold = s_.torque_hold_runs <= p.torque_hold_runs && !pedal_moved;
        s_.handback_slow = !pedal_moved;
        s_.throttle = in.throttle_position;
        s_.throttle_active = true;
        s_.torque_request_type =
            s_.torque_hold ? TorqueRequestType::kSet : TorqueRequestType::kNone;
        if (s_.torque_hold) break;
        s_.torque_request = Torque{};
      }
      const Ratio step = s_.handback_slow ? p.comfort_handback_step : p.handback_step;
      if (s_.throttle_active) {  // hand back: ramp to the pedal, then release the request
        s_.throttle += Clamp(in.pedal - s_.throttle, -step, step);
        if (Abs(in.pedal - s_.throttle) <= p.handback_tolerance) s_.throttle_active = false;
      }
      if (!s_.throttle_active) s_.throttle = in.pedal;
      break;
    }
    case Phase::kReady:
    case Phase::kAbort:
      s_.throttle = in.pedal;
      s_.throttle_active = false;
      break;
    case Phase::kSafe:
      break;
  }
}

// ---------------------------------------------------------------------------------------
// 1 ms clutch task
// ---------------------------------------------------------------------------------------
template <class A>
void LaunchController<A>::ClutchStep(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  if (s_.phase == Phase::kSafe) return;
  ++s_.phase_ticks;
  UpdateRings(in);
  switch (s_.phase) {
    case Phase::kReady:
      StepReady(in, p);
      break;
    case Phase::kFill:
      StepFill(in, p);
      break;
    case Phase::kSlip:
      StepSlip(in, p);
      break;
    case Phase::kSync:
      StepSync(in, p);
      break;
    case Phase::kLocked:
      StepLocked(in, p);
      break;
    case Phase::kAbort:
      StepAbort(p);
      break;
    case Phase::kSafe:
      break;
  }
  Actuate(in, p);
}

// Rings of the last 40 ms of clutch-1 slip and hub-1 speed, each sample stored pre-scaled
// by 1/40 so the running sum is the mean (exact in fixed point; in float the sum is rebuilt
// from the ring at every wrap so rounding cannot drift). The hub-1 speed carries the hub's
// torsional ringing (K_c1 against a 0.0072 kg m^2 hub, aliased by the 1 ms sampling).
template <class A>
void LaunchController<A>::UpdateRings(const SensorInputs<A>& in) {
  using Ratio = typename A::Ratio;
  constexpr Ratio kInverseCount = Lit<Ratio>(1.0 / kRateWindowTicks);
  const Speed slip = Cast<Speed>(kInverseCount * (in.drum_speed - in.shaft1_speed));
  const Speed hub = Cast<Speed>(kInverseCount * in.shaft1_speed);
  s_.slip_mean = s_.slip_mean - s_.slip_ring[s_.ring_index] + slip;
  s_.hub_mean = s_.hub_mean - s_.hub_ring[s_.ring_index] + hub;
  s_.slip_ring[s_.ring_index] = slip;
  s_.hub_ring[s_.ring_index] = hub;
  // The rebuilt sum, one term per tick: entry i is written at ring tick i of this 40-tick
  // cycle and not again before the wrap, so adding it now in index order is the same sum
  // (0 + ring[0] + ... + ring[39], the same roundings and saturations) as summing the ring at
  // the wrap, without 80 additions in one run.
  if (s_.ring_index == 0) {
    s_.slip_rebuild = Speed{};
    s_.hub_rebuild = Speed{};
  }
  s_.slip_rebuild += slip;
  s_.hub_rebuild += hub;
  s_.ring_index = static_cast<std::uint8_t>((s_.ring_index + 1) % kRateWindowTicks);
  if (s_.ring_fill < kRateWindowTicks) ++s_.ring_fill;
  if (s_.ring_index == 0) {
    s_.slip_mean = s_.slip_rebuild;
    s_.hub_mean = s_.hub_rebuild;
  }
}

// Ready: clutches open, or the optional creep torque with the brake released. Comfort (no
// creep): the clutches of the selected mode are pre-filled to the kiss point while the car is
// held at rest (fill pulse, then the kiss hold; no torque), and stay there in ready, so a
// launch starts with the fill already done (response delay).
template <class A>
void LaunchController<A>::StepReady(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  const bool creep = p.creep_torque > Torque{} && !in.brake_pressed;
  constexpr Speed kAtRest = Lit<Speed>(lc_detail::kPrefillMaxOutputSpeed_rad_s);
  const bool held_at_rest = in.brake_pressed && Abs(in.output_speed) < kAtRest;
  s_.prefill = comfort(p) && !creep && (s_.prefill || held_at_rest);
  s_.clutch_torque[0] = creep ? p.creep_torque : Torque{};
  s_.clutch_torque[1] = Torque{};
  s_.engaged[0] = creep || s_.prefill;
  s_.engaged[1] = s_.prefill && s_.mode == LaunchMode::kTwoClutch;
  const bool filled = s_.prefill && AdvanceFill(p);
  if (!filled || in.brake_pressed) {
    s_.hold_torque = Torque{};
    s_.total_torque = s_.clutch_torque[0];
    return;
  }
  // Pre-filled, brake released, pedal not (yet) pressed: the hill-hold holds a rolling car.
  constexpr Torque kHoldStep =
      Lit<Torque>(lc_detail::kHillHoldRate_Nm_s * lc_detail::kClutchTaskPeriod_s);
  s_.total_torque += Clamp(HillHold(p) - s_.total_torque, -kHoldStep, kHoldStep);
  s_.clutch_torque[0] = s_.total_torque;
}

template <class A>
bool LaunchController<A>::AdvanceFill(const ControllerParams<A>& p) {
  const std::uint32_t done = p.fill_ticks + p.kiss_hold_ticks;
  bool all = true;
  for (int k = 0; k < 2; ++k) {
    if (!s_.engaged[k]) continue;
    if (s_.fill_ticks[k] < done) ++s_.fill_ticks[k];
    all = all && s_.fill_ticks[k] >= done;
  }
  return all;
}

// Fill: the fill pulse and kiss hold of the engaged clutches. Comfort, launched from a
// pre-fill: the clutches are already at the kiss point, so the fill time (the engine's flare
// before the slip control takes it) carries a small preload torque instead, ramped in over
// the fill time: the car answers the pedal at once (response delay), with ~2 m/s^3.
template <class A>
void LaunchController<A>::StepFill(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  const std::uint32_t fill_time = p.fill_ticks + p.kiss_hold_ticks;
  if (s_.preload) {
    const Torque step = Lit<Torque>(lc_detail::kPreloadTorque_Nm / lc_detail::kPreloadTicks);
    constexpr Torque kHoldStep =
        Lit<Torque>(lc_detail::kHillHoldRate_Nm_s * lc_detail::kClutchTaskPeriod_s);
    if (s_.phase_ticks <= lc_detail::kPreloadTicks) s_.preload_ramp += step;
    const Torque target = s_.preload_ramp + HillHold(p);
    const Torque previous = s_.total_torque;
    s_.total_torque += Clamp(target - s_.total_torque, -kHoldStep, kHoldStep);
    s_.rise_step = s_.total_torque - previous;
    Torque t2 = Cast<Torque>(
        (s_.mode == LaunchMode::kTwoClutch ? p.two_clutch_share : typename A::Ratio{}) *
        s_.total_torque);
    if (in.drum_speed - in.shaft2_speed <= p.lock_slip) t2 = Torque{};
    s_.clutch_torque[1] = t2;
    s_.clutch_torque[0] = s_.total_torque - t2;
    if (s_.phase_ticks < fill_time) return;
  } else if (!AdvanceFill(p)) {
    return;
  }
  const Torque preload = s_.preload ? s_.total_torque : Torque{};
  s_.preload = false;
  Enter(Phase::kSlip);
  s_.target = in.drum_speed;  // the target ramps from where the engine is
  s_.speed_pi.Reset();
  s_.total_torque = preload;  // the slip torque builds on from the preload
  s_.share = s_.mode == LaunchMode::kTwoClutch ? p.two_clutch_share : typename A::Ratio{};
  s_.share_target = s_.share;
  // The cap's balance bound starts at the ECU's estimate (no drum acceleration seen yet).
  s_.balance_speed = in.drum_speed;
  s_.balance_clutch = s_.engine_torque;
}

// Launch model (docs/controller.md, "Synchronisation"): total clutch torque T at the drum,
// clutch 2 share sigma; the hub-1 side sees k T with k = 1 - sigma (1 - i2/i1).
template <class A>
typename A::Ratio LaunchController<A>::HubTorqueFactor(const ControllerParams<A>& p) const {
  using Ratio = typename A::Ratio;
  constexpr Ratio kOne = Lit<Ratio>(1.0);
  return kOne - Cast<Ratio>(s_.share * (kOne - p.gear2_to_1));
}

//   ds/dt = (T_e - T) / J_e - k T / J_v
template <class A>
typename A::Accel LaunchController<A>::ModelSlipRate(const ControllerParams<A>& p) const {
  using Accel = typename A::Accel;
  const Torque hub_torque = Cast<Torque>(HubTorqueFactor(p) * s_.total_torque);
  return Cast<Accel>((s_.engine_torque - s_.total_torque) * p.inv_engine_inertia) -
         Cast<Accel>(hub_torque * p.inv_vehicle_inertia);
}

// Total clutch torque from a speed error (positive: the drum side is too fast, so more clutch
// torque) and a feed-forward, with the rise-rate limit as a moving upper clamp of the PI (so
// its anti-windup sees it), then the split between the clutches.
template <class A>
void LaunchController<A>::SpeedControl(const SensorInputs<A>& in, const ControllerParams<A>& p,
                                       Speed error, Torque feedforward) {
  typename ControllerParams<A>::SpeedPi::Gains gains =
      s_.phase == Phase::kSync ? p.sync_pi : p.speed_pi;
  // The rise-rate limit grows by torque_rise_step_increase per tick from the last increase,
  // up to torque_rise_step: jerk-limited (S-shaped) torque build-up.
  const Torque previous = s_.total_torque;
  if (comfort(p) && s_.phase == Phase::kSlip) {
    // The PI (absolute clamps) gives the demand; a jerk-limited follower moves the torque
    // towards it without overshoot. A follower that lags in the direction the error pushes
    // holds the integrator (anti-windup against the follower and the cap). The demand is
    // capped at slip_torque_cap x the engine's torque (the clutch does not pull the engine
    // down: a drum over its target is the throttle's flare cut's), the hill-hold floor
    // excepted. The engine's torque is the ECU's estimate or, if higher, its own balance at
    // the drum, low-passed over tau (balance_step = dt / tau, balance_gain = J_e / tau):
    //   T_bal = LPF(T_c) + (J_e / tau) (w_d - LPF(w_d)) = LPF(T_c + J_e dw_d/dt),
    // T_c the torque commanded the step before. A low estimate would otherwise lower the cap
    // as the flare cut lowers the throttle, and the two run away together.
    const Torque held = s_.speed_pi.integral();
    const Torque hill = HillHold(p);
    const Torque demand = Max(s_.speed_pi.Step(error, feedforward, gains), hill);
    Torque engine = Max(s_.engine_torque, Torque{});
    if (p.balance_step != typename A::Ratio{}) {
      const Speed rise = in.drum_speed - s_.balance_speed;
      s_.balance_speed += Cast<Speed>(p.balance_step * rise);
      s_.balance_clutch += Cast<Torque>(p.balance_step * (previous - s_.balance_clutch));
      engine = Max(engine, s_.balance_clutch + Cast<Torque>(p.balance_gain * rise));
    }
    const Torque cap = Cast<Torque>(p.slip_torque_cap * engine);
    s_.total_torque = FollowJerkLimited(Max(Min(demand, cap), hill), p);
    const Torque lag = demand - s_.total_torque;
    const bool pushes_up = error > Speed{};
    if ((lag > Torque{} && pushes_up) || (lag < Torque{} && !pushes_up)) s_.speed_pi.Reset(held);
  } else {
    const Torque limit =
        Min(p.torque_rise_step, Max(s_.rise_step, Torque{}) + p.torque_rise_step_increase);
    gains.out_max = Min(gains.out_max, s_.total_torque + limit);
    s_.total_torque = s_.speed_pi.Step(error, feedforward, gains);
  }
  s_.rise_step = s_.total_torque - previous;
  // Clutch 2 carries its share only while its drum side runs faster than its hub, so it can
  // never transmit torque backwards through 2nd gear.
  Torque t2 = Cast<Torque>(s_.share * s_.total_torque);
  if (in.drum_speed - in.shaft2_speed <= p.lock_slip) t2 = Torque{};
  s_.clutch_torque[1] = t2;
  s_.clutch_torque[0] = s_.total_torque - t2;
}

// Comfort hill-hold (fill and slip after a pre-fill): while the car rolls back (40 ms mean hub
// speed below -deadband), a PI on the roll-back speed builds the torque that holds it,
//   floor = H + K_p r,   H += K_i r dt,   r = max(0, -w_hub - deadband),
// H only grows (it learns the grade's holding torque, ~30 Nm at the drum on 10 %). The preload
// and the slip torque do not go below the floor, so the car is not let back down the grade.
template <class A>
typename A::Torque LaunchController<A>::HillHold(const ControllerParams<A>& p) {
  constexpr Speed kDeadband = Lit<Speed>(lc_detail::kHillHoldDeadband_rad_s);
  constexpr typename A::SpeedGain kKp = Lit<typename A::SpeedGain>(lc_detail::kHillHoldKp);
  constexpr typename A::SpeedGain kKiStep =
      Lit<typename A::SpeedGain>(lc_detail::kHillHoldKi * lc_detail::kClutchTaskPeriod_s);
  const Speed rollback = Max(-s_.hub_mean - kDeadband, Speed{});
  s_.hold_torque = Min(s_.hold_torque + Cast<Torque>(kKiStep * rollback), p.speed_pi.out_max);
  return s_.hold_torque + Cast<Torque>(kKp * rollback);
}

// Comfort: one step of the total torque towards `demand` with its rate r (per tick) limited
// to +-r_max and changed by at most delta per tick (jerk). The rate starts to decay once the
// gap left is what decaying from r covers, r^2 / (2 delta), so the torque arrives without
// overshoot (an undamped follower overshoots and, through the engine, rings the loop). The
// torque never goes below 0.
template <class A>
typename A::Torque LaunchController<A>::FollowJerkLimited(Torque demand,
                                                          const ControllerParams<A>& p) const {
  const Torque t = s_.total_torque;
  const Torque r = s_.rise_step;
  const Torque delta = p.comfort_rate_step_delta;
  const Torque gap = demand - t;
  if (Abs(gap) <= delta && Abs(r) <= delta) return Max(demand, Torque{});
  const bool up = gap > Torque{};
  const bool toward = up ? r > Torque{} : r < Torque{};
  const Torque stop = Cast<Torque>(r * r);
  const Torque reach = Cast<Torque>(Abs(gap) * (delta + delta));
  Torque next;
  if (toward && reach <= stop) {
    next = up ? r - delta : r + delta;  // arrive: the rate decays
  } else {
    next = Clamp(up ? r + delta : r - delta, -p.comfort_rate_step, p.comfort_rate_step);
  }
  return Max(t + next, Torque{});
}

// Slip: the engine (drum) speed follows a rate-limited target from the pedal;
//   T = T_e - J_e d(target)/dt + PI(drum - target).
template <class A>
void LaunchController<A>::StepSlip(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  using Accel = typename A::Accel;
  using Ratio = typename A::Ratio;
  const Speed gap = s_.target_final - s_.target;
  if (comfort(p)) {
    ShapeTarget(in, p);
  } else if (gap > p.target_step) {
    s_.target += p.target_step;
    s_.target_rate = p.target_rate;
  } else if (gap < -p.target_step) {
    s_.target -= p.target_step;
    s_.target_rate = -p.target_rate;
  } else {
    s_.target = s_.target_final;
    s_.target_rate = Accel{};
  }
  const Torque feedforward = s_.engine_torque - Cast<Torque>(p.engine_inertia * s_.target_rate);
  // Comfort: the share moves to the road load's (LoadShare) at the release rate.
  s_.share += Clamp(s_.share_target - s_.share, -p.share_release_step, p.share_release_step);
  SpeedControl(in, p, in.drum_speed - s_.target, feedforward);
  if (s_.phase_ticks < lc_detail::kMinSlipTicks) return;
  // Enter synchronisation when the slip left is what the present slip rate removes in
  // about kSyncTime along s*(tau) = s0 (1 - tau/T)^2 (initial slope -2 s0 / T).
  constexpr Accel kMinDecel = Lit<Accel>(lc_detail::kMinSlipDecel_rad_s2);
  constexpr Ratio kHalf = Lit<Ratio>(0.5);
  const Accel decel = Max(-ModelSlipRate(p), kMinDecel);
  const typename A::Time sync_time = comfort(p) ? p.comfort_sync_time : p.sync_time;
  const Speed entry =
      Min(p.sync_entry_slip_max, Cast<Speed>(kHalf * Cast<Speed>(decel * sync_time)));
  const Speed slip = s_.slip_mean;
  if (slip >= entry) return;
  // Comfort: the trajectory ends at the micro-slip (StepSync), so it spans the slip above it.
  s_.micro_slip = comfort(p) ? p.micro_slip : Speed{};
  s_.micro_ticks = 0;
  const Speed slip0 = Max(slip - s_.micro_slip, Speed{});
  s_.sync_slip0 = slip0;
  s_.sync_duration =
      Clamp(Div<typename A::Time>(slip0 + slip0, decel), p.sync_time_min, p.sync_time_max);
  constexpr typename A::Time kOneSecond = Lit<typename A::Time>(1.0);
  s_.sync_inv_duration = Div<typename A::InverseTime>(kOneSecond, s_.sync_duration);
  s_.sync_elapsed = typename A::Time{};
  // The model feed-forward reproduces the present torque at tau = 0 by construction, so the
  // slip-phase integrator (a bias in engine-speed terms) starts again from zero.
  s_.speed_pi.Reset();
  Enter(Phase::kSync);
}

// Comfort: an S-shaped engine speed target. Its acceleration a* builds and decays at
// target_jerk (a_max / T_j) and is limited to the target rate a_max; it starts to decay once
// the gap left is what decaying from a* covers (a*^2 / (2 j)), so the target arrives with
// zero acceleration and the feed-forward J_e a* never steps.
template <class A>
void LaunchController<A>::ShapeTarget(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  using Accel = typename A::Accel;
  using Sq = typename A::AccelSquared;
  constexpr typename A::Time kPeriod = Lit<typename A::Time>(lc_detail::kClutchTaskPeriod_s);
  constexpr Speed kLead = Lit<Speed>(lc_detail::kTargetLeadMax_rad_s);
  const Speed gap = Min(s_.target_final, Max(in.drum_speed + kLead, s_.target)) - s_.target;
  const bool up = gap > Speed{};
  const Accel rate = up ? s_.target_rate : -s_.target_rate;  // in the direction of the gap
  const Sq braking = Cast<Sq>(Cast<Sq>(rate * rate));
  const Sq room = Cast<Sq>(Cast<Sq>(Abs(gap) * Cast<Sq>(p.target_jerk_twice)));
  Accel next = braking >= room ? rate - p.target_jerk_step : rate + p.target_jerk_step;
  next = Clamp(next, Accel{}, p.target_rate);
  const Speed step = Cast<Speed>(next * kPeriod);
  if (step >= Abs(gap) || (next == Accel{} && braking >= room)) {
    s_.target += gap;
    s_.target_rate = Accel{};
    return;
  }
  s_.target = up ? s_.target + step : s_.target - step;
  s_.target_rate = up ? next : -next;
}

// Synchronisation (no lurch): the slip follows s*(tau) = s0 (1 - tau/T)^2, so slip and slip
// acceleration reach zero together at tau = T. Feed-forward from the launch model:
//   T_ff = (T_e - J_e ds*/dt) / (1 + k J_e / J_v),   then PI(slip - s*).
// Clutch 2's share ramps to zero meanwhile (released before clutch 1 can lock).
template <class A>
void LaunchController<A>::StepSync(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  using Ratio = typename A::Ratio;
  using Time = typename A::Time;
  constexpr Time kPeriod = Lit<Time>(lc_detail::kClutchTaskPeriod_s);
  constexpr Ratio kOne = Lit<Ratio>(1.0);
  // Comfort micro-slip: the trajectory ended at micro_slip; held there for micro_hold_ticks
  // (the slipping clutch passes no shuffle back to the engine and dissipates it), then the
  // same law closes it: s* = s_m (1 - tau/T_c)^2, slip and slip rate to zero together.
  if (s_.micro_slip > Speed{} && s_.sync_elapsed == s_.sync_duration &&
      ++s_.micro_ticks >= p.micro_hold_ticks) {
    s_.sync_slip0 = s_.micro_slip;
    s_.micro_slip = Speed{};
    s_.sync_elapsed = Time{};
    s_.sync_duration = p.micro_close_time;
    s_.sync_inv_duration = p.micro_close_inv;
  }
  s_.sync_elapsed = Min(s_.sync_elapsed + kPeriod, s_.sync_duration);
  const Ratio r = Max(kOne - Cast<Ratio>(s_.sync_elapsed * s_.sync_inv_duration), Ratio{});
  const Speed slip_target = Cast<Speed>(Cast<Ratio>(r * r) * s_.sync_slip0) + s_.micro_slip;
  const Speed r_slip0 = Cast<Speed>(r * s_.sync_slip0);
  const typename A::Accel slip_target_rate =
      -Cast<typename A::Accel>((r_slip0 + r_slip0) * s_.sync_inv_duration);
  s_.share = Max(s_.share - p.share_release_step, Ratio{});
  const Speed slip = s_.slip_mean;
  s_.target = s_.hub_mean + slip_target;
  s_.target_rate = slip_target_rate;
  const Ratio denominator = kOne + Cast<Ratio>(HubTorqueFactor(p) * p.engine_over_vehicle_inertia);
  const Torque feedforward = Div<Torque>(
      s_.engine_torque - Cast<Torque>(p.engine_inertia * slip_target_rate), denominator);
  const Torque previous = s_.total_torque;
  SpeedControl(in, p, slip - slip_target, feedforward);
  // Comfort: a clutch whose 1 ms slip reads (nearly) zero has stuck; the torque does not fall
  // any further until the lock-up is confirmed, or a falling capacity breaks it loose again.
  constexpr Speed kStuck = Lit<Speed>(lc_detail::kStuckSlip_rad_s);
  if (comfort(p) && Abs(in.drum_speed - in.shaft1_speed) < kStuck && s_.total_torque < previous) {
    s_.total_torque = previous;
    s_.clutch_torque[0] = previous - s_.clutch_torque[1];
  }
  const bool clutch2_released = s_.share == Ratio{};
  if (clutch2_released) s_.engaged[1] = false;
  s_.lock_ticks = (clutch2_released && Abs(slip) < p.lock_slip) ? s_.lock_ticks + 1 : 0U;
  if (s_.lock_ticks < p.lock_confirm_ticks) return;
  Enter(Phase::kLocked);
  s_.clutch_torque[1] = Torque{};
  s_.engaged[1] = false;
  // Comfort: hold the engine torque at its lock-up value (the ECU's latest estimate), part
  // load only (Throttle, locked).
  s_.torque_hold = comfort(p) && p.torque_hold_runs > 0U && in.pedal < p.torque_hold_pedal_max;
  s_.torque_hold_runs = 0;
  s_.torque_hold_pedal = in.pedal;
  s_.torque_request = s_.engine_torque;
}

// Locked: clutch 1 capacity ramps to margin * max(T_e, 0) + offset; clutch 2 open.
template <class A>
void LaunchController<A>::StepLocked(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  (void)in;
  const Torque hold = Cast<Torque>(p.hold_margin * Max(s_.engine_torque, Torque{})) + p.hold_offset;
  Torque& t1 = s_.clutch_torque[0];
  t1 += Clamp(hold - t1, -p.hold_step, p.hold_step);
  s_.clutch_torque[1] = Torque{};
  s_.engaged[1] = false;
  s_.total_torque = t1;
}

template <class A>
void LaunchController<A>::StepAbort(const ControllerParams<A>& p) {
  for (int k = 0; k < 2; ++k) {
    s_.clutch_torque[k] = Max(s_.clutch_torque[k] - p.abort_step, Torque{});
  }
  s_.total_torque = s_.clutch_torque[0] + s_.clutch_torque[1];
  if (s_.total_torque == Torque{}) {
    Enter(Phase::kReady);
    s_.engaged[0] = s_.engaged[1] = false;
  }
}

template <class A>
void LaunchController<A>::Actuate(const SensorInputs<A>& in, const ControllerParams<A>& p) {
  using Pressure = typename A::Pressure;
  for (int k = 0; k < 2; ++k) {
    const ClutchActuationParams<A>& a = p.clutch[k];
    if (!s_.engaged[k]) {
      s_.pressure_target[k] = Pressure{};
      s_.current[k] = typename A::Current{};
      s_.fill_ticks[k] = 0;  // exhausted: a later engagement fills (and probes) again
      s_.vfs_probe_ticks[k] = 0;
    } else if (s_.prefill && s_.total_torque == Torque{}) {
      s_.current[k] = PrefillCurrent(k, k == 0 ? in.clutch1_pressure : in.clutch2_pressure, p);
      continue;
    } else if (s_.phase == Phase::kFill && !s_.preload) {
      const bool pulse = s_.fill_ticks[k] <= p.fill_ticks;
      s_.pressure_target[k] = pulse ? Pressure{} : a.kiss_pressure;
      s_.current[k] = pulse ? p.fill_current : PressureToCurrent<A>(a.kiss_pressure, a);
    } else {
      s_.pressure_target[k] = TorqueToPressure<A>(s_.clutch_torque[k], a);
      const Pressure measured = k == 0 ? in.clutch1_pressure : in.clutch2_pressure;
      s_.current[k] = comfort(p) && !s_.pressure_open_loop[k]
                          ? ClosedLoopCurrent(k, measured, p)
                          : PressureToCurrent<A>(s_.pressure_target[k], a);
      continue;
    }
    s_.pressure_pi[k].Reset();  // fill and released: open loop, the loop starts afresh
    s_.pressure_implausible_ticks[k] = 0;
  }
}

// Comfort pre-fill in ready (the car held): probe, pulse, hold (lc_detail above). Open loop at
// the kiss current, a solenoid giving more than the table (VFS gain) or a kiss point below the
// calibration's made the clutch carry torque against the brake (robustness campaign: up to
// 74 Nm, docs/campaign.md).
template <class A>
typename A::Current LaunchController<A>::PrefillCurrent(int k, typename A::Pressure measured,
                                                        const ControllerParams<A>& p) {
  using Pressure = typename A::Pressure;
  using Ratio = typename A::Ratio;
  const ClutchActuationParams<A>& a = p.clutch[k];
  if (s_.vfs_probe_ticks[k] < lc_detail::kPrefillProbeTicks) {
    constexpr Pressure kProbe = Lit<Pressure>(lc_detail::kPrefillProbe_Pa);
    ++s_.vfs_probe_ticks[k];
    s_.fill_ticks[k] = 0;  // the fill starts after the probe
    s_.pressure_target[k] = kProbe;
    s_.pressure_pi[k].Reset();
    const typename A::Current probe = PressureToCurrent<A>(kProbe, a);
    if (s_.vfs_probe_ticks[k] == 1) s_.vfs_probe_sum[k] = Pressure{};
    if (s_.vfs_probe_ticks[k] > lc_detail::kPrefillProbeTicks - lc_detail::kPrefillProbeMeanTicks) {
      s_.vfs_probe_sum[k] += measured;
    }
    if (s_.vfs_probe_ticks[k] == lc_detail::kPrefillProbeTicks) {
      constexpr Ratio kInverseCount = Lit<Ratio>(1.0 / lc_detail::kPrefillProbeMeanTicks);
      const Pressure mean = Cast<Pressure>(kInverseCount * s_.vfs_probe_sum[k]);
      // g = VFS^-1(p_measured) / i_probe: the current the table needs for what the valve gave.
      const Ratio inverse = Div<Ratio>(probe, PressureToCurrent<A>(mean, a));
      s_.vfs_inverse_gain[k] = s_.pressure_open_loop[k]
                                   ? Lit<Ratio>(1.0)
                                   : Clamp(inverse, Lit<Ratio>(1.0 / lc_detail::kPrefillGainMax),
                                           Lit<Ratio>(1.0 / lc_detail::kPrefillGainMin));
    }
    return probe;
  }
  constexpr Pressure kMargin = Lit<Pressure>(lc_detail::kPrefillMargin_Pa);
  constexpr Pressure kPulseEnd = Lit<Pressure>(lc_detail::kPrefillPulseEnd_Pa);
  const Pressure hold = Max(a.kiss_pressure - kMargin, Pressure{});
  if (s_.fill_ticks[k] <= p.fill_ticks) {
    if (measured < a.kiss_pressure - kPulseEnd) {
      s_.pressure_target[k] = Pressure{};
      s_.pressure_pi[k].Reset();
      return p.fill_current;
    }
    s_.fill_ticks[k] = p.fill_ticks + 1;  // the stroke is (nearly) done: the pulse ends here
  }
  s_.pressure_target[k] = hold;
  constexpr typename ControllerParams<A>::PressurePi::Gains kTrim = {
      Ratio{}, Lit<Ratio>(lc_detail::kPrefillTrimKi_per_s * lc_detail::kClutchTaskPeriod_s),
      Pressure{}, Lit<Pressure>(1.0e6)};
  const Pressure command = s_.pressure_pi[k].Step(hold - measured, hold, kTrim);
  return Cast<typename A::Current>(s_.vfs_inverse_gain[k] * PressureToCurrent<A>(command, a));
}

// Comfort: the 1 ms pressure loop of clutch k around the inverse VFS table,
//   p_cmd = clamp(p* + Kp e + I, 0, p_table_max),  e = p* - p_sensor,  i = VFS^-1(p_cmd),
// with conditional integration (anti-windup). A sensor that disagrees with the target by more
// than the plausible error for the plausible time is not believed: that clutch goes back to
// open loop (i = VFS^-1(p*)) until the next Init.
template <class A>
typename A::Current LaunchController<A>::ClosedLoopCurrent(int k, typename A::Pressure measured,
                                                           const ControllerParams<A>& p) {
  const typename A::Pressure target = s_.pressure_target[k];
  const typename A::Pressure error = target - measured;
  const bool implausible = Abs(error) > p.pressure_plausible_error;
  s_.pressure_implausible_ticks[k] = implausible ? s_.pressure_implausible_ticks[k] + 1 : 0U;
  if (s_.pressure_implausible_ticks[k] >= p.pressure_plausible_ticks) {
    s_.pressure_open_loop[k] = true;
    return PressureToCurrent<A>(target, p.clutch[k]);
  }
  // Below the kiss point the piston is still stroking (the pressure is the return spring's):
  // the integrator holds, or it winds up over the stroke and kicks the torque at contact, and
  // the command is raised by kStrokeBoost_Pa until just before the pack, so the rest of the
  // stroke from the pre-fill's hold (kPrefillMargin_Pa below) does not crawl.
  const typename A::Pressure held = s_.pressure_pi[k].integral();
  typename A::Pressure command = s_.pressure_pi[k].Step(error, target, p.pressure_pi);
  if (measured < p.clutch[k].kiss_pressure) s_.pressure_pi[k].Reset(held);
  if (measured <
      p.clutch[k].kiss_pressure - Lit<typename A::Pressure>(lc_detail::kStrokeBoostUntil_Pa)) {
    command += Lit<typename A::Pressure>(lc_detail::kStrokeBoost_Pa);
  }
  return Cast<typename A::Current>(s_.vfs_inverse_gain[k] *
                                   PressureToCurrent<A>(command, p.clutch[k]));
}

}  // namespace dct::tcu
