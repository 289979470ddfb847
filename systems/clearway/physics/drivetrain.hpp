// Engine, gearbox and open differential, as torques on the driven wheels.
//
// The clutch is modelled as locked whenever the engine would turn above idle, so the engine speed follows
// the driven wheels (ω_engine = G · mean ω_driven, G = gear ratio · final drive); below idle it slips and
// the engine delivers its idle torque (a launch). The engine's inertia is reflected onto the driven wheels
// as I_e G² / n_driven. The open differential splits the torque equally between the driven wheels.
#pragma once

#include "clearway/physics/vehicle_params.hpp"

namespace cw::physics {

// How far past the redline (rpm) an engine may turn: the fuel is cut at the redline, so it rises above it
// only by what the wheels drive it to in one sub-step, or when the wheels overspeed it on a downshift
// (the automatic shifts up first).
inline constexpr double kLimiterBandRpm = 200.0;

// Full-throttle torque (N·m) at `rpm`, linear between the curve's points and held flat beyond its ends.
double engine_curve(const EngineParams& e, double rpm);

// Net engine torque (N·m) at `rpm` and `throttle` ∈ [0, 1]: throttle · curve − (1 − throttle) · friction,
// friction rising linearly to braking_torque at the redline; above the redline the fuel is cut.
double engine_torque(const EngineParams& e, double rpm, double throttle);

// Overall ratio (engine turns per wheel turn) of `gear`: −1 reverse (negative), 0 neutral (0), 1..n.
double overall_ratio(const GearboxParams& g, int gear);

// What the automatic's controller reads for its next decision.
struct ShiftInput {
  int gear = 1;                // the forward gear engaged
  double road_speed = 0.0;     // m/s along the car's heading
  double road_rpm = 0.0;       // the engine speed the road speed makes in this gear (no slip)
  double engine_rpm = 0.0;     // the engine's own speed, which wheelspin or an obstacle can raise
  double throttle = 0.0;       // 0..1
  double upshift_speed = 0.0;  // m/s, the road speed at the latest upshift
};

// The automatic's choice of forward gear:
//   - one up when the engine turns faster than upshift_rpm, by the road's speed or its own: at the
//     limiter a gearbox controller shifts up whatever the road speed, with the driven wheels slipping
//     or the car held against an obstacle, as a driver would;
//   - one down when the road speed's engine speed falls below downshift_rpm, once the car has slowed
//     below its speed at the last upshift or the throttle is off (without this, a car that shifted up
//     with spinning wheels would shift straight back down when they grip, and hunt);
//   - first gear again at a standstill with the throttle off;
//   - else unchanged (never below first, never above the top gear).
int automatic_shift(const GearboxParams& g, const ShiftInput& in);

}  // namespace cw::physics
