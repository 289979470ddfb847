#include "clearway/road/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "clearway/math/to_int.hpp"
#include "clearway/road/fresnel.hpp"

namespace cw::road {

namespace {

// 5-point Gauss–Legendre nodes and weights on [−1, 1] (A&S Table 25.4): exact for polynomials of degree 9.
constexpr double kGlX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                            0.9061798459386640};
constexpr double kGlW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                            0.2369268850561891};

template <class F>
double gauss5(const F& f, double a, double b) {
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double sum = 0;
  for (int i = 0; i < 5; ++i) sum += kGlW[i] * f(m + h * kGlX[i]);
  return sum * h;
}

// Local polynomial curve (u(p), v(p)) of poly3 / paramPoly3 and its first two derivatives.
struct Local {
  double u, v, du, dv, ddu, ddv;
};

Local local_at(const Geometry& g, double p) {
  const double* c = g.c;
  Local l{};
  if (g.kind == GeometryKind::poly3) {
    l.u = p;
    l.du = 1;
    l.ddu = 0;
    l.v = c[0] + p * (c[1] + p * (c[2] + p * c[3]));
    l.dv = c[1] + p * (2 * c[2] + p * 3 * c[3]);
    l.ddv = 2 * c[2] + 6 * c[3] * p;
  } else {
    l.u = c[0] + p * (c[1] + p * (c[2] + p * c[3]));
    l.du = c[1] + p * (2 * c[2] + p * 3 * c[3]);
    l.ddu = 2 * c[2] + 6 * c[3] * p;
    l.v = c[4] + p * (c[5] + p * (c[6] + p * c[7]));
    l.dv = c[5] + p * (2 * c[6] + p * 3 * c[7]);
    l.ddv = 2 * c[6] + 6 * c[7] * p;
  }
  return l;
}

double speed_at(const Geometry& g, double p) {
  const Local l = local_at(g, p);
  return std::hypot(l.du, l.dv);
}

// Cumulative arc length of the local curve over [0, p_end] in `panels` equal steps of p.
void build_table(Geometry& g, double p_end, int panels) {
  g.p_end = p_end;
  g.table_p.resize(static_cast<std::size_t>(panels) + 1);
  g.table_len.resize(static_cast<std::size_t>(panels) + 1);
  double len = 0;
  g.table_p[0] = 0;
  g.table_len[0] = 0;
  for (int i = 0; i < panels; ++i) {
    const double a = p_end * i / panels, b = p_end * (i + 1) / panels;
    len += gauss5([&](double p) { return speed_at(g, p); }, a, b);
    g.table_p[static_cast<std::size_t>(i) + 1] = b;
    g.table_len[static_cast<std::size_t>(i) + 1] = len;
  }
}

// p whose arc length from 0 is `target` (clamped to the table), by table look-up and Newton steps.
double invert_length(const Geometry& g, double target) {
  const std::vector<double>& len = g.table_len;
  if (len.size() < 2 || !(len.back() > 0)) return 0.0;
  if (target <= 0) return 0.0;
  if (target >= len.back()) return g.p_end;
  const auto it = std::upper_bound(len.begin(), len.end(), target);
  const std::size_t i = static_cast<std::size_t>(it - len.begin()) - 1;
  const double p0 = g.table_p[i], p1 = g.table_p[i + 1];
  const double l0 = len[i], l1 = len[i + 1];
  double p = l1 > l0 ? p0 + (target - l0) / (l1 - l0) * (p1 - p0) : p0;
  for (int iter = 0; iter < 4; ++iter) {
    const double f = l0 + gauss5([&](double q) { return speed_at(g, q); }, p0, p) - target;
    const double sp = speed_at(g, p);
    if (!(sp > 1e-12)) break;
    const double step = f / sp;
    p = std::clamp(p - step, p0, p1);
    if (std::abs(step) < 1e-13 * (1.0 + std::abs(p))) break;
  }
  return p;
}

}  // namespace

const char* to_string(GeometryKind kind) {
  switch (kind) {
    case GeometryKind::line:
      return "line";
    case GeometryKind::arc:
      return "arc";
    case GeometryKind::spiral:
      return "spiral";
    case GeometryKind::poly3:
      return "poly3";
    case GeometryKind::param_poly3:
      return "paramPoly3";
  }
  return "?";
}

