#include "clearway/road/generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "clearway/road/geometry.hpp"
#include "clearway/road/network.hpp"

namespace cw::road {

namespace {

constexpr double kPi = std::numbers::pi;

struct GenLane {
  int id = 0;
  const char* type = "driving";
  double width = 0;
  int pred = 0, succ = 0;  // 0: no link element
};

struct GenLink {
  const char* type = nullptr;  // "road", "junction" or null
  int id = 0;
  const char* contact = nullptr;  // for roads
};

struct GenRoad {
  int id = 0;
  int junction = -1;
  std::vector<Geometry> geometry;
  std::vector<Cubic> elevation, superelevation;
  std::vector<GenLane> left, right;  // outwards
  GenLink pred, succ;
  double length() const {
    double l = 0;
    for (const Geometry& g : geometry) l += g.length;
    return l;
  }
};

struct GenConnection {
  int id = 0, incoming = 0, connecting = 0;
  const char* contact = "start";
  int from = 0, to = 0;
};

struct GenJunction {
  int id = 0;
  std::vector<GenConnection> connections;
};

// Appends geometries end to end: each starts where the previous one ends, as the library evaluates it.
class Plan {
 public:
  Plan(double x, double y, double hdg) : x_(x), y_(y), hdg_(hdg) {}
  void line(double length) { push(GeometryKind::line, 0, 0, length); }
  void arc(double k, double length) { push(GeometryKind::arc, k, k, length); }
  void spiral(double k0, double k1, double length) { push(GeometryKind::spiral, k0, k1, length); }
  // A bend of `angle` rad (sign: +1 left, −1 right) at radius R with clothoid transitions of length ls.
  void bend(int sign, double radius, double angle, double ls) {
    const double k = sign / radius;
    const double arc_angle = angle - ls / radius;  // each spiral turns ls/(2R)
    spiral(0, k, ls);
    if (arc_angle > 0) arc(k, arc_angle * radius);
    spiral(k, 0, ls);
  }
  double s() const { return s_; }
  double hdg() const { return hdg_; }
  std::vector<Geometry> geometry;

 private:
  void push(GeometryKind kind, double k0, double k1, double length) {
    Geometry g;
    g.kind = kind;
    g.s = s_;
    g.x = x_;
    g.y = y_;
    g.hdg = hdg_;
    g.length = length;
    g.k0 = k0;
    g.k1 = k1;
    g.prepare();
    const RefPoint e = g.eval(length);
    x_ = e.x;
    y_ = e.y;
    hdg_ = e.hdg;
    s_ += length;
    geometry.push_back(g);
  }
  double x_, y_, hdg_, s_ = 0;
};

// The cubic Hermite segment from (s0, h0, slope m0) to (s1, h1, slope m1) as an OpenDRIVE record.
Cubic hermite(double s0, double h0, double m0, double s1, double h1, double m1) {
  const double l = s1 - s0, dh = h1 - h0;
  return {s0, h0, m0, (3 * dh / l - 2 * m0 - m1) / l, (m0 + m1 - 2 * dh / l) / (l * l)};
}

// Superelevation that banks into curves (§8.4.1: positive falls to the right, so left curves get negative
// values), up to 0.07 rad, linear over each spiral, constant on arcs, zero on straights.
double bank(double k) {
  return -std::clamp(1.5 * k, -0.07, 0.07);
}
std::vector<Cubic> banking(const std::vector<Geometry>& geometry) {
  std::vector<Cubic> out;
  for (const Geometry& g : geometry) {
    const double k0 = g.kind == GeometryKind::line ? 0.0 : g.k0;
    const double k1 = g.kind == GeometryKind::spiral ? g.k1 : k0;
    const double b = g.length > 0 ? (bank(k1) - bank(k0)) / g.length : 0.0;
    out.push_back({g.s, bank(k0), b, 0, 0});
  }
  return out;
}

// A portable uniform number in [lo, hi) from the engine (no distribution objects, whose output differs
// between standard libraries).
double uniform(std::mt19937& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 8) / static_cast<double>(1u << 24);
  return lo + (hi - lo) * u;
}

void put(std::string& out, const char* fmt_text, ...) __attribute__((format(printf, 2, 3)));
void put(std::string& out, const char* fmt_text, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt_text);
  std::vsnprintf(buf, sizeof buf, fmt_text, ap);
  va_end(ap);
  out.append(buf);
}

