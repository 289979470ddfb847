// Projection world → (road, s, t) and the lane graph, on the esmini files and the generated scenes.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <filesystem>
#include <random>

#include "clearway/road/generator.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"

using namespace cw::road;
namespace fs = std::filesystem;

namespace {

const std::string kXodrDir = std::string(CW_SHARED_DATA) + "/xodr";

RoadNetwork parse(const std::string& text, const char* name) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, name, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

// Random road points (s, t inside the lanes) → world → projection → world again. Reference: the
// starting world point. Where roads overlap (junctions) another road may be found; its point must still
// be the same world point in x–y, and in z too when it is the same road.
void round_trip(const RoadNetwork& net, const std::string& what, int points, std::uint32_t seed) {
  const RoadLocator loc(net);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int same_road = 0;
  for (int i = 0; i < points; ++i) {
    const int ri = static_cast<int>(rng() % net.roads.size());
    const Road& r = net.roads[static_cast<std::size_t>(ri)];
    const double s = unit(rng) * r.length;
    double t_min = 0, t_max = 0;
    road_extent(r, s, t_min, t_max);
    const double t = t_min + (t_max - t_min) * (0.02 + 0.96 * unit(rng));
    const glm::dvec3 w = pose_at(r, s, t).position;
    RoadCoord c;
    ASSERT_TRUE(loc.project(w.x, w.y, w.z, c)) << what << " road " << r.id << " s=" << s << " t=" << t;
    const glm::dvec3 back = pose_at(net.roads[static_cast<std::size_t>(c.road)], c.s, c.t).position;
    EXPECT_NEAR(back.x, w.x, 1e-4) << what << " road " << r.id << " s=" << s << " t=" << t << " → road "
                                   << c.road << " s=" << c.s << " t=" << c.t;
    EXPECT_NEAR(back.y, w.y, 1e-4) << what << " road " << r.id << " s=" << s << " t=" << t;
    if (c.road == ri) {
      ++same_road;
      EXPECT_NEAR(back.z, w.z, 1e-4) << what << " road " << r.id << " s=" << s;
      EXPECT_NEAR(c.s, s, 1e-4) << what << " road " << r.id;
      EXPECT_NEAR(c.t, t, 1e-4) << what << " road " << r.id;
    }
  }
  EXPECT_GT(same_road, points / 2) << what;
}

}  // namespace

TEST(Projection, round_trip_returns_within_0_1mm_on_the_esmini_files) {
  if (!fs::exists(kXodrDir))
    GTEST_SKIP() << kXodrDir << " is absent (../shared/data is not beside the repository)";
  std::uint32_t seed = 1;
  for (const auto& e : fs::directory_iterator(kXodrDir)) {
    if (e.path().extension() != ".xodr") continue;
    RoadNetwork net;
    const cw::Status st = load_xodr(e.path().string(), net);
    ASSERT_TRUE(st) << st.message();
    round_trip(net, e.path().filename().string(), 2000, seed++);
  }
}

TEST(Projection, round_trip_returns_within_0_1mm_on_the_generated_scenes) {
  round_trip(parse(make_highway_xodr(), "highway.xodr"), "highway", 3000, 11);
  round_trip(parse(make_hills_xodr(), "hills.xodr"), "hills", 5000, 12);
  round_trip(parse(make_town_xodr(), "town.xodr"), "town", 3000, 13);
}

TEST(Projection, points_far_from_roads_are_not_found_and_2d_queries_work) {
  const RoadNetwork net = parse(make_highway_xodr(), "highway.xodr");
  const RoadLocator loc(net);
  RoadCoord c;
  EXPECT_FALSE(loc.project(500.0, 300.0, c));
  EXPECT_FALSE(loc.project(-1e7, 0.0, c));
  ASSERT_TRUE(loc.project(2345.0, -5.0, c));
  EXPECT_EQ(net.roads[static_cast<std::size_t>(c.road)].id, "2");
  EXPECT_NEAR(c.s, 345.0, 1e-9);
  EXPECT_NEAR(c.t, -5.0, 1e-9);
  EXPECT_EQ(c.outside, 0.0);
  EXPECT_EQ(lane_at(net.roads[static_cast<std::size_t>(c.road)], c.s, c.t).lane, -2);
}

