// Reference-line geometries of an OpenDRIVE road (ASAM OpenDRIVE 1.6 §7.3–7.7), in the road's inertial
// frame: x east, y north (m), heading counter-clockwise from +x (rad).
//
// Every geometry is evaluated by its arc length ds ∈ [0, length] from its start, so the road coordinate s
// is the true arc length of the reference line (§7.2):
//   line, arc: closed form;
//   spiral: a clothoid, curvature linear in s, through Fresnel integrals (road/fresnel.hpp);
//   poly3 (§7.6) and paramPoly3 (§7.7): the polynomial parameter p is found from ds by inverting the curve's
//     arc length, tabulated once at load time with 5-point Gauss–Legendre panels and refined per query by
//     Newton steps. paramPoly3 with pRange="normalized" has p ∈ [0, 1], with "arcLength" p ∈ [0, length];
//     the file's `length` is taken as the arc length of that p range, and s maps proportionally onto the
//     curve's computed arc length, so both ends stay exactly where the file puts them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace cw::road {

enum class GeometryKind : std::uint8_t { line, arc, spiral, poly3, param_poly3 };
const char* to_string(GeometryKind kind);

// A point of the reference line with its tangent direction and signed curvature (1/m, positive left).
struct RefPoint {
  double x = 0, y = 0;  // m
  double hdg = 0;       // rad
  double curvature = 0;
};

struct Geometry {
  GeometryKind kind = GeometryKind::line;
  double s = 0;  // start on the road (m)
  double x = 0, y = 0, hdg = 0;
  double length = 0;  // m, ≥ 0
  // arc: k0 = curvature. spiral: k0 = curvStart, k1 = curvEnd.
  double k0 = 0, k1 = 0;
  // poly3: v(u) = c[0] + c[1]u + c[2]u² + c[3]u³ (c[4..7] unused).
  // paramPoly3: u(p) = c[0..3], v(p) = c[4..7].
  double c[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  bool normalized = true;  // paramPoly3 pRange

  // Filled by prepare() for poly3 and paramPoly3: p at the panel boundaries and the cumulative arc length.
  double p_end = 0;
  std::vector<double> table_p, table_len;
  // Filled by prepare(), what eval() needs that does not depend on ds: the start direction, and for a
  // spiral with a nonzero curvature rate eval_spiral's constants (c, σ0, a, u0, the sign of c, cos and
  // sin of θ* and the start Fresnel integrals), so eval() gives eval_spiral's result bit for bit wherever
  // the Fresnel form is used.
  // A Geometry that was never prepared computes them on every call.
  bool prepared = false;
  double cos_hdg = 1, sin_hdg = 0;
  bool spiral_ready = false;
  double sp_c = 0, sp_sigma0 = 0, sp_a = 0, sp_u0 = 0, sp_sign = 1, sp_ct = 1, sp_st = 0, sp_f0c = 0,
         sp_f0s = 0;
  // A spiral whose Fresnel arguments exceed the cancellation limit somewhere (eval_spiral's explicit
  // heading branch): the position integrals at the ends of equal panels of sp_panel m, each turning at
  // most 0.25 rad, so eval() integrates one partial panel instead of the whole prefix.
  double sp_panel = 0;
  std::vector<double> sp_far_x, sp_far_y;

  // Must be called once after the fields above are set (the parser and the generator do).
  void prepare();
  // The reference point `ds` metres after the start; ds is clamped to [0, length]. Lines and arcs, the
  // common case, inline; the other kinds in eval_clamped().
  RefPoint eval(double ds) const;
  // eval() of a ds already in [0, length].
  RefPoint eval_clamped(double ds) const;
};

// Chord form of the arc, stable as k → 0: the chord of length 2 sin(kΔs/2)/k points along hdg + kΔs/2.
inline RefPoint eval_arc(double x, double y, double hdg, double k, double ds) {
  const double half = 0.5 * k * ds;
  const double chord = std::abs(half) < 1e-8 ? ds * (1.0 - half * half / 6.0) : 2.0 * std::sin(half) / k;
  return {x + chord * std::cos(hdg + half), y + chord * std::sin(hdg + half), hdg + k * ds, k};
}

inline RefPoint Geometry::eval(double ds) const {
  ds = std::clamp(ds, 0.0, length);
  if (kind == GeometryKind::arc) return eval_arc(x, y, hdg, k0, ds);
  if (kind == GeometryKind::line && prepared) return {x + ds * cos_hdg, y + ds * sin_hdg, hdg, 0.0};
  return eval_clamped(ds);
}

// The clothoid of curvature k0 + (k1 − k0)·ds/L from (x, y, hdg): exposed for tests.
RefPoint eval_spiral(double x, double y, double hdg, double k0, double k1, double length, double ds);

}  // namespace cw::road
