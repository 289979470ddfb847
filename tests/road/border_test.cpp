// Lane <border> records (OpenDRIVE 1.6 §9.5.2): a lane's outer edge given as t(ds) from the centre lane
// instead of a width. Checked against the polynomials written in the file: every lane edge the queries
// report equals the border evaluated by hand (plus the lane offset), to 1e-9 m, across record starts on
// either side; widths win over borders in a lane that has both; mixing the two on one side is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"
#include "xodr_text.hpp"

namespace cw::road {
namespace {

std::string with_lanes(const std::string& sections, const std::string& offset = "") {
  return test::road_xml(200.0, test::geometry_xml(0, 0, 0, 0, 200.0, "<line/>"), offset,
                        "<lanes>" + sections + "</lanes>\n");
}

// Lane 1: 3.0 + 0.002·s² (left); lane −1: −3.5; lane −2: −7 − 0.01·s, then from s = 80 (sOffset 80)
// −8.2 + 0.0001·(s − 80)².
const char* kBorders =
    "<laneSection s=\"0\">"
    "<left><lane id=\"1\" type=\"driving\"><border sOffset=\"0\" a=\"3.0\" b=\"0\" c=\"0.002\" "
    "d=\"0\"/></lane></left>"
    "<center><lane id=\"0\" type=\"none\"/></center>"
    "<right><lane id=\"-1\" type=\"driving\"><border sOffset=\"0\" a=\"-3.5\" b=\"0\" c=\"0\" "
    "d=\"0\"/></lane>"
    "<lane id=\"-2\" type=\"shoulder\"><border sOffset=\"0\" a=\"-7\" b=\"-0.01\" c=\"0\" d=\"0\"/>"
    "<border sOffset=\"80\" a=\"-8.2\" b=\"0\" c=\"0.0001\" d=\"0\"/></lane></right>"
    "</laneSection>";

double lane1(double s) {
  return 3.0 + 0.002 * s * s;
}
double lane_m2(double s) {
  return s < 80.0 ? -7.0 - 0.01 * s : -8.2 + 0.0001 * (s - 80.0) * (s - 80.0);
}

}  // namespace

TEST(LaneBorder, edges_follow_the_border_polynomials_across_record_starts) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(with_lanes(kBorders), "borders.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const Road& r = net.roads[0];
  for (double s = 0.0; s <= 200.0; s += 2.5) {
    double ti = 0, to = 0;
    ASSERT_TRUE(lane_edges(r, 0, 1, s, ti, to));
    EXPECT_NEAR(ti, 0.0, 1e-9) << "s " << s;
    EXPECT_NEAR(to, lane1(s), 1e-9) << "s " << s;
    ASSERT_TRUE(lane_edges(r, 0, -1, s, ti, to));
    EXPECT_NEAR(to, -3.5, 1e-9) << "s " << s;
    ASSERT_TRUE(lane_edges(r, 0, -2, s, ti, to));
    EXPECT_NEAR(ti, -3.5, 1e-9) << "s " << s;
    EXPECT_NEAR(to, lane_m2(s), 1e-9) << "s " << s;
    EXPECT_NEAR(lane_width(r.sections[0].right[1], s), -3.5 - lane_m2(s), 1e-9) << "s " << s;
  }
}

TEST(LaneBorder, the_lane_offset_moves_bordered_lanes_as_it_moves_widths) {
  RoadNetwork net;
  cw::Status st = parse_xodr(with_lanes(kBorders, ""), "a.xodr", net);
  ASSERT_TRUE(st) << st.message();
  RoadNetwork shifted;
  const std::string offset_lanes =
      std::string("<laneOffset s=\"0\" a=\"0.5\" b=\"0\" c=\"0\" d=\"0\"/>") + kBorders;
  st = parse_xodr(with_lanes(offset_lanes), "b.xodr", shifted);
  ASSERT_TRUE(st) << st.message();
  for (double s = 0.0; s <= 200.0; s += 10.0) {
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    ASSERT_TRUE(lane_edges(net.roads[0], 0, -2, s, a0, a1));
    ASSERT_TRUE(lane_edges(shifted.roads[0], 0, -2, s, b0, b1));
    EXPECT_NEAR(b0 - a0, 0.5, 1e-9);
    EXPECT_NEAR(b1 - a1, 0.5, 1e-9);
  }
}

TEST(LaneBorder, widths_win_in_a_lane_with_both_and_mixing_on_one_side_is_refused) {
  RoadNetwork net;
  const char* both =
      "<laneSection s=\"0\"><center><lane id=\"0\" type=\"none\"/></center>"
      "<right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.25\" b=\"0\" c=\"0\" d=\"0\"/>"
      "<border sOffset=\"0\" a=\"-9\" b=\"0\" c=\"0\" d=\"0\"/></lane></right></laneSection>";
  cw::Status st = parse_xodr(with_lanes(both), "both.xodr", net);
  ASSERT_TRUE(st) << st.message();
  double ti = 0, to = 0;
  ASSERT_TRUE(lane_edges(net.roads[0], 0, -1, 50.0, ti, to));
  EXPECT_NEAR(to, -3.25, 1e-12) << "the <width> record, as the standard requires";

  const char* mixed =
      "<laneSection s=\"0\"><center><lane id=\"0\" type=\"none\"/></center>"
      "<right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.25\" b=\"0\" c=\"0\" "
      "d=\"0\"/></lane>"
      "<lane id=\"-2\" type=\"driving\"><border sOffset=\"0\" a=\"-7\" b=\"0\" c=\"0\" d=\"0\"/></lane>"
      "</right></laneSection>";
  st = parse_xodr(with_lanes(mixed), "mixed.xodr", net);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_format);
  const std::string& error = st.message();
  EXPECT_NE(error.find("mixed.xodr"), std::string::npos) << error;
  EXPECT_NE(error.find("<lane> -2"), std::string::npos) << error;
  EXPECT_NE(error.find("not supported"), std::string::npos) << error;
}

}  // namespace cw::road