// Reference: the generated highway's topology (5 roads in a row, lane i links to lane i) and the town's
// junctions (each incoming lane reaches every other arm of its intersection).
TEST(LaneGraph, highway_lanes_run_with_s_on_the_right_and_against_it_on_the_left) {
  const RoadNetwork net = parse(make_highway_xodr(), "highway.xodr");
  const LaneGraph g(net);
  EXPECT_EQ(g.lanes_of_road(0).size(), 8u);  // 3 driving + 1 shoulder each side
  const int r0 = g.node(0, 0, -1), r1 = g.node(1, 0, -1), l0 = g.node(0, 0, 1), l1 = g.node(1, 0, 1);
  ASSERT_GE(r0, 0);
  ASSERT_EQ(g.successors(r0).size(), 1u);
  EXPECT_EQ(g.successors(r0)[0], r1);
  ASSERT_EQ(g.successors(l1).size(), 1u);
  EXPECT_EQ(g.successors(l1)[0], l0);
  EXPECT_TRUE(g.successors(l0).empty());  // the highway's start: left lanes leave the network here
  ASSERT_EQ(g.predecessors(r1).size(), 1u);
  EXPECT_EQ(g.predecessors(r1)[0], r0);
  EXPECT_EQ(g.type(g.node(0, 0, -4)), LaneType::shoulder);
  // Walking 5 km from s = 1000 on road 0 lane −2 (2 km roads): 1 km left on road 0, all of roads 1 and 2.
  const WalkResult w = walk(net, g, {0, 0, -2, 1000.0}, 5000.0);
  EXPECT_FALSE(w.dead_end);
  EXPECT_EQ(w.position.road, 2);
  EXPECT_EQ(w.position.lane, -2);
  EXPECT_NEAR(w.position.s, 2000.0, 1e-9);
  const WalkResult back = walk(net, g, {4, 0, 3, 1500.0}, 8000.0);
  EXPECT_EQ(back.position.road, 0);
  EXPECT_NEAR(back.position.s, 1500.0, 1e-9);
  const WalkResult end = walk(net, g, {4, 0, -1, 1500.0}, 800.0);
  EXPECT_TRUE(end.dead_end);
  EXPECT_NEAR(end.travelled, 500.0, 1e-9);
}

TEST(LaneGraph, town_junctions_lead_from_each_incoming_lane_to_every_other_arm) {
  const RoadNetwork net = parse(make_town_xodr(), "town.xodr");
  const LaneGraph g(net);
  // Street 1 runs east from junction (0,0) to (1,0); its lane −1 enters junction (1,0), whose arms are
  // west (street 1 itself: no U-turns), east and north.
  const int in = g.node(net.road_index("1"), 0, -1);
  ASSERT_GE(in, 0);
  const auto via = g.successors(in);
  ASSERT_EQ(via.size(),
            2u);  // straight on (street 2) and left (north street); junction (1,0) has no south arm
  for (int c : via) {
    const Road& conn = net.roads[static_cast<std::size_t>(g.key(c).road)];
    EXPECT_GE(conn.junction, 0);
    ASSERT_EQ(g.successors(c).size(), 1u);
    const Road& out = net.roads[static_cast<std::size_t>(g.key(g.successors(c)[0]).road)];
    EXPECT_LT(out.junction, 0);
  }
  // Every driving lane of the town has a successor: no dead ends in a closed grid, and a long walk stays
  // on the network.
  for (std::size_t n = 0; n < g.size(); ++n) {
    if (g.type(static_cast<int>(n)) != LaneType::driving) continue;
    EXPECT_FALSE(g.successors(static_cast<int>(n)).empty())
        << "road " << net.roads[static_cast<std::size_t>(g.key(static_cast<int>(n)).road)].id << " lane "
        << g.key(static_cast<int>(n)).lane;
    EXPECT_FALSE(g.predecessors(static_cast<int>(n)).empty());
  }
  for (std::uint32_t choice = 0; choice < 5; ++choice) {
    const WalkResult w = walk(net, g, {net.road_index("1"), 0, -1, 10.0}, 3000.0, choice);
    EXPECT_FALSE(w.dead_end);
    EXPECT_NEAR(w.travelled, 3000.0, 1e-6);
    // The walk ends on a lane point: its world position lies in that lane.
    const Road& r = net.roads[static_cast<std::size_t>(w.position.road)];
    double ti = 0, to = 0;
    ASSERT_TRUE(
        lane_edges(r, static_cast<std::size_t>(w.position.section), w.position.lane, w.position.s, ti, to));
  }
}

