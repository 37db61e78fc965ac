#pragma once
// The controller's parameters in its own arithmetic, derived once from the checked
// calibration block (Init time). Rates are folded into per-step increments here so that the
// tasks never multiply by a time step. The derivation uses float arithmetic in both builds
// (on a Cortex-M3 that is libgcc's IEEE soft-float, at Init only); the 1 ms and 10 ms tasks
// of the fixed-point build are integer-only.

#include <cstdint>

#include "dct/can/values.hpp"
#include "dct/tcu/actuation.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/pi_controller.hpp"
#include "dct/tcu/task_periods.hpp"

namespace dct::tcu {

// Defined once, with its value table, in the catalogue (LaunchModeRequest, TCU_STATUS.LaunchMode).
using LaunchMode = can::LaunchMode;
// Engine torque intervention of TCU_ENGINE_REQUEST, defined in the catalogue.
using TorqueRequestType = can::TorqueRequestType;

inline constexpr int kTargetTablePoints = 4;

template <class A>
struct ControllerParams {
  using SpeedPi = PiController<typename A::Speed, typename A::SpeedGain, typename A::Torque>;

  Strategy strategy = Strategy::kPaperBaseline;
  LaunchMode default_mode = LaunchMode::kOneClutch;
  typename A::Ratio pedal_launch{};
  typename A::Ratio pedal_release{};
  typename A::Torque creep_torque{};
  // fill
  typename A::Current fill_current{};
  std::uint32_t fill_ticks = 0;  // 1 ms ticks
  std::uint32_t kiss_hold_ticks = 0;
  // slip
  // engine speed target: x pedal, y rad/s
  PreparedTable<A, typename A::Ratio, typename A::Speed, kTargetTablePoints> target{};
  typename A::Accel target_rate{};  // rad/s^2
  typename A::Speed target_step{};  // rad/s per 1 ms tick
  typename A::Inertia engine_inertia{};
  typename SpeedPi::Gains speed_pi{};              // slip phase; out_max = clutch torque ceiling
  typename SpeedPi::Gains sync_pi{};               // synchronisation
  typename A::Torque torque_rise_step{};           // Nm per 1 ms tick
  typename A::Torque torque_rise_step_increase{};  // Nm per tick, per tick
  typename A::Ratio two_clutch_share{};
  typename A::Ratio share_release_step{};  // share per 1 ms tick during synchronisation
  // throttle
  typename A::Speed idle_speed{};
  typename A::Speed stall_margin{};
  typename A::RatioPerSpeed stall_gain{};
  typename A::Speed flare_band{};
  typename A::RatioPerSpeed flare_gain{};
  typename A::Ratio throttle_max{};
  typename A::Ratio handback_step{};  // per 10 ms tick
  typename A::Ratio handback_tolerance{};
  // synchronisation, lock-up, abort
  typename A::Inertia vehicle_inertia{};             // kg m^2 at input shaft 1
  typename A::InverseInertia inv_engine_inertia{};   // 1/(kg m^2)
  typename A::InverseInertia inv_vehicle_inertia{};  // 1/(kg m^2)
  typename A::Ratio engine_over_vehicle_inertia{};
  typename A::Ratio gear2_to_1{};  // i2 / i1
  typename A::Time sync_time{};
  typename A::Speed sync_entry_slip_max{};
  typename A::Time sync_time_min{};
  typename A::Time sync_time_max{};
  typename A::Speed lock_slip{};
  std::uint32_t lock_confirm_ticks = 0;
  typename A::Ratio hold_margin{};
  typename A::Torque hold_offset{};
  typename A::Torque hold_step{};     // Nm per 1 ms tick
  typename A::Torque abort_step{};    // Nm per 1 ms tick
  std::uint32_t safe_ramp_ticks = 0;  // safe state: current ramp length (safe_ramp.hpp)
  ClutchActuationParams<A> clutch[2]{};
  // comfort strategy
  typename A::Torque comfort_rate_step{};        // Nm per tick, |dT/dt| limit
  typename A::Torque comfort_rate_step_delta{};  // Nm per tick, per tick
  typename A::Accel target_jerk_step{};          // rad/s^2 per tick
  typename A::AccelSquared target_jerk_twice{};  // 2 x rad/s^3 (braking distance test)
  typename A::Time comfort_sync_time{};
  using PressurePi = PiController<typename A::Pressure, typename A::Ratio, typename A::Pressure>;
  typename PressurePi::Gains pressure_pi{};
  typename A::Pressure pressure_plausible_error{};
  std::uint32_t pressure_plausible_ticks = 0;
  std::uint32_t torque_hold_runs = 0;  // 10 ms strategy runs of the post-lock-up torque hold
  typename A::Ratio torque_hold_pedal_max{};
  typename A::Ratio comfort_handback_step{};  // per 10 ms tick
  typename A::Ratio slip_torque_cap{};        // times the ECU torque estimate
  typename A::Ratio balance_step{};           // dt / tau of the cap's balance filter (0: off)
  typename A::SpeedGain balance_gain{};       // Nm/(rad/s), J_e / tau
  typename A::Speed micro_slip{};             // rad/s, synchronisation ends here (0: off)
  std::uint32_t micro_hold_ticks = 0;         // 1 ms ticks the micro-slip is held
  typename A::Time micro_close_time{};        // s, then slip to zero over this
  typename A::InverseTime micro_close_inv{};  // 1/s
  typename A::Ratio share_zero_load{};        // road load / T_e at which clutch 2's share is 0
};

namespace params_detail {
inline constexpr std::uint32_t Ticks(float seconds) {
  const float t = seconds / kClutchTaskPeriod_s + 0.5F;
  return t <= 0.0F ? 0U : static_cast<std::uint32_t>(t);
}
}  // namespace params_detail

// The comfort strategy's parameters (LaunchStrategy 1).
template <class A>
void DeriveComfortParams(const CalibrationBlock& c, ControllerParams<A>& r) {
  constexpr float dt = kClutchTaskPeriod_s;
  const float rate_step = c.Get(Param::kComfortTorqueRate_Nm_s) * dt;
  r.comfort_rate_step = FromFloat<typename A::Torque>(rate_step);
  r.comfort_rate_step_delta =
      FromFloat<typename A::Torque>(rate_step * dt / c.Get(Param::kComfortTorqueJerkTime_s));
  const float jerk = c.Get(Param::kTargetRate_rad_s2) / c.Get(Param::kComfortTargetJerkTime_s);
  r.target_jerk_step = FromFloat<typename A::Accel>(jerk * dt);
  r.target_jerk_twice = FromFloat<typename A::AccelSquared>(2.0F * jerk);
  r.comfort_sync_time = FromFloat<typename A::Time>(c.Get(Param::kComfortSyncTime_s));
  r.pressure_pi.kp = FromFloat<typename A::Ratio>(c.Get(Param::kPressureKp));
  r.pressure_pi.ki_per_step = FromFloat<typename A::Ratio>(c.Get(Param::kPressureKi_per_s) * dt);
  r.pressure_pi.out_min = typename A::Pressure{};
  r.pressure_pi.out_max = FromFloat<typename A::Pressure>(c.Get(Param::kVfsPressure7_Pa));
  r.pressure_plausible_error =
      FromFloat<typename A::Pressure>(c.Get(Param::kPressurePlausibleError_Pa));
  r.pressure_plausible_ticks = params_detail::Ticks(c.Get(Param::kPressurePlausibleTime_s));
  r.torque_hold_runs =
      params_detail::Ticks(c.Get(Param::kComfortTorqueHoldTime_s) * (dt / kStrategyTaskPeriod_s));
  r.torque_hold_pedal_max = FromFloat<typename A::Ratio>(c.Get(Param::kComfortTorqueHoldPedalMax));
  r.comfort_handback_step = FromFloat<typename A::Ratio>(c.Get(Param::kComfortHandbackRate_per_s) *
                                                         kStrategyTaskPeriod_s);
  r.slip_torque_cap = FromFloat<typename A::Ratio>(c.Get(Param::kComfortSlipTorqueCap));
  const float balance_time = c.Get(Param::kComfortSlipCapBalanceTime_s);
  if (balance_time > 0.0F) {
    r.balance_step = FromFloat<typename A::Ratio>(dt / balance_time);
    r.balance_gain =
        FromFloat<typename A::SpeedGain>(c.Get(Param::kEngineInertia_kg_m2) / balance_time);
  }
  r.micro_slip = FromFloat<typename A::Speed>(c.Get(Param::kComfortMicroSlip_rad_s));
  r.micro_hold_ticks = params_detail::Ticks(c.Get(Param::kComfortMicroSlipTime_s));
  r.micro_close_time = FromFloat<typename A::Time>(c.Get(Param::kComfortMicroCloseTime_s));
  r.micro_close_inv =
      FromFloat<typename A::InverseTime>(1.0F / c.Get(Param::kComfortMicroCloseTime_s));
  r.share_zero_load = FromFloat<typename A::Ratio>(c.Get(Param::kComfortShareZeroLoad));
}

// Builds the parameters from a block that passed ValidateCalibration.
template <class A>
[[nodiscard]] ControllerParams<A> DeriveParams(const CalibrationBlock& c) {
  using T = A;
  using params_detail::Ticks;
  const auto get = [&c](Param p) { return c.Get(p); };
  ControllerParams<A> r;
  r.strategy = get(Param::kLaunchStrategy) >= 0.5F ? Strategy::kComfort : Strategy::kPaperBaseline;
  r.default_mode =
      get(Param::kLaunchModeDefault) >= 1.5F ? LaunchMode::kTwoClutch : LaunchMode::kOneClutch;
  r.pedal_launch = FromFloat<typename T::Ratio>(get(Param::kPedalLaunchThreshold));
  r.pedal_release = FromFloat<typename T::Ratio>(get(Param::kPedalReleaseThreshold));
  r.creep_torque = FromFloat<typename T::Torque>(get(Param::kCreepTorque_Nm));
  r.fill_current = FromFloat<typename T::Current>(get(Param::kFillCurrent_A));
  r.fill_ticks = Ticks(get(Param::kFillTime_s));
  r.kiss_hold_ticks = Ticks(get(Param::kKissHoldTime_s));
  for (int i = 0; i < kTargetTablePoints; ++i) {
    const auto off = static_cast<std::uint16_t>(i);
    r.target.x[i] = FromFloat<typename T::Ratio>(
        get(static_cast<Param>(static_cast<std::uint16_t>(Param::kTargetPedal0) + off)));
    r.target.y[i] = FromFloat<typename T::Speed>(
        get(static_cast<Param>(static_cast<std::uint16_t>(Param::kTargetSpeed0_rad_s) + off)));
  }
  r.target.Prepare();
  r.target_rate = FromFloat<typename T::Accel>(get(Param::kTargetRate_rad_s2));
  r.target_step =
      FromFloat<typename T::Speed>(get(Param::kTargetRate_rad_s2) * kClutchTaskPeriod_s);
  r.engine_inertia = FromFloat<typename T::Inertia>(get(Param::kEngineInertia_kg_m2));
  r.speed_pi.kp = FromFloat<typename T::SpeedGain>(get(Param::kSpeedKp_Nm_per_rad_s));
  r.speed_pi.ki_per_step =
      FromFloat<typename T::SpeedGain>(get(Param::kSpeedKi_Nm_per_rad) * kClutchTaskPeriod_s);
  r.speed_pi.out_min = typename T::Torque{};
  r.speed_pi.out_max = FromFloat<typename T::Torque>(get(Param::kClutchTorqueMax_Nm));
  r.sync_pi = r.speed_pi;
  r.sync_pi.kp = FromFloat<typename T::SpeedGain>(get(Param::kSyncKp_Nm_per_rad_s));
  r.sync_pi.ki_per_step =
      FromFloat<typename T::SpeedGain>(get(Param::kSyncKi_Nm_per_rad) * kClutchTaskPeriod_s);
  r.torque_rise_step =
      FromFloat<typename T::Torque>(get(Param::kTorqueRiseRate_Nm_s) * kClutchTaskPeriod_s);
  r.torque_rise_step_increase =
      FromFloat<typename T::Torque>(get(Param::kTorqueRiseRate_Nm_s) * kClutchTaskPeriod_s *
                                    kClutchTaskPeriod_s / get(Param::kTorqueRiseBuildTime_s));
  r.two_clutch_share = FromFloat<typename T::Ratio>(get(Param::kTwoClutchShare));
  r.share_release_step = FromFloat<typename T::Ratio>(
      get(Param::kTwoClutchShare) * kClutchTaskPeriod_s / get(Param::kClutch2ReleaseTime_s));
  r.idle_speed = FromFloat<typename T::Speed>(get(Param::kIdleSpeed_rad_s));
  r.stall_margin = FromFloat<typename T::Speed>(get(Param::kStallMargin_rad_s));
  r.stall_gain = FromFloat<typename T::RatioPerSpeed>(get(Param::kStallGain_per_rad_s));
  r.flare_band = FromFloat<typename T::Speed>(get(Param::kFlareBand_rad_s));
  r.flare_gain = FromFloat<typename T::RatioPerSpeed>(get(Param::kFlareGain_per_rad_s));
  r.throttle_max = FromFloat<typename T::Ratio>(get(Param::kLaunchThrottleMax));
  r.handback_step =
      FromFloat<typename T::Ratio>(get(Param::kHandbackRate_per_s) * kStrategyTaskPeriod_s);
  r.handback_tolerance = FromFloat<typename T::Ratio>(get(Param::kHandbackTolerance));
  r.vehicle_inertia = FromFloat<typename T::Inertia>(get(Param::kVehicleInertia_kg_m2));
  r.inv_engine_inertia =
      FromFloat<typename T::InverseInertia>(1.0F / get(Param::kEngineInertia_kg_m2));
  r.inv_vehicle_inertia =
      FromFloat<typename T::InverseInertia>(1.0F / get(Param::kVehicleInertia_kg_m2));
  r.engine_over_vehicle_inertia = FromFloat<typename T::Ratio>(get(Param::kEngineInertia_kg_m2) /
                                                               get(Param::kVehicleInertia_kg_m2));
  r.gear2_to_1 = FromFloat<typename T::Ratio>(get(Param::kGear2To1Ratio));
  r.sync_time = FromFloat<typename T::Time>(get(Param::kSyncTime_s));
  r.sync_entry_slip_max = FromFloat<typename T::Speed>(get(Param::kSyncEntrySlipMax_rad_s));
  r.sync_time_min = FromFloat<typename T::Time>(get(Param::kSyncTimeMin_s));
  r.sync_time_max = FromFloat<typename T::Time>(get(Param::kSyncTimeMax_s));
  r.lock_slip = FromFloat<typename T::Speed>(get(Param::kLockSlip_rad_s));
  r.lock_confirm_ticks = Ticks(get(Param::kLockConfirmTime_s));
  r.hold_margin = FromFloat<typename T::Ratio>(get(Param::kHoldMargin));
  r.hold_offset = FromFloat<typename T::Torque>(get(Param::kHoldOffset_Nm));
  r.hold_step = FromFloat<typename T::Torque>(get(Param::kHoldRampRate_Nm_s) * kClutchTaskPeriod_s);
  r.abort_step =
      FromFloat<typename T::Torque>(get(Param::kAbortRampRate_Nm_s) * kClutchTaskPeriod_s);
  r.safe_ramp_ticks = Ticks(get(Param::kSafeRampTime_s));

  const Param geometry[2][5] = {
      {Param::kClutch1Surfaces, Param::kClutch1MeanRadius_m, Param::kClutch1Mu,
       Param::kClutch1PistonArea_m2, Param::kClutch1KissPressure_Pa},
      {Param::kClutch2Surfaces, Param::kClutch2MeanRadius_m, Param::kClutch2Mu,
       Param::kClutch2PistonArea_m2, Param::kClutch2KissPressure_Pa}};
  for (int k = 0; k < 2; ++k) {
    ClutchActuationParams<A>& a = r.clutch[k];
    const float torque_per_pressure_Nm_Pa =
        get(geometry[k][0]) * get(geometry[k][1]) * get(geometry[k][2]) * get(geometry[k][3]);
    a.pressure_per_torque =
        FromFloat<typename T::PressurePerTorque>(1.0F / torque_per_pressure_Nm_Pa);
    a.kiss_pressure = FromFloat<typename T::Pressure>(get(geometry[k][4]));
    a.pressure_max = FromFloat<typename T::Pressure>(get(Param::kPressureMax_Pa));
    for (int i = 0; i < kVfsTablePoints; ++i) {
      const auto off = static_cast<std::uint16_t>(i);
      a.vfs.x[i] = FromFloat<typename T::Pressure>(
          get(static_cast<Param>(static_cast<std::uint16_t>(Param::kVfsPressure0_Pa) + off)));
      a.vfs.y[i] = FromFloat<typename T::Current>(
          get(static_cast<Param>(static_cast<std::uint16_t>(Param::kVfsCurrent0_A) + off)));
    }
    a.vfs.Prepare();
  }
  DeriveComfortParams(c, r);
  return r;
}

}  // namespace dct::tcu