namespace {

// Panels for the explicit-heading integral over [0, ds]: at most 0.25 rad of turn and 200 m each. The
// parser bounds a geometry's turn (xodr.cpp, kMaxTurn) and length, so the cap is never reached by a file
// it accepts; it only keeps the count defined for any input.
int spiral_panels(double k0, double c, double ds) {
  const double turn = std::abs(k0) * ds + std::abs(0.5 * c * ds * ds);
  return math::ceil_to_int(std::max(turn / 0.25, ds / 200.0), 1, 100000);
}

// ∫ (cos θ, sin θ) dq over [lo, hi] with θ(q) = hdg + k0·q + c·q²/2, in `panels` 5-point Gauss panels.
void far_integral(double hdg, double k0, double c, double lo, double hi, int panels, double& sx, double& sy) {
  for (int i = 0; i < panels; ++i) {
    const double a = lo + (hi - lo) * i / panels, b = lo + (hi - lo) * (i + 1) / panels;
    sx += gauss5([&](double q) { return std::cos(hdg + k0 * q + 0.5 * c * q * q); }, a, b);
    sy += gauss5([&](double q) { return std::sin(hdg + k0 * q + 0.5 * c * q * q); }, a, b);
  }
}

}  // namespace

RefPoint eval_spiral(double x, double y, double hdg, double k0, double k1, double length, double ds) {
  const double c = length > 0 ? (k1 - k0) / length : 0.0;  // curvature rate (1/m²)
  const double hdg_end = hdg + k0 * ds + 0.5 * c * ds * ds;
  const double k = k0 + c * ds;
  // Nearly constant curvature: the arc of curvature k0 is off by c·ds³/6, below 1e-12 m here.
  if (std::abs(c) * ds * ds * ds < 1e-12) {
    RefPoint p = eval_arc(x, y, hdg, k0, ds);
    p.hdg = hdg_end;
    p.curvature = k;
    return p;
  }
  // θ(σ) = θ* + (c/2)(σ + σ0)² with σ0 = k0/c and θ* = hdg − k0²/(2c). With a = √(π/|c|) and u = (σ + σ0)/a
  // the integrand becomes cos(θ* ± πu²/2), so x = a(cos θ*·ΔC ∓ sin θ*·ΔS), y = a(sin θ*·ΔC ± cos θ*·ΔS).
  const double sigma0 = k0 / c;
  const double a = std::sqrt(std::numbers::pi / std::abs(c));
  const double u0 = sigma0 / a, u1 = (sigma0 + ds) / a;
  if (std::max(std::abs(u0), std::abs(u1)) > 100.0) {
    // Far from the curvature zero the Fresnel differences cancel (error ≈ ε·|σ0|): integrate the explicit
    // heading instead, in panels of at most 0.25 rad of turn.
    double sx = 0, sy = 0;
    far_integral(hdg, k0, c, 0.0, ds, spiral_panels(k0, c, ds), sx, sy);
    return {x + sx, y + sy, hdg_end, k};
  }
  const double theta_star = hdg - k0 * k0 / (2.0 * c);
  const double sign = c > 0 ? 1.0 : -1.0;
  const Fresnel f0 = fresnel(u0), f1 = fresnel(u1);
  const double dc = f1.c - f0.c, dsn = f1.s - f0.s;
  const double ct = std::cos(theta_star), st = std::sin(theta_star);
  return {x + a * (ct * dc - sign * st * dsn), y + a * (st * dc + sign * ct * dsn), hdg_end, k};
}

