// The Intelligent Driver Model: the longitudinal control of every AI car.
//
// Treiber, Hennecke & Helbing, "Congested traffic states in empirical observations and microscopic
// simulations", Phys. Rev. E 62 (2000) 1805. A follower at speed v (m/s), with a bumper-to-bumper gap s (m)
// to its leader and an approach rate Δv = v − v_leader (m/s), accelerates at
//   a_IDM = a·[1 − (v/v0)^δ − (s*/s)²],   s* = s0 + max(0, v·T + v·Δv / (2·√(a·b)))
// with desired speed v0 (m/s), time headway T (s), jam distance s0 (m), maximum acceleration a (m/s²),
// comfortable deceleration b (m/s²) and acceleration exponent δ. Without a leader the interaction term
// (s*/s)² is 0. In equilibrium (a = 0, Δv = 0) the gap at speed v is
//   s_e(v) = (s0 + v·T) / √(1 − (v/v0)^δ)                      (DESIGN.md §9)
// e.g. v0 = 120 km/h, T = 1.8 s, s0 = 2 m, δ = 4, v = 25 m/s give s_e = 56.85 m.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "clearway/platform/status.hpp"

namespace cw::traffic {

struct IdmParams {
  double v0 = 120.0 / 3.6;  // desired speed (m/s); a car's own v0 also follows the speed limit
  double T = 1.5;           // time headway (s)
  double s0 = 2.0;          // jam distance (m)
  double a = 1.0;           // maximum acceleration (m/s²)
  double b = 2.0;           // comfortable deceleration (m/s²)
  double delta = 4.0;       // acceleration exponent
};

// Errc::bad_value, with a message naming the bad field, unless every value is finite and positive (v0, T,
// a, b, δ > 0, s0 ≥ 0).
Status validate(const IdmParams& p);

// Deepest deceleration the model is allowed to ask for (m/s²): a numerical floor for gap → 0, far beyond
// what a consistent IDM platoon ever needs.
inline constexpr double kIdmMaxBraking = 30.0;

namespace detail {
// (v/v0)^δ, with the common δ = 4 as two multiplications.
inline double free_power(double ratio, double delta) {
  if (delta == 4.0) {
    const double r2 = ratio * ratio;
    return r2 * r2;
  }
  return std::pow(ratio, delta);
}
}  // namespace detail

// a_IDM (m/s²) for a follower at speed v with desired speed v0 (the model's own p.v0 is not used, so that
// speed limits and driver variation need no copy of the parameters). gap (m) may be +∞ for a free road;
// gap ≤ 0 gives the strongest braking, floored at −kIdmMaxBraking. Inline: the traffic step calls it
// once per car and lane.
inline double idm_acceleration(const IdmParams& p, double v0, double v, double gap, double dv,
                               double two_sqrt_ab) {
  const double free_term = 1.0 - detail::free_power(std::max(v, 0.0) / v0, p.delta);
  if (!(gap < std::numeric_limits<double>::infinity())) return std::max(p.a * free_term, -kIdmMaxBraking);
  if (gap <= 1e-3) return -kIdmMaxBraking;
  const double s_star = p.s0 + std::max(0.0, v * p.T + v * dv / two_sqrt_ab);
  const double q = s_star / gap;
  return std::max(p.a * (free_term - q * q), -kIdmMaxBraking);
}
// s*'s constant 2·√(a·b) (m/s², Treiber et al. 2000), for the overload above: a caller that evaluates
// many cars with one set of parameters works it out once, with the same bits.
inline double idm_root(const IdmParams& p) {
  return 2.0 * std::sqrt(p.a * p.b);
}
// The same, with s*'s constant taken from p.
inline double idm_acceleration(const IdmParams& p, double v0, double v, double gap, double dv) {
  return idm_acceleration(p, v0, v, gap, dv, idm_root(p));
}

// s_e(v) (m) for 0 ≤ v < v0: the gap at which a_IDM = 0 with Δv = 0. +∞ for v ≥ v0.
double idm_equilibrium_gap(const IdmParams& p, double v0, double v);
// The inverse: the steady speed (m/s) at a given gap (m) in a homogeneous platoon, 0 for gap ≤ s0.
double idm_equilibrium_speed(const IdmParams& p, double v0, double gap);

// The ballistic position update of Treiber & Kesting (Traffic Flow Dynamics, 2013, §10.2): constant
// acceleration over dt, and a car that would reverse stops where its speed reaches 0.
// Advances x (m) and v (m/s) by dt (s) at acceleration acc (m/s²).
inline void ballistic_step(double& x, double& v, double acc, double dt) {
  const double v1 = v + acc * dt;
  if (v1 < 0.0) {
    x += acc < 0.0 ? -0.5 * v * v / acc : 0.0;
    v = 0.0;
  } else {
    x += (v + 0.5 * acc * dt) * dt;
    v = v1;
  }
}

}  // namespace cw::traffic
