// Engine, gearbox and open differential, as torques on the driven wheels.
//
// The clutch is modelled as locked whenever the engine would turn above idle, so the engine speed follows
// the driven wheels (ω_engine = G · mean ω_driven, G = gear ratio · final drive); below idle it slips and
// the engine delivers its idle torque (a launch). The engine's inertia is reflected onto the driven wheels
// as I_e G² / n_driven. The open differential splits the torque equally between the driven wheels.
#pragma once

#include "physics/vehicle_params.hpp"

namespace cw::physics {

// Full-throttle torque (N·m) at `rpm`, linear between the curve's points and held flat beyond its ends.
double engine_curve(const EngineParams& e, double rpm);

// Net engine torque (N·m) at `rpm` and `throttle` ∈ [0, 1]: throttle · curve − (1 − throttle) · friction,
// friction rising linearly to braking_torque at the redline; above the redline the fuel is cut.
double engine_torque(const EngineParams& e, double rpm, double throttle);

// Overall ratio (engine turns per wheel turn) of `gear`: −1 reverse (negative), 0 neutral (0), 1..n.
double overall_ratio(const GearboxParams& g, int gear);

// The automatic's choice of forward gear at `rpm` in `gear`: one up above upshift_rpm, one down below
// downshift_rpm (never below first), else unchanged.
int automatic_gear(const GearboxParams& g, int gear, double rpm);

}  // namespace cw::physics