TEST(LaneGraph, fabriksgatan_junction_connects_incoming_roads_through_connecting_roads) {
  const std::string path = kXodrDir + "/fabriksgatan.xodr";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent";
  RoadNetwork net;
  const cw::Status st = load_xodr(path, net);
  ASSERT_TRUE(st) << st.message();
  const LaneGraph g(net);
  ASSERT_EQ(net.junctions.size(), 1u);
  int through = 0;
  for (std::size_t n = 0; n < g.size(); ++n) {
    const LaneKey& k = g.key(static_cast<int>(n));
    if (net.roads[static_cast<std::size_t>(k.road)].junction >= 0) continue;
    for (int c : g.successors(static_cast<int>(n))) {
      if (net.roads[static_cast<std::size_t>(g.key(c).road)].junction < 0) continue;
      for (int o : g.successors(c)) {
        if (net.roads[static_cast<std::size_t>(g.key(o).road)].junction < 0) ++through;
      }
    }
  }
  // Reference: the file's 12 connections, each with its lane links, lead on to an outgoing road.
  EXPECT_GE(through, 12);
}

// An OpenDRIVE 1.7 direct junction (tests/road/data/direct_junction.xodr): its connections name a
// linkedRoad and no connecting road. Road 1's right lane leads straight into road 2's, and road 2's left
// lane (driven against s) back into road 1's.
TEST(LaneGraph, a_direct_junction_links_the_roads_end_to_end) {
  RoadNetwork net;
  cw::Status st = load_xodr(std::string(CW_ROAD_TEST_DATA) + "/direct_junction.xodr", net);
  ASSERT_TRUE(st) << st.message();
  ASSERT_EQ(net.junctions.size(), 1u);
  EXPECT_TRUE(net.junctions[0].direct);
  const LaneGraph g(net);
  const int r1 = net.road_index("1"), r2 = net.road_index("2");
  const auto succ = [&](int road, int lane) { return g.successors(g.node(road, 0, lane)); };
  ASSERT_EQ(succ(r1, -1).size(), 1u);
  EXPECT_EQ(succ(r1, -1)[0], g.node(r2, 0, -1));
  ASSERT_EQ(succ(r2, 1).size(), 1u);
  EXPECT_EQ(succ(r2, 1)[0], g.node(r1, 0, 1));
  EXPECT_TRUE(succ(r2, -1).empty());  // road 2's far end leads nowhere
  // A connection naming neither a connecting nor a linked road that exists is refused by name.
  std::ifstream in(std::string(CW_ROAD_TEST_DATA) + "/direct_junction.xodr");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("linkedRoad=\"2\""), 14, "linkedRoad=\"9\"");
  RoadNetwork bad;
  st = parse_xodr(text, "direct.xodr", bad);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message().find("linkedRoad '9' does not exist"), std::string::npos) << st.message();
}

