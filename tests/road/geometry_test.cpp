// Accuracy of the reference-line geometry, each against a named, independent reference.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "clearway/road/fresnel.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"
#include "road/xodr_text.hpp"

using namespace cw::road;
namespace fs = std::filesystem;

namespace {

const std::string kXodrDir = std::string(CW_SHARED_DATA) + "/xodr";

// Reference quadrature, independent of the library: composite Simpson's rule with n (even) intervals,
// error O(h⁴) (A&S 25.4.6).
template <class F>
double simpson(const F& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

RoadNetwork load_text(const std::string& text) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, "inline.xodr", net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

}  // namespace

// Reference: C(x) = ∫₀ˣ cos(πt²/2) dt by Simpson's rule with 20000 intervals per unit of x (error < 1e-13),
// and the limits C, S → 1/2 (A&S 7.3.20).
TEST(Fresnel, matches_simpson_quadrature_of_the_defining_integrals) {
  for (double x = -6.0; x <= 6.0; x += 0.173) {
    const int n = 2 * static_cast<int>(std::ceil(std::abs(x) * 10000.0)) + 2;
    const double c = simpson([](double t) { return std::cos(0.5 * std::numbers::pi * t * t); }, 0.0, x, n);
    const double s = simpson([](double t) { return std::sin(0.5 * std::numbers::pi * t * t); }, 0.0, x, n);
    const Fresnel f = fresnel(x);
    EXPECT_NEAR(f.c, c, 1e-11) << "x=" << x;
    EXPECT_NEAR(f.s, s, 1e-11) << "x=" << x;
  }
  const Fresnel big = fresnel(1e4);
  EXPECT_NEAR(big.c, 0.5, 1e-4);
  EXPECT_NEAR(big.s, 0.5, 1e-4);
  // Published values (A&S Table 7.7): C(1) = 0.7798934004, S(1) = 0.4382591474.
  EXPECT_NEAR(fresnel(1.0).c, 0.7798934004, 1e-10);
  EXPECT_NEAR(fresnel(1.0).s, 0.4382591474, 1e-10);
  // Both branches meet at x = 1.5 without a jump.
  EXPECT_NEAR(fresnel(1.5).c, fresnel(1.5 + 1e-12).c, 1e-11);
  EXPECT_NEAR(fresnel(1.5).s, fresnel(1.5 + 1e-12).s, 1e-11);
}

// Reference: the circle of radius 100 m through the arc's start, centred 100 m to the left of it.
TEST(Geometry, arc_r100_points_lie_100m_from_the_centre) {
  const std::string path = kXodrDir + "/curve_r100.xodr";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent (../shared/data is not beside the repository)";
  RoadNetwork net;
  const cw::Status st = load_xodr(path, net);
  ASSERT_TRUE(st) << st.message();
  const Road& r = net.roads.at(0);
  const Geometry* arc = nullptr;
  for (const Geometry& g : r.geometry) {
    if (g.kind == GeometryKind::arc) arc = &g;
  }
  ASSERT_NE(arc, nullptr);
  ASSERT_NEAR(1.0 / arc->k0, 100.0, 1e-9);
  const double cx = arc->x - std::sin(arc->hdg) / arc->k0, cy = arc->y + std::cos(arc->hdg) / arc->k0;
  for (int i = 0; i <= 2000; ++i) {
    const double s = arc->s + arc->length * i / 2000.0;
    const RefPoint p = reference_at(r, s);
    EXPECT_NEAR(std::hypot(p.x - cx, p.y - cy), 100.0, 1e-6) << "s=" << s;
  }
}

// Reference: the same circle for a generated arc of radius 100 m turning right from an arbitrary heading,
// over 1.8 turns, plus the tangent: heading = hdg0 + s/R.
TEST(Geometry, generated_arc_r100_stays_on_its_circle) {
  const double hdg0 = 0.7, len = 1.8 * 2 * std::numbers::pi * 100.0;
  const RoadNetwork net = load_text(
      test::road_xml(len, test::geometry_xml(0, 12.5, -40, hdg0, len, "<arc curvature=\"-0.01\"/>")));
  ASSERT_EQ(net.roads.size(), 1u);
  const Road& r = net.roads[0];
  const double cx = 12.5 + std::sin(hdg0) * 100.0, cy = -40 - std::cos(hdg0) * 100.0;
  for (int i = 0; i <= 5000; ++i) {
    const double s = len * i / 5000.0;
    const RefPoint p = reference_at(r, s);
    EXPECT_NEAR(std::hypot(p.x - cx, p.y - cy), 100.0, 1e-6) << "s=" << s;
    EXPECT_NEAR(std::remainder(p.hdg - (hdg0 - s / 100.0), 2 * std::numbers::pi), 0.0, 1e-12);
  }
}

// Reference: the clothoid's position is ∫₀ˢ (cos θ(σ), sin θ(σ)) dσ with θ = hdg + k0σ + (k1−k0)σ²/(2L),
// integrated by Simpson's rule in the test (a different code path from the Fresnel evaluation). For k0 = 0
// it is also the scaled Fresnel pair a·(C(s/a), S(s/a)), a = √(πL/k1), computed here by Simpson too.
TEST(Geometry, clothoid_points_match_reference_fresnel_integrals) {
  struct Case {
    double k0, k1, length, hdg;
  };
  const Case cases[] = {{0.0, 0.02, 300.0, 0.0},  {0.0, -0.02, 300.0, 1.0}, {0.01, 0.05, 80.0, -2.0},
                        {0.066, 0.0, 40.0, 3.0},  {-0.1, 0.1, 60.0, 0.3},   {0.01, 0.0100001, 500.0, 0.0},
                        {1e-4, 2e-4, 1000.0, 0.5}};
  for (const Case& c : cases) {
    const double rate = (c.k1 - c.k0) / c.length;
    auto theta = [&](double q) { return c.hdg + c.k0 * q + 0.5 * rate * q * q; };
    for (int i = 0; i <= 40; ++i) {
      const double s = c.length * i / 40.0;
      const int n = 2 * (200 + static_cast<int>(s * 40));
      const double x = simpson([&](double q) { return std::cos(theta(q)); }, 0.0, s, n);
      const double y = simpson([&](double q) { return std::sin(theta(q)); }, 0.0, s, n);
      const RefPoint p = eval_spiral(0, 0, c.hdg, c.k0, c.k1, c.length, s);
      EXPECT_NEAR(p.x, x, 1e-7) << "k0=" << c.k0 << " k1=" << c.k1 << " s=" << s;
      EXPECT_NEAR(p.y, y, 1e-7) << "k0=" << c.k0 << " k1=" << c.k1 << " s=" << s;
      EXPECT_NEAR(p.hdg, theta(s), 1e-12);
      EXPECT_NEAR(p.curvature, c.k0 + rate * s, 1e-12);
    }
  }
  // The canonical clothoid from curvature 0: (x, y) = a·(C(s/a), S(s/a)).
  const double L = 300.0, k1 = 0.02, a = std::sqrt(std::numbers::pi * L / k1);
  for (double s = 0; s <= L; s += 7.5) {
    const double u = s / a;
    const int n = 2 * (200 + static_cast<int>(u * 20000));
    const double cref = simpson([](double t) { return std::cos(0.5 * std::numbers::pi * t * t); }, 0.0, u, n);
    const double sref = simpson([](double t) { return std::sin(0.5 * std::numbers::pi * t * t); }, 0.0, u, n);
    const RefPoint p = eval_spiral(0, 0, 0, 0, k1, L, s);
    EXPECT_NEAR(p.x, a * cref, 1e-8) << s;
    EXPECT_NEAR(p.y, a * sref, 1e-8) << s;
  }
}

// Far from the curvature zero (|u| > 100) the prepared geometry reads a table of panel integrals instead
// of integrating the whole prefix on every call. Reference: Simpson's rule on θ(σ) as above. Both the
// table and eval_spiral stay within 1e-7 m of it, and agree with each other to 1e-9 m.
TEST(Geometry, spirals_far_from_their_curvature_zero_match_the_reference_from_the_table) {
  struct Case {
    double k0, k1, length, hdg;
  };
  const Case cases[] = {{10.0, 9.9, 99.0, 0.0}, {-2.0, -2.03, 300.0, 1.0}, {0.01, 0.01005, 2e4, 0.2}};
  for (const Case& c : cases) {
    Geometry g;
    g.kind = GeometryKind::spiral;
    g.k0 = c.k0;
    g.k1 = c.k1;
    g.length = c.length;
    g.hdg = c.hdg;
    g.prepare();
    ASSERT_GT(g.sp_panel, 0.0) << c.k0;
    const double rate = (c.k1 - c.k0) / c.length;
    auto theta = [&](double q) { return c.hdg + c.k0 * q + 0.5 * rate * q * q; };
    for (int i = 0; i <= 12; ++i) {
      const double s = c.length * i / 12.0 * (i % 2 ? 0.993 : 1.0);
      const double turn = std::abs(c.k0) * s + std::abs(0.5 * rate * s * s);
      const int n = 2 * (200 + static_cast<int>(turn * 400) + static_cast<int>(s));
      const double x = simpson([&](double q) { return std::cos(theta(q)); }, 0.0, s, n);
      const double y = simpson([&](double q) { return std::sin(theta(q)); }, 0.0, s, n);
      const RefPoint p = g.eval(s), q = eval_spiral(0, 0, c.hdg, c.k0, c.k1, c.length, s);
      EXPECT_NEAR(p.x, x, 1e-7) << "k0=" << c.k0 << " s=" << s;
      EXPECT_NEAR(p.y, y, 1e-7) << "k0=" << c.k0 << " s=" << s;
      EXPECT_NEAR(p.x, q.x, 1e-9) << "k0=" << c.k0 << " s=" << s;
      EXPECT_NEAR(p.y, q.y, 1e-9) << "k0=" << c.k0 << " s=" << s;
      EXPECT_EQ(p.hdg, q.hdg);
      EXPECT_EQ(p.curvature, q.curvature);
    }
  }
}

// Reference: the chord sum of a fine polyline converges to the arc length, so with s as the true arc length
// consecutive points 1 mm apart in s are 1 mm apart in space. Checked for poly3 and both paramPoly3 ranges.
TEST(Geometry, poly3_and_param_poly3_use_true_arc_length) {
  const double len = 120.0;
  // The paramPoly3 curves' own arc lengths over their p ranges, by Simpson's rule (u' and v' are the
  // derivatives of the coefficients below). With pRange="normalized" the file's length is set to it; with
  // "arcLength" p runs over [0, 120] whatever the curve's true length, and s maps proportionally onto it.
  const double len_arc = simpson(
      [](double p) { return std::hypot(1.0 + 0.0002 * p, 0.004 * p + 0.00003 * p * p); }, 0.0, len, 20000);
  const double len_norm =
      simpson([](double p) { return std::hypot(100.0 + 20.0 * p - 15.0 * p * p, 60.0 * p - 36.0 * p * p); },
              0.0, 1.0, 20000);
  struct Case {
    std::string shape;
    double length;
    double stretch;  // true arc length per unit of s
  };
  const Case cases[] = {
      {"<poly3 a=\"0\" b=\"0\" c=\"0.004\" d=\"-0.00002\"/>", len, 1.0},
      {"<paramPoly3 aU=\"0\" bU=\"1.0\" cU=\"0.0001\" dU=\"0\" aV=\"0\" bV=\"0\" cV=\"0.002\" dV=\"0.00001\" "
       "pRange=\"arcLength\"/>",
       len, len_arc / len},
      {"<paramPoly3 aU=\"0\" bU=\"100\" cU=\"10\" dU=\"-5\" aV=\"0\" bV=\"0\" cV=\"30\" dV=\"-12\" "
       "pRange=\"normalized\"/>",
       len_norm, 1.0}};
  for (const Case& c : cases) {
    RoadNetwork net;
    const std::string text = test::road_xml(c.length, test::geometry_xml(0, 5, 6, 0.2, c.length, c.shape));
    const cw::Status st = parse_xodr(text, "p.xodr", net);
    ASSERT_TRUE(st) << st.message();
    const Road& r = net.roads[0];
    for (double s = 0.0005; s < c.length - 0.001; s += 3.7) {
      const RefPoint a = reference_at(r, s), b = reference_at(r, s + 0.001);
      EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), 0.001 * c.stretch, 1e-9) << c.shape << " s=" << s;
      // The heading is the direction of motion.
      EXPECT_NEAR(std::remainder(std::atan2(b.y - a.y, b.x - a.x) - a.hdg, 2 * std::numbers::pi), 0.0, 1e-5);
    }
  }
  const std::string shapes[] = {cases[0].shape};
  // poly3: the end is where the arc length of v(u) = 0.004u² − 0.00002u³ reaches 120 m.
  RoadNetwork net;
  const cw::Status st =
      parse_xodr(test::road_xml(len, test::geometry_xml(0, 0, 0, 0, len, shapes[0])), "p.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const RefPoint end = reference_at(net.roads[0], len);
  auto speed = [](double u) {
    const double dv = 0.008 * u - 0.00006 * u * u;
    return std::sqrt(1 + dv * dv);
  };
  EXPECT_NEAR(simpson(speed, 0.0, end.x, 20000), len, 1e-8);
  EXPECT_NEAR(end.y, 0.004 * end.x * end.x - 0.00002 * end.x * end.x * end.x, 1e-9);
}

