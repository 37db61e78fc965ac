#pragma once
// Engine torque model (docs/plant-model.md section "Engine"). Internal to the plant.
#include "plant/params.hpp"

namespace dct::plant::engine {

// Closed-throttle drag (friction + pumping), signed with the speed (Nm, positive opposes).
double Drag_Nm(const EngineParams& e, double speed_rad_s);
// Mean net torque at the crank (Nm) for an actual throttle 0..1.
double MeanTorque_Nm(const EngineParams& e, double throttle, double speed_rad_s);
// Firing pulsation (Nm) at crank angle, zero when disabled.
double Pulsation_Nm(const EngineParams& e, double throttle, double speed_rad_s, double angle_rad);
// Throttle that holds the engine at idle with no load (bisection), for Reset.
double IdleThrottle(const EngineParams& e);

}  // namespace dct::plant::engine