namespace {

// Every network the projection tests use: the generated scenes and, when present, the esmini files.
std::vector<std::pair<std::string, RoadNetwork>> all_networks() {
  std::vector<std::pair<std::string, RoadNetwork>> out;
  out.emplace_back("highway", parse(make_highway_xodr(), "highway.xodr"));
  out.emplace_back("hills", parse(make_hills_xodr(), "hills.xodr"));
  out.emplace_back("town", parse(make_town_xodr(), "town.xodr"));
  if (fs::exists(kXodrDir)) {
    for (const auto& e : fs::directory_iterator(kXodrDir)) {
      if (e.path().extension() != ".xodr") continue;
      RoadNetwork net;
      const cw::Status st = load_xodr(e.path().string(), net);
      EXPECT_TRUE(st) << st.message();
      out.emplace_back(e.path().filename().string(), std::move(net));
    }
  }
  return out;
}

// A point near a random road point: s anywhere, t up to 3 m beyond the lanes, z up to 1 m off the surface.
glm::dvec3 near_road(const RoadNetwork& net, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Road& r = net.roads[rng() % net.roads.size()];
  const double s = unit(rng) * r.length;
  double t_min = 0, t_max = 0;
  road_extent(r, s, t_min, t_max);
  const double t = t_min - 3 + (t_max - t_min + 6) * unit(rng);
  glm::dvec3 p = pose_at(r, s, t).position;
  p.z += 2 * unit(rng) - 1;
  return p;
}

}  // namespace

// Geometry::prepare()'s constants (a line's direction, a spiral's Fresnel start values) change no bit of
// eval(): a prepared geometry matches a copy that computes everything per call, on every geometry the
// files hold, ends included.
TEST(Projection, prepared_geometry_constants_change_no_bit_of_eval) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int spirals = 0;
  for (const auto& [name, net] : all_networks()) {
    for (const Road& r : net.roads) {
      for (const Geometry& g : r.geometry) {
        ASSERT_TRUE(g.prepared) << name << " road " << r.id;
        Geometry plain = g;
        plain.prepared = false;
        plain.spiral_ready = false;
        spirals += g.kind == GeometryKind::spiral;
        for (int i = 0; i < 60; ++i) {
          const double ds = i == 0 ? 0.0 : i == 1 ? g.length : unit(rng) * g.length;
          const RefPoint a = g.eval(ds), b = plain.eval(ds);
          ASSERT_EQ(a.x, b.x) << name << " road " << r.id << " ds=" << ds;
          ASSERT_EQ(a.y, b.y) << name << " road " << r.id << " ds=" << ds;
          ASSERT_EQ(a.hdg, b.hdg) << name << " road " << r.id << " ds=" << ds;
          ASSERT_EQ(a.curvature, b.curvature) << name << " road " << r.id << " ds=" << ds;
        }
      }
    }
  }
  EXPECT_GT(spirals, 0);  // the files do hold spirals
}

// The locator's own reference-line evaluation (constants per geometry) is reference_at's, bit for bit, on
// every geometry kind the files hold (line, arc, spiral, poly3, paramPoly3), ends included.
TEST(Projection, the_locators_reference_line_is_reference_at_bit_for_bit) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& [name, net] : all_networks()) {
    const RoadLocator loc(net);
    for (std::size_t ri = 0; ri < net.roads.size(); ++ri) {
      const Road& r = net.roads[ri];
      std::vector<double> ss = {0.0, r.length};
      for (const Geometry& g : r.geometry) {
        ss.push_back(g.s);
        ss.push_back(g.s + g.length);
      }
      for (int i = 0; i < 200; ++i) ss.push_back(unit(rng) * r.length);
      for (const double s : ss) {
        const RefPoint a = reference_at(r, s), b = loc.reference(static_cast<int>(ri), s);
        ASSERT_EQ(a.x, b.x) << name << " road " << r.id << " s=" << s;
        ASSERT_EQ(a.y, b.y) << name << " road " << r.id << " s=" << s;
        ASSERT_EQ(a.hdg, b.hdg) << name << " road " << r.id << " s=" << s;
        ASSERT_EQ(a.curvature, b.curvature) << name << " road " << r.id << " s=" << s;
      }
    }
  }
}

