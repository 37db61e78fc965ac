#pragma once
// Plausibility of the received signals beyond their frames' E2E and range checks: signals that
// each look valid but cannot all be true together, or that disagree with what the TCU itself
// commands. Every check has its diagnostic (dct/can/values.hpp), a debounce in 1 ms runs and a
// reaction (fault_reaction.hpp); docs/controller.md, "Plausibility", has the table and where
// each threshold comes from. The signal checks sample every 10 ms, the pressure checks 1 ms.
//
//   brake and pedal   brake switch pressed with the pedal above 10 %                    0x51
//   engine vs drum    |w_engine - w_drum| (they are joined by the input damper, so they
//                     differ only by its twist rate and the 10 ms age of ENGINE_STATUS) 0x52
//   shafts vs output  |w_shaft,k - i_k w_output| (the gears mesh with the output shaft;
//                     only input shaft torsion separates them)                     0x53, 0x54
//   pressure vs VFS   the sensor against p_model = VFS(i_commanded), lagged by the valve's
//                     time constant, while the clutch is engaged past the fill (slip, sync,
//                     locked): high 0x55, 0x56 (safe, immediate), low 0x57, 0x58 (degraded)
// Frozen signals are frozen_signal.hpp. Both arithmetics, allocation-free; the checks run
// once every receive message has been received at least once.

#include <cstdint>

#include "dct/tcu/actuation.hpp"
#include "dct/tcu/arithmetic.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/debounce.hpp"
#include "dct/tcu/diagnostic.hpp"
#include "dct/tcu/fault_reaction.hpp"
#include "dct/tcu/interpolation.hpp"
#include "dct/tcu/launch_controller.hpp"
#include "dct/tcu/sensor_inputs.hpp"

namespace dct::tcu {

namespace plaus_detail {
// The signal checks sample every 10 ms (their inputs come at 10 ms, and the 1 ms task's budget
// is short), their debounces count samples; the pressure checks run every 1 ms.
inline constexpr double kBrakePedal = 0.10;              // pedal with the brake: implausible above
inline constexpr std::uint16_t kBrakePedalSamples = 20;  // 200 ms: a foot change may overlap
inline constexpr double kEngineDrum_rad_s = 25.0;
inline constexpr std::uint16_t kEngineDrumSamples = 5;  // 50 ms
inline constexpr double kGear1Ratio = 3.78;             // 1st gear, input shaft 1 / output [plant]
inline constexpr double kShaftOutput_rad_s = 15.0;
inline constexpr std::uint16_t kShaftOutputSamples = 5;  // 50 ms
inline constexpr double kPressureBand_Pa = 150.0e3;      // + kPressureBandFraction x p_model
inline constexpr double kPressureBandFraction = 0.25;
inline constexpr std::uint16_t kPressureRuns = 50;
// The valve's pressure lag: first order, tau = 8 ms (the VFS circuit's 10-90 % rise of
// 17.6 ms, docs/plant-model.md section 8, is 2.2 tau): 1 - exp(-1 ms / 8 ms).
inline constexpr double kModelLagPerRun = 0.1175;
inline constexpr std::uint8_t kCodeCount = 11;  // 0x51 .. 0x5B (the last three: frozen)
inline constexpr std::uint8_t kFirstCode = 0x51;
}  // namespace plaus_detail

template <class A>
class Plausibility {
 public:
  using Pressure = typename A::Pressure;
  using Current = typename A::Current;
  using Speed = typename A::Speed;