// Reference: the spec's superelevation (§8.4.1): positive roll lowers the right side, and a point at t
// on a road rolled by φ is t·cos φ to the left and t·sin φ up.
TEST(Query, superelevation_tilts_t_and_elevation_lifts_the_reference_line) {
  const std::string extra =
      "<elevationProfile><elevation s=\"0\" a=\"2\" b=\"0.05\" c=\"0\" d=\"0\"/></elevationProfile>"
      "<lateralProfile><superelevation s=\"0\" a=\"0.1\" b=\"0\" c=\"0\" d=\"0\"/></lateralProfile>";
  const RoadNetwork net =
      load_text(test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<line/>"), extra));
  const Road& r = net.roads[0];
  const Pose p = pose_at(r, 40, -3.0);
  EXPECT_NEAR(p.position.x, 40.0, 1e-12);
  EXPECT_NEAR(p.position.y, -3.0 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(p.position.z, 2 + 0.05 * 40 - 3.0 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(p.pitch, std::atan(0.05), 1e-12);
  EXPECT_NEAR(p.roll, 0.1, 1e-12);
  const LaneHit left = lane_at(r, 40, 1.0), right = lane_at(r, 40, -3.4), off = lane_at(r, 40, 3.6);
  EXPECT_EQ(left.lane, 1);
  EXPECT_EQ(right.lane, -1);
  EXPECT_EQ(off.lane, 0);
  const std::vector<glm::dvec3> centre = lane_centre(r, 0, -1, 10.0);
  ASSERT_EQ(centre.size(), 11u);
  EXPECT_NEAR(centre[5].y, -1.75 * std::cos(0.1), 1e-12);
}

// Reference: each esmini file's own `length` attributes; every file loads.
TEST(SharedFiles, every_esmini_file_loads_and_road_lengths_match) {
  if (!fs::exists(kXodrDir))
    GTEST_SKIP() << kXodrDir << " is absent (../shared/data is not beside the repository)";
  int files = 0;
  for (const auto& e : fs::directory_iterator(kXodrDir)) {
    if (e.path().extension() != ".xodr") continue;
    ++files;
    RoadNetwork net;
    const cw::Status st = load_xodr(e.path().string(), net);
    ASSERT_TRUE(st) << st.message();
    EXPECT_FALSE(net.roads.empty());
    for (const Road& r : net.roads) {
      EXPECT_NEAR(r.geometry_length(), r.length, 1e-3) << e.path() << " road " << r.id;
      // The reference line reaches the end: the last geometry's end is its s + length.
      EXPECT_NEAR(r.geometry.back().s + r.geometry.back().length, r.length, 1e-3)
          << e.path() << " road " << r.id;
    }
  }
  EXPECT_EQ(files, 5);
}

// Reference: the heading at the end of each geometry against the next geometry's `hdg` attribute; all five
// esmini files are built tangent-continuous.
TEST(SharedFiles, heading_is_continuous_where_geometries_meet) {
  if (!fs::exists(kXodrDir)) GTEST_SKIP() << kXodrDir << " is absent";
  for (const char* name :
       {"straight_500m.xodr", "curve_r100.xodr", "crest-curve.xodr", "e6mini.xodr", "fabriksgatan.xodr"}) {
    RoadNetwork net;
    const cw::Status st = load_xodr(kXodrDir + "/" + name, net);
    ASSERT_TRUE(st) << st.message();
    for (const Road& r : net.roads) {
      for (std::size_t i = 0; i + 1 < r.geometry.size(); ++i) {
        const RefPoint e = r.geometry[i].eval(r.geometry[i].length);
        EXPECT_NEAR(std::remainder(e.hdg - r.geometry[i + 1].hdg, 2 * std::numbers::pi), 0.0, 1e-6)
            << name << " road " << r.id << " geometry " << i;
      }
    }
  }
}
