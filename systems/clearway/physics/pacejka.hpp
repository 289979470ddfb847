// Pacejka's magic formula (Pacejka 2006, "Tyre and Vehicle Dynamics", §4.3.2) for one tyre, and the
// combined-slip force by normalised slips on a friction ellipse.
//
//   F0(x) = D sin(C atan(B x − E (B x − atan(B x)))),   D = μ Fz
//
// x is the longitudinal slip ratio κ (dimensionless) or the lateral slip tan α (α the slip angle, rad).
// The slope at zero is the slip stiffness B C D (N per unit slip): the cornering stiffness C_α laterally.
// D is proportional to Fz and B, C, E do not depend on load, so load transfer between the two tyres of an
// axle leaves the axle's cornering stiffness unchanged (what the linear bicycle model assumes).
//
// Combined slip: with s_x = κ/κ_peak and s_y = tan α/α_peak (each normalised by the slip of its own force
// peak) and s = |(s_x, s_y)|, the forces are F_x = (s_x/s) F0_x(s κ_peak), F_y = (s_y/s) F0_y(s α_peak). Pure
// slip gives the magic formula exactly; combined slip stays inside the ellipse (D_x, D_y) and both
// components peak at the same total slip (the "similarity" idea of Pacejka 2006, §4.3.2, simplified).
#pragma once

namespace cw::physics {

struct MagicFormula {
  double B = 12.0;  // stiffness factor (per unit slip)
  double C = 1.55;  // shape factor
  double E = 0.04;  // curvature factor (< 1)
};

// F0(x) / D: the normalised force, in [−1, 1].
double magic_formula(const MagicFormula& mf, double x);
// d(F0/D)/dx at x.
double magic_formula_slope(const MagicFormula& mf, double x);
// The slip x > 0 of the force peak, where C atan(B x − E(B x − atan B x)) = π/2 (Newton's method).
double magic_formula_peak(const MagicFormula& mf);

struct TyreForces {
  double fx = 0;  // N, along the wheel heading (positive drives)
  double fy = 0;  // N, to the wheel's left
};

// Combined-slip force for slip ratio `kappa`, lateral slip `tan_alpha` (positive pushes the tyre left),
// peak forces dx = μ_x Fz and dy = μ_y Fz (N), with the peaks' slips kx_peak, ay_peak.
TyreForces combined_slip(const MagicFormula& lon, const MagicFormula& lat, double kappa, double tan_alpha,
                         double dx, double dy, double kx_peak, double ay_peak);

}  // namespace cw::physics