  // Init: the forward VFS model (current -> pressure) from the calibration's table.
  void Reset(const ControllerParams<A>& p) {
    *this = Plausibility{};
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < kVfsTablePoints; ++i) {
        model_table_[k].x[i] = p.clutch[k].vfs.y[i];
        model_table_[k].y[i] = p.clutch[k].vfs.x[i];
      }
      model_table_[k].Prepare();
    }
    gear_ratio_[0] = Lit<typename A::Ratio>(plaus_detail::kGear1Ratio);
    gear_ratio_[1] = Cast<typename A::Ratio>(gear_ratio_[0] * p.gear2_to_1);
  }

  // Every 10 ms: brake and pedal, engine and drum, shafts and output.
  void StepSignals(const SensorInputs<A>& in) {
    using namespace plaus_detail;
    constexpr typename A::Ratio kPedal = Lit<typename A::Ratio>(kBrakePedal);
    constexpr Speed kEngineDrum = Lit<Speed>(kEngineDrum_rad_s);
    constexpr Speed kShaft = Lit<Speed>(kShaftOutput_rad_s);
    Check(Diagnostic::kBrakeAndPedal, brake_pedal_, in.brake_pressed && in.pedal > kPedal,
          kBrakePedalSamples);
    Check(Diagnostic::kEngineDrumSpeed, engine_drum_,
          Abs(in.engine_speed - in.drum_speed) > kEngineDrum, kEngineDrumSamples);
    const Speed shaft[2] = {in.shaft1_speed, in.shaft2_speed};
    constexpr Diagnostic kShaftCodes[2] = {Diagnostic::kShaft1OutputSpeed,
                                           Diagnostic::kShaft2OutputSpeed};
    for (int k = 0; k < 2; ++k) {
      const Speed geared = Cast<Speed>(gear_ratio_[k] * in.output_speed);
      Check(kShaftCodes[k], shaft_output_[k], Abs(shaft[k] - geared) > kShaft, kShaftOutputSamples);
    }
  }

  // Every 1 ms run, after the clutch task (s.current is what this run commands): the pressure
  // sensors against the VFS model, while each clutch is engaged past its fill.
  void StepPressure(const SensorInputs<A>& in, const ControllerState<A>& s) {
    using namespace plaus_detail;
    constexpr typename A::Ratio kLag = Lit<typename A::Ratio>(kModelLagPerRun);
    constexpr typename A::Ratio kFraction = Lit<typename A::Ratio>(kPressureBandFraction);
    constexpr Pressure kBand = Lit<Pressure>(kPressureBand_Pa);
    const bool past_fill =
        s.phase == Phase::kSlip || s.phase == Phase::kSync || s.phase == Phase::kLocked;
    const Pressure measured[2] = {in.clutch1_pressure, in.clutch2_pressure};
    for (int k = 0; k < 2; ++k) {
      if (!past_fill || !s.engaged[k]) {  // not checked: no model to run either
        active_[k] = false;
        high_[k].Reset();
        low_[k].Reset();
        continue;
      }
      const Pressure steady = model_table_[k].Lookup(s.current[k]);
      // At the fill's end the pressure is the kiss hold's, which the current gives steadily.
      model_[k] = active_[k] ? model_[k] + Cast<Pressure>(kLag * (steady - model_[k])) : steady;
      active_[k] = true;
      const Pressure band = kBand + Cast<Pressure>(kFraction * model_[k]);
      Check(kHighCodes[k], high_[k], measured[k] > model_[k] + band, kPressureRuns);
      Check(kLowCodes[k], low_[k], measured[k] < model_[k] - band, kPressureRuns);
    }
  }

  // The first failed check whose reaction is the safe state (its diagnostic), 0 while none.
  [[nodiscard]] std::uint8_t safe_code() const { return safe_code_; }
  // Degraded: clutch k's pressure sensor reads low against the model.
  [[nodiscard]] bool pressure_low(int k) const { return failed(kLowCodes[k == 0 ? 0 : 1]); }
  [[nodiscard]] bool failed(Diagnostic d) const { return (failed_ & Bit(d)) != 0U; }
  [[nodiscard]] bool tested(Diagnostic d) const { return (tested_ & Bit(d)) != 0U; }
  [[nodiscard]] Pressure model_pressure(int k) const { return model_[k == 0 ? 0 : 1]; }

 private:
  static constexpr Diagnostic kHighCodes[2] = {Diagnostic::kClutch1PressureHigh,
                                               Diagnostic::kClutch2PressureHigh};
  static constexpr Diagnostic kLowCodes[2] = {Diagnostic::kClutch1PressureLow,
                                              Diagnostic::kClutch2PressureLow};

  static constexpr std::uint16_t Bit(Diagnostic d) {
    return static_cast<std::uint16_t>(1U
                                      << (static_cast<std::uint8_t>(d) - plaus_detail::kFirstCode));
  }

  void Check(Diagnostic d, Debounce& debounce, bool condition, std::uint16_t runs) {
    tested_ = static_cast<std::uint16_t>(tested_ | Bit(d));
    if (!debounce.Step(condition, runs) || failed(d)) return;
    failed_ = static_cast<std::uint16_t>(failed_ | Bit(d));
    if (ReactionOf(static_cast<std::uint8_t>(d)) != FaultReaction::kDegraded && safe_code_ == 0) {
      safe_code_ = static_cast<std::uint8_t>(d);
    }
  }

  PreparedTable<A, Current, Pressure, kVfsTablePoints> model_table_[2]{};
  typename A::Ratio gear_ratio_[2]{};
  Pressure model_[2]{};
  bool active_[2] = {false, false};
  Debounce brake_pedal_{};
  Debounce engine_drum_{};
  Debounce shaft_output_[2]{};
  Debounce high_[2]{};
  Debounce low_[2]{};
  std::uint16_t failed_ = 0;
  std::uint16_t tested_ = 0;
  std::uint8_t safe_code_ = 0;
};

}  // namespace dct::tcu