void write_cubic(std::string& out, const char* element, const char* s_name, const Cubic& c) {
  put(out, "      <%s %s=\"%.17g\" a=\"%.17g\" b=\"%.17g\" c=\"%.17g\" d=\"%.17g\"/>\n", element, s_name,
      c.s0, c.a, c.b, c.c, c.d);
}

void write_lane(std::string& out, const GenLane& l) {
  put(out, "          <lane id=\"%d\" type=\"%s\" level=\"false\">\n", l.id, l.type);
  if (l.pred || l.succ) {
    out.append("            <link>");
    if (l.pred) put(out, "<predecessor id=\"%d\"/>", l.pred);
    if (l.succ) put(out, "<successor id=\"%d\"/>", l.succ);
    out.append("</link>\n");
  }
  if (l.id != 0)
    put(out, "            <width sOffset=\"0\" a=\"%.17g\" b=\"0\" c=\"0\" d=\"0\"/>\n", l.width);
  out.append("          </lane>\n");
}

void write_link(std::string& out, const char* element, const GenLink& l) {
  if (!l.type) return;
  if (l.contact) {
    put(out, "      <%s elementType=\"%s\" elementId=\"%d\" contactPoint=\"%s\"/>\n", element, l.type, l.id,
        l.contact);
  } else {
    put(out, "      <%s elementType=\"%s\" elementId=\"%d\"/>\n", element, l.type, l.id);
  }
}

std::string write_xodr(const char* name, const std::vector<GenRoad>& roads,
                       const std::vector<GenJunction>& junctions) {
  std::string out;
  out.append("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  put(out,
      "<!-- Generated by clearway-xodrgen (systems/clearway/road/tools/xodr_gen.cpp): the %s scene's road network. Do "
      "not "
      "edit; regenerate with the tool. -->\n",
      name);
  out.append("<OpenDRIVE>\n");
  put(out, "  <header revMajor=\"1\" revMinor=\"6\" name=\"%s\" version=\"1\" vendor=\"Clearway\"/>\n", name);
  for (const GenRoad& r : roads) {
    put(out, "  <road name=\"\" length=\"%.17g\" id=\"%d\" junction=\"%d\">\n", r.length(), r.id, r.junction);
    out.append("    <link>\n");
    write_link(out, "predecessor", r.pred);
    write_link(out, "successor", r.succ);
    out.append("    </link>\n    <planView>\n");
    for (const Geometry& g : r.geometry) {
      put(out, "      <geometry s=\"%.17g\" x=\"%.17g\" y=\"%.17g\" hdg=\"%.17g\" length=\"%.17g\">", g.s,
          g.x, g.y, g.hdg, g.length);
      switch (g.kind) {
        case GeometryKind::line:
          out.append("<line/>");
          break;
        case GeometryKind::arc:
          put(out, "<arc curvature=\"%.17g\"/>", g.k0);
          break;
        default:
          put(out, "<spiral curvStart=\"%.17g\" curvEnd=\"%.17g\"/>", g.k0, g.k1);
          break;
      }
      out.append("</geometry>\n");
    }
    out.append("    </planView>\n    <elevationProfile>\n");
    for (const Cubic& c : r.elevation) write_cubic(out, "elevation", "s", c);
    out.append("    </elevationProfile>\n    <lateralProfile>\n");
    for (const Cubic& c : r.superelevation) write_cubic(out, "superelevation", "s", c);
    out.append("    </lateralProfile>\n    <lanes>\n      <laneSection s=\"0\">\n");
    if (!r.left.empty()) {
      out.append("        <left>\n");
      for (auto it = r.left.rbegin(); it != r.left.rend(); ++it) write_lane(out, *it);
      out.append("        </left>\n");
    }
    out.append("        <center>\n");
    write_lane(out, GenLane{0, "none", 0, 0, 0});
    out.append("        </center>\n");
    if (!r.right.empty()) {
      out.append("        <right>\n");
      for (const GenLane& l : r.right) write_lane(out, l);
      out.append("        </right>\n");
    }
    out.append("      </laneSection>\n    </lanes>\n  </road>\n");
  }
  for (const GenJunction& j : junctions) {
    put(out, "  <junction name=\"\" id=\"%d\">\n", j.id);
    for (const GenConnection& c : j.connections) {
      put(out, "    <connection id=\"%d\" incomingRoad=\"%d\" connectingRoad=\"%d\" contactPoint=\"%s\">\n",
          c.id, c.incoming, c.connecting, c.contact);
      put(out, "      <laneLink from=\"%d\" to=\"%d\"/>\n", c.from, c.to);
      out.append("    </connection>\n");
    }
    out.append("  </junction>\n");
  }
  out.append("</OpenDRIVE>\n");
  return out;
}

