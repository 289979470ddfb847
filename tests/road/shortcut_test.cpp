// The road queries' shortcuts give the bits of the plain formulas they stand for.
//   pose_at: on a level, uncambered road it skips cos, sin and atan of ±0; the reference here is the
//   textbook point of the (s, t) frame, OpenDRIVE 1.6 §7.2 and §8.4, with every call made:
//   (x − sin(hdg)·t·cos φ, y + cos(hdg)·t·cos φ, z + t·sin φ), pitch atan(dz/ds).
//   lane_edges_constant: when it says so, lane_edges gives one value, bit for bit, at every s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"
#include "road/xodr_text.hpp"

using namespace cw::road;

namespace {

RoadNetwork load_file(const std::string& name) {
  RoadNetwork net;
  const cw::Status st = load_xodr(std::string(CW_ROAD_ASSETS) + "/" + name, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

RoadNetwork load_text(const std::string& text) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, "inline.xodr", net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A 300 m arc with one driving lane each way, and optional extra records (elevation, camber, offset).
std::string arc_road(const std::string& extra, const std::string& lanes = test::lanes_xml()) {
  return test::road_xml(300, test::geometry_xml(0, 10, -5, 0.3, 300, "<arc curvature=\"0.004\"/>"), extra,
                        lanes);
}

void expect_textbook_poses(const RoadNetwork& net, const char* what) {
  std::mt19937_64 rng(7);
  int checked = 0;
  for (const Road& r : net.roads) {
    std::uniform_real_distribution<double> s_of(0.0, r.length), t_of(-8.0, 8.0);
    for (int k = 0; k < 200; ++k) {
      const double s = k == 0 ? 0.0 : k == 1 ? r.length : s_of(rng);
      const double t = k % 7 == 0 ? 0.0 : k % 7 == 1 ? -0.0 : t_of(rng);
      const Pose p = pose_at(r, s, t);
      const RefPoint ref = reference_at(r, s);
      const double phi = r.superelevation.eval(s);
      const double lateral = t * std::cos(phi);
      const double x = ref.x - std::sin(ref.hdg) * lateral, y = ref.y + std::cos(ref.hdg) * lateral;
      const double z = r.elevation.eval(s) + t * std::sin(phi);
      const double pitch = std::atan(r.elevation.slope(s));
      ASSERT_TRUE(same_bits(p.position.x, x) && same_bits(p.position.y, y) && same_bits(p.position.z, z))
          << what << ", road " << r.id << ", s " << s << ", t " << t;
      ASSERT_TRUE(same_bits(p.pitch, pitch)) << what << ", road " << r.id << ", s " << s;
      ASSERT_TRUE(same_bits(p.roll, phi) && same_bits(p.heading, ref.hdg));
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << what;
}

}  // namespace

TEST(PoseAt, gives_the_textbook_point_bit_for_bit_on_the_shipped_roads) {
  for (const char* name : {"highway.xodr", "hills.xodr", "town.xodr"})
    expect_textbook_poses(load_file(name), name);
}

TEST(PoseAt, gives_the_textbook_point_bit_for_bit_with_grade_and_camber) {
  expect_textbook_poses(load_text(arc_road("")), "level arc");
  expect_textbook_poses(
      load_text(
          arc_road("<elevationProfile><elevation s=\"0\" a=\"2\" b=\"0.04\" c=\"0\" d=\"0\"/>"
                   "<elevation s=\"150\" a=\"8\" b=\"-0.02\" c=\"1e-4\" d=\"0\"/></elevationProfile>"
                   "<lateralProfile><superelevation s=\"0\" a=\"0.03\" b=\"0\" c=\"0\" d=\"0\"/>"
                   "<superelevation s=\"100\" a=\"0\" b=\"0\" c=\"0\" d=\"0\"/>"
                   "<superelevation s=\"200\" a=\"-0.02\" b=\"1e-4\" c=\"0\" d=\"0\"/></lateralProfile>")),
      "graded, cambered arc");
}

TEST(LaneEdgesConstant, holds_only_where_lane_edges_is_the_same_at_every_s) {
  int constant = 0, varying = 0;
  auto check_network = [&](const RoadNetwork& net, const char* what) {
    std::mt19937_64 rng(3);
    for (const Road& r : net.roads) {
      for (std::size_t sec = 0; sec < r.sections.size(); ++sec) {
        std::vector<int> ids;
        for (const Lane& l : r.sections[sec].left) ids.push_back(l.id);
        for (const Lane& l : r.sections[sec].right) ids.push_back(l.id);
        const double s0 = r.sections[sec].s0, s1 = std::min(r.sections[sec].s1, r.length);
        std::uniform_real_distribution<double> s_of(s0, s1);
        for (const int id : ids) {
          double ti0 = 0, to0 = 0;
          ASSERT_TRUE(lane_edges(r, sec, id, s0, ti0, to0));
          bool same = true;
          for (int k = 0; k < 50; ++k) {
            double ti = 0, to = 0;
            lane_edges(r, sec, id, k == 0 ? s1 : s_of(rng), ti, to);
            same = same && same_bits(ti, ti0) && same_bits(to, to0);
          }
          if (lane_edges_constant(r, sec, id)) {
            ++constant;
            EXPECT_TRUE(same) << what << ": road " << r.id << " section " << sec << " lane " << id
                              << " is called constant but its edges change with s";
          } else if (!same) {
            ++varying;
          }
        }
      }
    }
  };
  for (const char* name : {"highway.xodr", "hills.xodr", "town.xodr"}) check_network(load_file(name), name);
  EXPECT_GT(constant, 0) << "the shipped roads have constant lanes";
  // Positive controls: a widening lane, and a lane offset of a = 0, which the rule leaves out (a −0 there
  // would give −0 or +0 by the sign of ds).
  const std::string widening =
      "<lanes><laneSection s=\"0\"><center><lane id=\"0\" type=\"none\"/></center><right>"
      "<lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0.002\" c=\"0\" d=\"0\"/></lane>"
      "<lane id=\"-2\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>"
      "</right></laneSection></lanes>";
  const RoadNetwork w = load_text(arc_road("", widening));
  EXPECT_FALSE(lane_edges_constant(w.roads[0], 0, -1)) << "lane −1 widens";
  EXPECT_FALSE(lane_edges_constant(w.roads[0], 0, -2)) << "lane −2 lies outside a widening lane";
  const RoadNetwork offset_zero = load_text(arc_road(
      "", "<lanes><laneOffset s=\"10\" a=\"0\" b=\"0\" c=\"0\" d=\"0\"/>" + test::lanes_xml().substr(7)));
  EXPECT_FALSE(lane_edges_constant(offset_zero.roads[0], 0, 1));
  const RoadNetwork offset = load_text(arc_road(
      "", "<lanes><laneOffset s=\"0\" a=\"0.5\" b=\"0\" c=\"0\" d=\"0\"/>" + test::lanes_xml().substr(7)));
  EXPECT_TRUE(lane_edges_constant(offset.roads[0], 0, 1)) << "a constant, non-zero offset";
  EXPECT_TRUE(lane_edges_constant(offset.roads[0], 0, -1));
  check_network(w, "widening");
  check_network(offset, "offset");
  EXPECT_GT(varying, 0) << "the widening lanes' edges do change";
}
