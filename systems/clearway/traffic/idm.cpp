#include "clearway/traffic/idm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::traffic {

namespace {

// (v/v0)^δ, with the common δ = 4 as two multiplications.
double free_power(double ratio, double delta) {
  if (delta == 4.0) {
    const double r2 = ratio * ratio;
    return r2 * r2;
  }
  return std::pow(ratio, delta);
}

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

bool validate(const IdmParams& p, std::string& error) {
  const char* bad = nullptr;
  if (!positive(p.v0))
    bad = "v0";
  else if (!positive(p.T))
    bad = "T";
  else if (!(std::isfinite(p.s0) && p.s0 >= 0.0))
    bad = "s0";
  else if (!positive(p.a))
    bad = "a";
  else if (!positive(p.b))
    bad = "b";
  else if (!positive(p.delta))
    bad = "delta";
  if (!bad) return true;
  error = "IDM parameter ";
  error.append(bad).append(" must be finite and positive");
  return false;
}

double idm_acceleration(const IdmParams& p, double v0, double v, double gap, double dv) {
  const double free_term = 1.0 - free_power(std::max(v, 0.0) / v0, p.delta);
  if (!(gap < std::numeric_limits<double>::infinity())) return std::max(p.a * free_term, -kIdmMaxBraking);
  if (gap <= 1e-3) return -kIdmMaxBraking;
  const double s_star = p.s0 + std::max(0.0, v * p.T + v * dv / (2.0 * std::sqrt(p.a * p.b)));
  const double q = s_star / gap;
  return std::max(p.a * (free_term - q * q), -kIdmMaxBraking);
}

double idm_equilibrium_gap(const IdmParams& p, double v0, double v) {
  const double d = 1.0 - free_power(std::max(v, 0.0) / v0, p.delta);
  if (d <= 0.0) return std::numeric_limits<double>::infinity();
  return (p.s0 + std::max(v, 0.0) * p.T) / std::sqrt(d);
}

double idm_equilibrium_speed(const IdmParams& p, double v0, double gap) {
  if (!(gap > p.s0)) return 0.0;
  // s_e is increasing in v on [0, v0): bisection to double precision.
  double lo = 0.0, hi = v0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (idm_equilibrium_gap(p, v0, mid) < gap ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace cw::traffic