// project() with a frame answers what project() without one does, and the frame is pose_at's: the same
// bits, so a caller gains nothing but time.
TEST(Projection, the_frame_is_pose_at_bit_for_bit_and_changes_no_answer) {
  std::mt19937 rng(22);
  for (const auto& [name, net] : all_networks()) {
    const RoadLocator loc(net, 2.0, 3.0);
    int found = 0;
    for (int i = 0; i < 3000; ++i) {
      const glm::dvec3 p = near_road(net, rng);
      RoadCoord a, b;
      RoadFrame f;
      const bool ha = loc.project(p.x, p.y, p.z, a);
      ASSERT_EQ(ha, loc.project(p.x, p.y, p.z, b, f)) << name;
      if (!ha) continue;
      ++found;
      ASSERT_EQ(a.road, b.road) << name;
      ASSERT_EQ(a.s, b.s) << name;
      ASSERT_EQ(a.t, b.t) << name;
      ASSERT_EQ(a.outside, b.outside) << name;
      ASSERT_EQ(a.dz, b.dz) << name;
      const Pose q = pose_at(net.roads[static_cast<std::size_t>(b.road)], b.s, b.t);
      ASSERT_EQ(q.position.x, f.position.x) << name;
      ASSERT_EQ(q.position.y, f.position.y) << name;
      ASSERT_EQ(q.position.z, f.position.z) << name;
      ASSERT_EQ(std::cos(q.heading), f.cos_heading) << name;
      ASSERT_EQ(std::sin(q.heading), f.sin_heading) << name;
      ASSERT_EQ(std::cos(q.roll), f.cos_roll) << name;
      ASSERT_EQ(std::sin(q.roll), f.sin_roll) << name;
    }
    EXPECT_GT(found, 1500) << name;
  }
}

// Reference: project() at the moved point. reproject() from an answer, for a point moved less than the
// answer's `clear`, finds the same road and, since only Newton's starting s differs, the same (s, t, dz,
// outside) to within Newton's stopping step (1e-10 m) — asserted at 1e-9 m. Moves from 0 to the whole of
// `clear`, in random directions.
TEST(Projection, reprojecting_within_the_clearance_answers_what_project_does) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& [name, net] : all_networks()) {
    const RoadLocator loc(net, 2.0, 3.0);
    int warm = 0, tried = 0;
    for (int i = 0; i < 4000; ++i) {
      const glm::dvec3 p = near_road(net, rng);
      RoadCoord a;
      RoadFrame fa;
      double clear = -1;
      if (!loc.project(p.x, p.y, p.z, a, fa, clear)) continue;
      ++tried;
      ASSERT_GE(clear, 0.0) << name;
      if (clear == 0) continue;
      ++warm;
      for (int k = 0; k < 4; ++k) {
        // Mostly small moves (a tyre's foot moves centimetres), some out to the clearance.
        const double d = clear * (k == 3 ? 0.999 : std::pow(unit(rng), 3.0)),
                     ang = 6.283185307179586 * unit(rng);
        const double x = p.x + d * std::cos(ang), y = p.y + d * std::sin(ang),
                     z = p.z + 0.05 * (unit(rng) - 0.5);
        RoadCoord full, near;
        RoadFrame ff, fn;
        const bool hf = loc.project(x, y, z, full, ff);
        ASSERT_EQ(hf, loc.reproject(a, x, y, z, near, fn)) << name << " d=" << d << " clear=" << clear;
        if (!hf) continue;
        ASSERT_EQ(full.road, near.road) << name;
        EXPECT_NEAR(full.s, near.s, 1e-9) << name;
        EXPECT_NEAR(full.t, near.t, 1e-9) << name;
        EXPECT_NEAR(full.dz, near.dz, 1e-9) << name;
        EXPECT_NEAR(full.outside, near.outside, 1e-9) << name;
        EXPECT_NEAR(ff.position.z, fn.position.z, 1e-9) << name;
      }
    }
    // Points near a road mostly have one road within reach (on highway and hills); on the junction-dense
    // town and fabriksgatan about a fifth do.
    EXPECT_GT(warm, tried / 8) << name;
  }
}