void Geometry::prepare() {
  prepared = true;
  cos_hdg = std::cos(hdg);
  sin_hdg = std::sin(hdg);
  // As eval_spiral: c = (k1 − k0)/length, σ0 = k0/c, a = √(π/|c|), u0 = σ0/a, θ* = hdg − k0²/(2c).
  sp_c = length > 0 ? (k1 - k0) / length : 0.0;
  spiral_ready = false;
  if (kind == GeometryKind::spiral && sp_c != 0) {
    sp_sigma0 = k0 / sp_c;
    sp_a = std::sqrt(std::numbers::pi / std::abs(sp_c));
    sp_u0 = sp_sigma0 / sp_a;
    const double theta_star = hdg - k0 * k0 / (2.0 * sp_c);
    sp_sign = sp_c > 0 ? 1.0 : -1.0;
    sp_ct = std::cos(theta_star);
    sp_st = std::sin(theta_star);
    const Fresnel f0 = fresnel(sp_u0);
    sp_f0c = f0.c;
    sp_f0s = f0.s;
    spiral_ready = std::isfinite(sp_u0) && std::isfinite(sp_a);
  }
  sp_panel = 0;
  sp_far_x.clear();
  sp_far_y.clear();
  if (spiral_ready && std::max(std::abs(sp_u0), std::abs((sp_sigma0 + length) / sp_a)) > 100.0) {
    const int panels = spiral_panels(k0, sp_c, length);
    sp_panel = length / panels;
    sp_far_x.assign(1, 0.0);
    sp_far_y.assign(1, 0.0);
    for (int i = 0; i < panels; ++i) {
      double sx = sp_far_x.back(), sy = sp_far_y.back();
      far_integral(hdg, k0, sp_c, sp_panel * i, sp_panel * (i + 1), 1, sx, sy);
      sp_far_x.push_back(sx);
      sp_far_y.push_back(sy);
    }
  }
  table_p.clear();
  table_len.clear();
  if (kind != GeometryKind::poly3 && kind != GeometryKind::param_poly3) return;
  const int panels = math::ceil_to_int(length / 4.0, 16, 4096);
  if (kind == GeometryKind::param_poly3) {
    build_table(*this, normalized ? 1.0 : length, panels);
    return;
  }
  // poly3: u runs from 0 to the u whose arc length is `length`; since |r'| ≥ 1 that u is at most `length`.
  build_table(*this, length, panels);
  const double u_end = invert_length(*this, length);
  build_table(*this, u_end, panels);
}

RefPoint Geometry::eval_clamped(double ds) const {
  switch (kind) {
    case GeometryKind::line:
      if (prepared) return {x + ds * cos_hdg, y + ds * sin_hdg, hdg, 0.0};
      return {x + ds * std::cos(hdg), y + ds * std::sin(hdg), hdg, 0.0};
    case GeometryKind::arc:
      return eval_arc(x, y, hdg, k0, ds);
    case GeometryKind::spiral:
      if (spiral_ready) {
        // eval_spiral's Fresnel branch with the constants from prepare(); its other branches as they are.
        const double u1 = (sp_sigma0 + ds) / sp_a;
        if (!(std::abs(sp_c) * ds * ds * ds < 1e-12) && !(std::max(std::abs(sp_u0), std::abs(u1)) > 100.0)) {
          const Fresnel f1 = fresnel(u1);
          const double dc = f1.c - sp_f0c, dsn = f1.s - sp_f0s;
          return {x + sp_a * (sp_ct * dc - sp_sign * sp_st * dsn),
                  y + sp_a * (sp_st * dc + sp_sign * sp_ct * dsn), hdg + k0 * ds + 0.5 * sp_c * ds * ds,
                  k0 + sp_c * ds};
        }
        if (sp_panel > 0 && !(std::abs(sp_c) * ds * ds * ds < 1e-12)) {
          // The explicit-heading branch: the tabulated prefix plus the part of one panel up to ds.
          const int last = static_cast<int>(sp_far_x.size()) - 1;
          const int i = math::floor_to_int(ds / sp_panel, 0, last);
          double sx = sp_far_x[static_cast<std::size_t>(i)], sy = sp_far_y[static_cast<std::size_t>(i)];
          if (i < last) far_integral(hdg, k0, sp_c, sp_panel * i, ds, 1, sx, sy);
          return {x + sx, y + sy, hdg + k0 * ds + 0.5 * sp_c * ds * ds, k0 + sp_c * ds};
        }
      }
      return eval_spiral(x, y, hdg, k0, k1, length, ds);
    case GeometryKind::poly3:
    case GeometryKind::param_poly3: {
      const double total = table_len.empty() ? 0.0 : table_len.back();
      const double target = length > 0 ? ds / length * total : 0.0;
      const double p = invert_length(*this, target);
      const Local l = local_at(*this, p);
      const double ch = std::cos(hdg), sh = std::sin(hdg);
      const double sp2 = l.du * l.du + l.dv * l.dv;
      const double local_hdg = sp2 > 0 ? std::atan2(l.dv, l.du) : 0.0;
      const double curv = sp2 > 0 ? (l.du * l.ddv - l.dv * l.ddu) / (sp2 * std::sqrt(sp2)) : 0.0;
      return {x + ch * l.u - sh * l.v, y + sh * l.u + ch * l.v, hdg + local_hdg, curv};
    }
  }
  return {x, y, hdg, 0.0};
}

}  // namespace cw::road
