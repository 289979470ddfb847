#include "clearway/physics/pacejka.hpp"

#include <cmath>
#include <numbers>

namespace cw::physics {

double magic_formula(const MagicFormula& mf, double x) {
  const double bx = mf.B * x;
  return std::sin(mf.C * std::atan(bx - mf.E * (bx - std::atan(bx))));
}

double magic_formula_slope(const MagicFormula& mf, double x) {
  const double bx = mf.B * x;
  const double phi = bx - mf.E * (bx - std::atan(bx));
  const double dphi = mf.B - mf.E * (mf.B - mf.B / (1.0 + bx * bx));
  return mf.C * std::cos(mf.C * std::atan(phi)) / (1.0 + phi * phi) * dphi;
}

double magic_formula_peak(const MagicFormula& mf) {
  // Peak where phi(x) = tan(π / 2C); phi is increasing for E < 1, so Newton from the E = 0 answer converges.
  const double target = std::tan(0.5 * std::numbers::pi / mf.C);
  double x = target / mf.B;
  for (int i = 0; i < 30; ++i) {
    const double bx = mf.B * x;
    const double phi = bx - mf.E * (bx - std::atan(bx));
    const double dphi = mf.B - mf.E * (mf.B - mf.B / (1.0 + bx * bx));
    const double step = (phi - target) / dphi;
    x -= step;
    if (std::abs(step) < 1e-14 * x) break;
  }
  return x;
}

TyreForces combined_slip(const MagicFormula& lon, const MagicFormula& lat, double kappa, double tan_alpha,
                         double dx, double dy, double kx_peak, double ay_peak) {
  const double sx = kappa / kx_peak, sy = tan_alpha / ay_peak;
  const double s = std::sqrt(sx * sx + sy * sy);
  TyreForces f;
  if (s < 1e-12) {  // the linear limit: slip stiffness times slip
    f.fx = dx * lon.B * lon.C * kappa;
    f.fy = dy * lat.B * lat.C * tan_alpha;
    return f;
  }
  f.fx = dx * (sx / s) * magic_formula(lon, s * kx_peak);
  f.fy = dy * (sy / s) * magic_formula(lat, s * ay_peak);
  return f;
}

}  // namespace cw::physics
