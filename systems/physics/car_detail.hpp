// Pieces of the car model shared by the two integrators (car.cpp: semi-implicit Euler; rk4.cpp: RK4), so
// both integrate the same equations. Internal to systems/physics.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "physics/components.hpp"
#include "physics/pacejka.hpp"

namespace cw::physics::detail {

inline constexpr double kTwoPi = 6.28318530717958647692;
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
  return speed < 1 ? 1.0 : speed < 3 ? 0.5 * (1 + std::cos(1.5707963267948966 * (speed - 1))) : 0.0;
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

// The gearbox step at the start of a (sub-)step of h seconds: the driver's gear or the automatic's choice,
// starting a shift when it changes, and the shift timer counted down by h (defined in car.cpp).
void update_gear(const CarModel& m, CarState& s, const CarControls& in, double h);

}  // namespace cw::physics::detail