// Lanes ±1 … ±n of `type` and width w, linked to the same id on both ends when `linked`.
void add_lanes(GenRoad& r, int first, int count, const char* type, double w, bool linked) {
  for (int k = 0; k < count; ++k) {
    const int id = first + k;
    r.left.push_back({id, type, w, linked ? id : 0, linked ? id : 0});
    r.right.push_back({-id, type, w, linked ? -id : 0, linked ? -id : 0});
  }
}

}  // namespace

std::string make_highway_xodr(const HighwayOptions& o) {
  const int lanes = std::clamp(o.lanes_per_direction, 1, 8);
  const int segments = std::max(1, o.segments);
  const double seg = o.length / segments;
  std::vector<GenRoad> roads;
  for (int i = 0; i < segments; ++i) {
    GenRoad r;
    r.id = i + 1;
    Plan p(i * seg, 0.0, 0.0);
    p.line(seg);
    r.geometry = p.geometry;
    r.elevation = {{0, 0, 0, 0, 0}};
    r.superelevation = {{0, 0, 0, 0, 0}};
    add_lanes(r, 1, lanes, "driving", o.lane_width, true);
    add_lanes(r, lanes + 1, 1, "shoulder", o.shoulder_width, true);
    if (i > 0) r.pred = {"road", i, "end"};
    if (i + 1 < segments) r.succ = {"road", i + 2, "start"};
    roads.push_back(std::move(r));
  }
  return write_xodr("highway", roads, {});
}

std::string make_hills_xodr(const HillsOptions& o) {
  std::mt19937 rng(o.seed);
  Plan p(0, 0, 0);
  // Winding part: straights and bends of 150–400 m radius, turning so the heading stays near 0.
  auto winding = [&](double until) {
    while (p.s() < until) {
      p.line(uniform(rng, 60, 220));
      const int sign = p.hdg() > 0.05 ? -1 : (p.hdg() < -0.05 ? 1 : (rng() % 2 ? 1 : -1));
      p.bend(sign, uniform(rng, 150, 400), uniform(rng, 0.3, 0.7), uniform(rng, 40, 80));
    }
  };
  const double a_end = 0.38 * o.min_length;
  winding(a_end);
  // Bring the heading back to 0 so the switchbacks run along ±x.
  if (std::abs(p.hdg()) > 1e-9) {
    const double ang = std::abs(p.hdg());
    const double r = 300.0, ls = std::min(40.0, 0.9 * ang * r);
    p.bend(p.hdg() > 0 ? -1 : 1, r, ang, ls);
  }
  const double b_start = p.s();
  // Switchbacks: six hairpins (R = 18 m, 25 m clothoids, 180°) alternating left and right, with legs of
  // straights and gentle S-bends between them.
  for (int h = 0; h < 6; ++h) {
    p.line(120);
    p.bend(1, 300, 0.1, 20);
    p.line(60);
    p.bend(-1, 300, 0.1, 20);
    p.line(120);
    p.bend(h % 2 == 0 ? 1 : -1, 18.0, kPi, 25.0);
  }
  p.line(150);
  const double b_end = p.s();
  winding(o.min_length + 150);
  p.line(100);

  GenRoad r;
  r.id = 1;
  r.geometry = p.geometry;
  r.superelevation = banking(r.geometry);
  // Elevation: crests and sags with zero slope at knots ~300 m apart (grades up to ~6 %) on the winding
  // parts; a steady 5 % climb over the switchbacks.
  const double total = p.s();
  std::vector<double> ks, hs, ms;
  double h = 0;
  auto knot = [&](double s, double height, double slope) {
    ks.push_back(s);
    hs.push_back(height);
    ms.push_back(slope);
  };
  knot(0, 0, 0);
  for (double s = 300; s < b_start - 150; s += 300) {
    h += uniform(rng, -12, 12);
    knot(s, h, 0);
  }
  knot(b_start, h, 0);
  const double climb = 0.05;
  knot(b_start + 100, h + climb * 50, climb);
  h += climb * (b_end - b_start - 150);
  knot(b_end - 50, h, climb);
  h += climb * 25;
  knot(b_end, h, 0);
  for (double s = b_end + 300; s < total - 150; s += 300) {
    h += uniform(rng, -12, 12);
    knot(s, h, 0);
  }
  knot(total, h, 0);
  for (std::size_t i = 0; i + 1 < ks.size(); ++i)
    r.elevation.push_back(hermite(ks[i], hs[i], ms[i], ks[i + 1], hs[i + 1], ms[i + 1]));
  add_lanes(r, 1, 1, "driving", o.lane_width, false);
  add_lanes(r, 2, 1, "shoulder", o.shoulder_width, false);
  return write_xodr("hills", {r}, {});
}

