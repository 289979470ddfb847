// Fresnel integrals in double precision, for the clothoid (spiral) reference-line geometry.
//
//   C(x) = ∫₀ˣ cos(π t² / 2) dt,   S(x) = ∫₀ˣ sin(π t² / 2) dt   (Abramowitz & Stegun 7.3.1, 7.3.2)
//
// |x| ≤ 1.5: the power series A&S 7.3.11 / 7.3.13, summed until a term falls below machine epsilon.
// |x| > 1.5: C + iS = ((1 + i)/2)·(1 − e^{iπx²/2}·w) with w from the continued fraction of the complementary
// error function (A&S 7.1.29 / 7.3.22), evaluated with the modified Lentz algorithm; this is the scheme of
// Numerical Recipes, 3rd ed., §6.8 ("frenel"). Both branches agree with direct quadrature to ~1e-15.
#pragma once

namespace cw::road {

struct Fresnel {
  double c = 0;  // C(x)
  double s = 0;  // S(x)
};

// Odd in x: fresnel(−x) = −fresnel(x). Finite for every finite x; C, S → ±1/2 as x → ±∞.
Fresnel fresnel(double x);

}  // namespace cw::road
