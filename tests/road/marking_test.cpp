// Lane markings (OpenDRIVE 1.6 §9.6 <roadMark>), drawn from the road texture's atlas (road/surface.hpp):
// the types read from the esmini files; the usual markings for roads without any; a mark that changes
// at its sOffset changes the lane's atlas column on a cross-section at exactly that s; and the atlas
// itself paints solid lines along all of v and broken ones along 4 m of each 12 m.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "clearway/road/generator.hpp"
#include "clearway/road/surface.hpp"
#include "clearway/road/xodr.hpp"
#include "xodr_text.hpp"

namespace cw::road {
namespace {

// Which (inner, outer) column the vertex's u falls in.
int column_of(float u) {
  return static_cast<int>(std::floor(u * kMarkColumns));
}
constexpr int col(MarkType inner, MarkType outer) {
  return static_cast<int>(inner) * 3 + static_cast<int>(outer);
}

}  // namespace

TEST(Markings, types_are_read_from_the_esmini_files) {
  const std::string path = std::string(CW_SHARED_DATA) + "/xodr/straight_500m.xodr";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared data at " << path;
  RoadNetwork net;
  const cw::Status st = load_xodr(path, net);
  ASSERT_TRUE(st) << st.message();
  const Road& r = net.roads[0];
  EXPECT_TRUE(r.has_marks);
  const LaneSection& sec = r.sections[0];
  ASSERT_FALSE(sec.center.marks.empty());
  EXPECT_EQ(sec.center.marks[0].type, MarkType::broken) << "the centre line between the two directions";
  ASSERT_FALSE(sec.right.empty());
  ASSERT_FALSE(sec.right[0].marks.empty());
  EXPECT_EQ(sec.right[0].marks[0].type, MarkType::solid) << "the outer edge line";
  EXPECT_EQ(mark_type_from_string("solid solid"), MarkType::solid);
  EXPECT_EQ(mark_type_from_string("botts dots"), MarkType::broken);
  EXPECT_EQ(mark_type_from_string("grass"), MarkType::none);
}

TEST(Markings, roads_without_marks_get_a_solid_centre_and_edge_and_broken_lines_between_lanes) {
  // Two driving lanes on the right (−1, −2) and one on the left.
  const std::string lanes =
      "<lanes><laneSection s=\"0\">"
      "<left><lane id=\"1\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" "
      "d=\"0\"/></lane></left>"
      "<center><lane id=\"0\" type=\"none\"/></center>"
      "<right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" "
      "d=\"0\"/></lane>"
      "<lane id=\"-2\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>"
      "<lane id=\"-3\" type=\"shoulder\"><width sOffset=\"0\" a=\"2\" b=\"0\" c=\"0\" "
      "d=\"0\"/></lane></right>"
      "</laneSection></lanes>";
  RoadNetwork net;
  const std::string text = test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<line/>"), "", lanes);
  const Status st = parse_xodr(text, "a.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const Road& r = net.roads[0];
  EXPECT_FALSE(r.has_marks);
  const LaneSection& sec = r.sections[0];
  MarkType in{}, out{};
  lane_marks_at(r, sec, *sec.lane(-1), 50, in, out);
  EXPECT_EQ(in, MarkType::solid);
  EXPECT_EQ(out, MarkType::broken);
  lane_marks_at(r, sec, *sec.lane(-2), 50, in, out);
  EXPECT_EQ(in, MarkType::none);
  EXPECT_EQ(out, MarkType::solid);
  lane_marks_at(r, sec, *sec.lane(-3), 50, in, out);
  EXPECT_EQ(out, MarkType::none) << "shoulders are not marked";
  lane_marks_at(r, sec, *sec.lane(1), 50, in, out);
  EXPECT_EQ(in, MarkType::solid);
  EXPECT_EQ(out, MarkType::solid);
}

TEST(Markings, a_mark_changing_at_its_s_offset_changes_the_column_on_a_cross_section_there) {
  // Lane −1: broken from 0, solid from s = 37.5 (not a multiple of the 10 m sampling).
  const std::string lanes =
      "<lanes><laneSection s=\"0\">"
      "<center><lane id=\"0\" type=\"none\"><roadMark sOffset=\"0\" type=\"solid\"/></lane></center>"
      "<right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/>"
      "<roadMark sOffset=\"0\" type=\"broken\"/><roadMark sOffset=\"37.5\" type=\"solid\"/></lane></right>"
      "</laneSection></lanes>";
  RoadNetwork net;
  const std::string text = test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<line/>"), "", lanes);
  const Status st = parse_xodr(text, "b.xodr", net);
  ASSERT_TRUE(st) << st.message();
  SurfaceOptions o;
  o.guardrails = false;
  const RoadSurface surf = build_road_surface(net, o);
  std::set<int> before, after;
  bool sample_at_change = false;
  for (std::size_t i = 0; i < surf.road.vertices.size(); ++i) {
    const double s = surf.road.vertices[i].uv[1] * 12.0;
    sample_at_change = sample_at_change || std::abs(s - 37.5) < 1e-4;
    if (s < 37.5 - 1e-4) before.insert(column_of(surf.road.vertices[i].uv[0]));
    if (s > 37.5 + 1e-4) after.insert(column_of(surf.road.vertices[i].uv[0]));
  }
  EXPECT_TRUE(sample_at_change);
  EXPECT_EQ(before, (std::set<int>{col(MarkType::solid, MarkType::broken)}));
  EXPECT_EQ(after, (std::set<int>{col(MarkType::solid, MarkType::solid)}));
}

TEST(Markings, the_atlas_paints_solid_along_all_of_v_and_broken_along_a_third) {
  constexpr int w = 64, h = 96;
  const std::vector<std::uint8_t> px = lane_marking_texture(w, h);
  ASSERT_EQ(px.size(), static_cast<std::size_t>(w * kMarkColumns * h * 4));
  // Painted rows at the outer edge (x just inside the margin) and the inner edge of a column.
  auto rows_painted = [&](int column, bool outer_edge) {
    const int x = column * w + (outer_edge ? w - 3 : 2);
    int n = 0;
    for (int y = 0; y < h; ++y)
      n += px[(static_cast<std::size_t>(y) * w * kMarkColumns + x) * 4] > 200 ? 1 : 0;
    return n;
  };
  EXPECT_EQ(rows_painted(col(MarkType::none, MarkType::solid), true), h);
  EXPECT_EQ(rows_painted(col(MarkType::none, MarkType::broken), true), h / 3);
  EXPECT_EQ(rows_painted(col(MarkType::none, MarkType::none), true), 0);
  EXPECT_EQ(rows_painted(col(MarkType::solid, MarkType::none), false), h);
  EXPECT_EQ(rows_painted(col(MarkType::broken, MarkType::none), false), h / 3);
  EXPECT_EQ(rows_painted(col(MarkType::none, MarkType::solid), false), 0);
  // The middle of a lane is asphalt in every column.
  for (int c = 0; c < kMarkColumns; ++c) {
    const std::size_t i = (static_cast<std::size_t>(h / 2) * w * kMarkColumns + c * w + w / 2) * 4;
    EXPECT_LT(px[i], 100) << "column " << c;
  }
}

}  // namespace cw::road