std::string make_town_xodr(const TownOptions& o) {
  const int nx = std::max(2, o.nx), ny = std::max(2, o.ny);
  const double b = o.block, d = o.junction_half;
  std::vector<GenRoad> roads;
  auto junction_id = [&](int i, int j) { return 1000 + j * nx + i; };
  auto h_id = [&](int i, int j) { return 1 + j * (nx - 1) + i; };                  // (i, j) → (i+1, j)
  auto v_id = [&](int i, int j) { return 1 + (nx - 1) * ny + i * (ny - 1) + j; };  // (i, j) → (i, j+1)
  auto street = [&](int id, double x, double y, double hdg, int from_j, int to_j) {
    GenRoad r;
    r.id = id;
    Plan p(x, y, hdg);
    p.line(b - 2 * d);
    r.geometry = p.geometry;
    r.elevation = {{0, 0, 0, 0, 0}};
    r.superelevation = {{0, 0, 0, 0, 0}};
    add_lanes(r, 1, 1, "driving", o.lane_width, false);
    add_lanes(r, 2, 1, "sidewalk", o.sidewalk_width, false);
    r.pred = {"junction", from_j, nullptr};
    r.succ = {"junction", to_j, nullptr};
    roads.push_back(std::move(r));
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i)
      street(h_id(i, j), i * b + d, j * b, 0.0, junction_id(i, j), junction_id(i + 1, j));
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j + 1 < ny; ++j)
      street(v_id(i, j), i * b, j * b + d, 0.5 * kPi, junction_id(i, j), junction_id(i, j + 1));
  }
  struct Arm {
    int road;
    double dx, dy;     // unit direction from the intersection centre
    bool starts_here;  // the street's start touches this junction
  };
  std::vector<GenJunction> junctions;
  int next_id = 10000;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      std::vector<Arm> arms;
      if (i + 1 < nx) arms.push_back({h_id(i, j), 1, 0, true});
      if (i > 0) arms.push_back({h_id(i - 1, j), -1, 0, false});
      if (j + 1 < ny) arms.push_back({v_id(i, j), 0, 1, true});
      if (j > 0) arms.push_back({v_id(i, j - 1), 0, -1, false});
      GenJunction jn;
      jn.id = junction_id(i, j);
      const double cx = i * b, cy = j * b;
      for (const Arm& in : arms) {
        for (const Arm& out : arms) {
          if (&in == &out) continue;
          GenRoad c;
          c.id = next_id++;
          c.junction = jn.id;
          const double hdg = std::atan2(-in.dy, -in.dx);
          Plan p(cx + d * in.dx, cy + d * in.dy, hdg);
          const double turn = std::remainder(std::atan2(out.dy, out.dx) - hdg, 2 * kPi);
          if (std::abs(turn) < 1e-6) {
            p.line(2 * d);
          } else {
            p.arc((turn > 0 ? 1.0 : -1.0) / d, 0.5 * kPi * d);  // quarter circle of radius d
          }
          c.geometry = p.geometry;
          c.elevation = {{0, 0, 0, 0, 0}};
          c.superelevation = {{0, 0, 0, 0, 0}};
          const int in_lane = in.starts_here ? 1 : -1, out_lane = out.starts_here ? -1 : 1;
          c.right.push_back({-1, "driving", o.lane_width, in_lane, out_lane});
          c.pred = {"road", in.road, in.starts_here ? "start" : "end"};
          c.succ = {"road", out.road, out.starts_here ? "start" : "end"};
          jn.connections.push_back(
              {static_cast<int>(jn.connections.size()), in.road, c.id, "start", in_lane, -1});
          roads.push_back(std::move(c));
        }
      }
      junctions.push_back(std::move(jn));
    }
  }
  return write_xodr("town", roads, junctions);
}

}  // namespace cw::road
