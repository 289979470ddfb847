#include "clearway/traffic/idm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::traffic {

namespace {

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

Status validate(const IdmParams& p) {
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
  if (!bad) return Status::ok();
  return {Errc::bad_value, std::string("IDM parameter ").append(bad).append(" must be finite and positive")};
}

double idm_equilibrium_gap(const IdmParams& p, double v0, double v) {
  const double d = 1.0 - detail::free_power(std::max(v, 0.0) / v0, p.delta);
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
