// The generated scenes: what the thesis asks of them, exact joins, and that the committed files in
// assets/roads are the generator's current output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "clearway/road/generator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"

using namespace cw::road;
namespace fs = std::filesystem;

namespace {

RoadNetwork parse(const std::string& text, const char* name) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, name, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

double total_length(const RoadNetwork& net) {
  double l = 0;
  for (const Road& r : net.roads) l += r.length;
  return l;
}

void expect_joins_exact(const RoadNetwork& net, const char* what) {
  for (const Road& r : net.roads) {
    for (std::size_t i = 0; i + 1 < r.geometry.size(); ++i) {
      const RefPoint e = r.geometry[i].eval(r.geometry[i].length);
      const Geometry& n = r.geometry[i + 1];
      EXPECT_NEAR(std::remainder(e.hdg - n.hdg, 2 * std::numbers::pi), 0.0, 1e-6) << what << " road " << r.id;
      EXPECT_NEAR(std::hypot(e.x - n.x, e.y - n.y), 0.0, 1e-6) << what << " road " << r.id;
    }
  }
}

}  // namespace

TEST(Generator, highway_is_straight_10km_with_configurable_lanes) {
  for (int lanes = 2; lanes <= 5; ++lanes) {
    HighwayOptions o;
    o.lanes_per_direction = lanes;
    const RoadNetwork net = parse(make_highway_xodr(o), "highway.xodr");
    EXPECT_GE(total_length(net), 10000.0 - 1e-6);
    for (const Road& r : net.roads) {
      int driving = 0;
      for (const Lane& l : r.sections[0].right) driving += l.type == LaneType::driving;
      EXPECT_EQ(driving, lanes);
      EXPECT_EQ(r.sections[0].left.back().type, LaneType::shoulder);
      for (const Geometry& g : r.geometry) EXPECT_EQ(g.kind, GeometryKind::line);
    }
  }
}

TEST(Generator, hills_is_a_winding_8km_road_with_crests_hairpins_and_no_self_crossing) {
  const RoadNetwork net = parse(make_hills_xodr(), "hills.xodr");
  ASSERT_EQ(net.roads.size(), 1u);
  const Road& r = net.roads[0];
  EXPECT_GE(r.length, 8000.0);
  int hairpins = 0, spirals = 0;
  for (const Geometry& g : r.geometry) {
    if (g.kind == GeometryKind::arc && std::abs(g.k0) >= 1.0 / 20.0) ++hairpins;
    spirals += g.kind == GeometryKind::spiral;
  }
  EXPECT_GE(hairpins, 6);
  EXPECT_GE(spirals, 12);
  // Crest curves: the elevation has interior maxima and spans more than 20 m.
  double lo = 1e9, hi = -1e9;
  int crests = 0;
  for (double s = 10; s < r.length - 10; s += 10) {
    const double z = elevation_at(r, s);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
    crests += z > elevation_at(r, s - 10) && z >= elevation_at(r, s + 10);
  }
  EXPECT_GT(hi - lo, 20.0);
  EXPECT_GE(crests, 3);
  // The road never comes within 20 m of itself except along itself (|Δs| < 150 m).
  std::vector<RefPoint> pts;
  for (double s = 0; s <= r.length; s += 5) pts.push_back(reference_at(r, s));
  double closest = 1e9;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t j = i + 30; j < pts.size(); ++j)
      closest = std::min(closest, std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y));
  }
  EXPECT_GT(closest, 20.0);
  expect_joins_exact(net, "hills");
}

TEST(Generator, town_is_a_grid_of_junctions_with_exact_joins) {
  const RoadNetwork net = parse(make_town_xodr(), "town.xodr");
  EXPECT_EQ(net.junctions.size(), 16u);
  std::size_t connections = 0;
  for (const Junction& j : net.junctions) connections += j.connections.size();
  EXPECT_EQ(connections, 4u * 2 + 8u * 6 + 4u * 12);
  expect_joins_exact(net, "town");
  // Connecting roads start where their incoming street ends and end where the outgoing one starts.
  for (const Road& r : net.roads) {
    if (r.junction < 0) continue;
    const Road& in = net.roads[static_cast<std::size_t>(r.predecessor.index)];
    const Road& out = net.roads[static_cast<std::size_t>(r.successor.index)];
    const RefPoint a = reference_at(r, 0), b = reference_at(r, r.length);
    const RefPoint ia = reference_at(in, r.predecessor.contact == Contact::start ? 0 : in.length);
    const RefPoint ob = reference_at(out, r.successor.contact == Contact::start ? 0 : out.length);
    EXPECT_NEAR(std::hypot(a.x - ia.x, a.y - ia.y), 0.0, 1e-9);
    EXPECT_NEAR(std::hypot(b.x - ob.x, b.y - ob.y), 0.0, 1e-9);
  }
}

TEST(Generator, committed_assets_are_the_current_generator_output) {
  const std::string dir = CW_ROAD_ASSETS;
  const std::pair<const char*, std::string> files[] = {{"highway.xodr", make_highway_xodr()},
                                                       {"hills.xodr", make_hills_xodr()},
                                                       {"town.xodr", make_town_xodr()}};
  for (const auto& [name, text] : files) {
    std::ifstream f(dir + "/" + name, std::ios::binary);
    ASSERT_TRUE(f) << dir << "/" << name << " is missing: run clearway-xodrgen " << dir;
    std::ostringstream ss;
    ss << f.rdbuf();
    EXPECT_TRUE(ss.str() == text) << name << " is stale: run clearway-xodrgen " << dir;
    RoadNetwork net;
    const cw::Status st = load_xodr(dir + "/" + name, net);
    EXPECT_TRUE(st) << st.message();
  }
}
