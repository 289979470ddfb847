// Pieces of the car model shared by the two integrators (car.cpp: semi-implicit Euler; rk4.cpp: RK4), so
// both integrate the same equations. Internal to systems/clearway/physics.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "clearway/physics/components.hpp"
#include "clearway/physics/pacejka.hpp"

namespace cw::physics::detail {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kMinRelaxation = 0.002;  // m: floor of σ past the force peak (slope ≤ 0)
inline constexpr double kMaxSlip = 30.0;         // |κ'|, |tan α'| bound; forces are saturated long before

// A control value clamped to [lo, hi]; NaN or infinite reads as 0 and is counted in `rejected`.
inline double clean(double v, double lo, double hi, std::uint32_t& rejected) {
  if (!std::isfinite(v)) {
    ++rejected;
    return 0.0;
  }
  return std::clamp(v, lo, hi);
}

// σ = (∂F/∂slip) / k_carcass at the current slip, from the zero-slip value down to kMinRelaxation.
inline double relaxation_length(const MagicFormula& mf, double slip, double d, double carcass) {
  const double sigma0 = d * mf.B * mf.C / carcass;
  const double sigma = d * magic_formula_slope(mf, std::abs(slip)) / carcass;
  return std::clamp(sigma, std::min(kMinRelaxation, sigma0), std::max(sigma0, kMinRelaxation));
}

// Carcass damping weight: 1 below 1 m/s, 0 above 3 m/s, a half cosine between.
inline double carcass_damping_fade(double speed) {
  return speed < 1 ? 1.0 : speed < 3 ? 0.5 * (1 + std::cos(0.5 * std::numbers::pi * (speed - 1))) : 0.0;
}

// Adds the tyre carcass's damping of the contact patch's sliding velocity (vsx, vy in m/s; damping in
// N·s/m), faded out with speed, then limits the force to the friction circle of radius d (N).
inline void damp_and_limit(TyreForces& f, double speed, double damping, double vsx, double vy, double d) {
  const double fade = carcass_damping_fade(speed);
  f.fx -= fade * damping * vsx;
  f.fy -= fade * damping * vy;
  const double mag = std::sqrt(f.fx * f.fx + f.fy * f.fy);
  if (mag > d) {
    f.fx *= d / mag;
    f.fy *= d / mag;
  }
}

// The ground ray of a wheel starts this far (m) above the top of its suspension travel, inside the body:
// a wheel pushed below the road surface still finds it above, and the car is pushed back up instead of
// falling through the road.
inline constexpr double kRayLift = 1.0;
// The bump stop's travel (m): a rubber stop compresses a few centimetres, and beyond that its force no
// longer grows, so a wheel driven deep into the ground lifts the car out firmly, not violently.
inline constexpr double kBumpStopTravel = 0.05;

// A wheel stands on the ground only while the car's up axis is within 60° of the surface normal; a car
// rolled further lies on its body (physics_system.cpp), and its wheels, seen from inside the body along a
// slanted ray, must not push it off the road.
inline constexpr double kUprightCos = 0.5;

// The bump stop's stored energy (J) at `compression`: ∫ of its force, quadratic over its travel and
// linear beyond it, where the force stops growing.
inline double bump_stop_energy(const SuspensionParams& su, double compression) {
  const double x = compression - su.bump;
  if (x <= 0) return 0.0;
  const double t = std::min(x, kBumpStopTravel);
  return su.bump_stop * (0.5 * t * t + kBumpStopTravel * (x - t));
}

// The suspension's force along the wheel's axis (N) at `compression` (m, positive into the travel) and
// compression `rate` (m/s): the static load, the spring, the damper and the bump stop.
inline double suspension_force(const SuspensionParams& su, double static_load, double compression, double rate) {
  double f = static_load + su.stiffness * compression + su.damping * rate;
  if (compression > su.bump) f += su.bump_stop * std::min(compression - su.bump, kBumpStopTravel);
  return f;
}

// The gearbox step at the start of a (sub-)step of h seconds: the driver's gear or the automatic's choice,
// starting a shift when it changes, and the shift timer counted down by h (defined in car.cpp).
void update_gear(const CarModel& m, CarState& s, const CarControls& in, double h);

}  // namespace cw::physics::detail
