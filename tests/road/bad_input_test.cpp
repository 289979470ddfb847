// Bad input: each kind of broken file fails with an error naming the file, the line and the element, and
// 240 mutated files (byte flips, truncation, number changes, element deletion) load or fail cleanly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/surface.hpp"
#include "clearway/road/xodr.hpp"
#include "road/xodr_text.hpp"

using namespace cw::road;
namespace fs = std::filesystem;

namespace {

std::string error_of(const std::string& text) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, "bad.xodr", net);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_format) << st.message();
  EXPECT_TRUE(net.roads.empty());
  EXPECT_EQ(st.message().rfind("bad.xodr:", 0), 0u) << st.message();
  return st.message();
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

std::string good_two_geometries() {
  return test::road_xml(150, test::geometry_xml(0, 0, 0, 0, 100, "<line/>") +
                                 test::geometry_xml(100, 100, 0, 0, 50, "<arc curvature=\"0.01\"/>"));
}

}  // namespace

TEST(BadInput, well_formed_base_document_loads) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(good_two_geometries(), "good.xodr", net);
  EXPECT_TRUE(st) << st.message();
}

TEST(BadInput, malformed_xml_names_the_file_and_line) {
  std::string t = good_two_geometries();
  t.insert(t.find("<planView>") + 10, "\n<geometry s=\"0\" x=\"0\"");  // an unclosed tag on line 6
  const std::string e = error_of(t);
  EXPECT_TRUE(contains(e, "malformed XML")) << e;
  EXPECT_TRUE(contains(e, "bad.xodr:")) << e;
}

TEST(BadInput, unknown_geometry_type_names_the_element_and_line) {
  const std::string t = test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<clothoidish k=\"1\"/>"));
  const std::string e = error_of(t);
  EXPECT_TRUE(contains(e, "unknown geometry type <clothoidish>")) << e;
  EXPECT_TRUE(contains(e, "<geometry> 0 in <road> '1'")) << e;
  EXPECT_TRUE(contains(e, "bad.xodr:6:")) << e;  // the geometry is on line 6
}

TEST(BadInput, negative_length_is_refused) {
  const std::string e = error_of(test::road_xml(100, test::geometry_xml(0, 0, 0, 0, -100, "<line/>")));
  EXPECT_TRUE(contains(e, "negative length -100")) << e;
  EXPECT_TRUE(contains(e, "<geometry> 0")) << e;
  const std::string e2 = error_of(test::road_xml(-5, test::geometry_xml(0, 0, 0, 0, 5, "<line/>")));
  EXPECT_TRUE(contains(e2, "<road> '1': negative length")) << e2;
}

TEST(BadInput, discontinuous_reference_line_is_refused) {
  // The arc starts 2 cm away from where the line ends.
  const std::string t =
      test::road_xml(150, test::geometry_xml(0, 0, 0, 0, 100, "<line/>") +
                              test::geometry_xml(100, 100, 0.02, 0, 50, "<arc curvature=\"0.01\"/>"));
  const std::string e = error_of(t);
  EXPECT_TRUE(contains(e, "discontinuous reference line")) << e;
  EXPECT_TRUE(contains(e, "<geometry> 1 in <road> '1'")) << e;
  EXPECT_TRUE(contains(e, "bad.xodr:7:")) << e;
  // A heading kink of 0.01 rad.
  const std::string k = test::road_xml(150, test::geometry_xml(0, 0, 0, 0, 100, "<line/>") +
                                                test::geometry_xml(100, 100, 0, 0.01, 50, "<line/>"));
  EXPECT_TRUE(contains(error_of(k), "discontinuous reference line"));
  // Within tolerance (0.5 mm) it loads.
  RoadNetwork net;
  const std::string text = test::road_xml(150, test::geometry_xml(0, 0, 0, 0, 100, "<line/>") +
                                                   test::geometry_xml(100, 100, 0.0005, 0, 50, "<line/>"));
  const cw::Status st = parse_xodr(text, "ok.xodr", net);
  EXPECT_TRUE(st) << st.message();
}

TEST(BadInput, missing_lanes_are_refused) {
  const std::string geo = test::geometry_xml(0, 0, 0, 0, 100, "<line/>");
  EXPECT_TRUE(contains(error_of(test::road_xml(100, geo, "", "")), "missing lanes: no <lanes> element"));
  EXPECT_TRUE(
      contains(error_of(test::road_xml(100, geo, "", "<lanes></lanes>")), "missing lanes: no <laneSection>"));
  const std::string no_center =
      "<lanes><laneSection s=\"0\"><right><lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3\" "
      "b=\"0\" "
      "c=\"0\" d=\"0\"/></lane></right></laneSection></lanes>";
  const std::string e = error_of(test::road_xml(100, geo, "", no_center));
  EXPECT_TRUE(contains(e, "missing lanes: no center lane")) << e;
  EXPECT_TRUE(contains(e, "<laneSection> 0 in <road> '1'")) << e;
}

TEST(BadInput, bad_numbers_links_and_lane_ids_are_refused) {
  const std::string geo = test::geometry_xml(0, 0, 0, 0, 100, "<line/>");
  std::string t = test::road_xml(100, geo);
  t.replace(t.find("hdg=\"0\""), 7, "hdg=\"north\"");
  EXPECT_TRUE(contains(error_of(t), "attribute 'hdg' is not a finite number"));
  t = test::road_xml(100, geo);
  t.replace(
      t.find("<planView>"), 10,
      "<link><successor elementType=\"road\" elementId=\"9\" contactPoint=\"start\"/></link><planView>");
  EXPECT_TRUE(contains(error_of(t), "links to road '9', which does not exist"));
  t = test::road_xml(100, geo);
  t.replace(t.find("<lane id=\"-1\""), 13, "<lane id=\"2\"");
  EXPECT_TRUE(contains(error_of(t), "lanes in <right> must have negative ids"));
  t = test::road_xml(100, geo);
  t.replace(t.find("length=\"100\">"), 13, "length=\"1e999\">");
  EXPECT_FALSE(error_of(t).empty());
  EXPECT_TRUE(contains(error_of("<?xml version=\"1.0\"?><NotDrive/>"), "not <OpenDRIVE>"));
  RoadNetwork net;
  const cw::Status st = load_xodr("/nonexistent/road.xodr", net);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_file);
  EXPECT_TRUE(contains(st.message(), "/nonexistent/road.xodr: cannot open")) << st.message();
}

// Curvature beyond ±10 1/m, or a geometry that turns more than 1000 rad, is refused by name; before the
// bound a spiral such as this one, within every number's range, took hours to mesh.
TEST(BadInput, extreme_curvature_and_turn_are_refused_naming_the_shape) {
  std::string e = error_of(test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<arc curvature=\"1e6\"/>")));
  EXPECT_TRUE(contains(e, "<arc> of <geometry> 0 in <road> '1'")) << e;
  EXPECT_TRUE(contains(e, "curvature 1e+06 1/m is beyond ±10 1/m")) << e;
  e = error_of(test::road_xml(
      1e6, test::geometry_xml(0, 0, 0, 0, 1e6, "<spiral curvStart=\"-1e9\" curvEnd=\"1e9\"/>")));
  EXPECT_TRUE(contains(e, "<spiral> of <geometry> 0")) << e;
  EXPECT_TRUE(contains(e, "curvature -1e+09 1/m")) << e;
  // Within the curvature bound but turning 5e6 rad: k from 0 to 10 1/m over 1000 km.
  e = error_of(
      test::road_xml(1e6, test::geometry_xml(0, 0, 0, 0, 1e6, "<spiral curvStart=\"0\" curvEnd=\"10\"/>")));
  EXPECT_TRUE(contains(e, "turns 5e+06 rad over its 1e+06 m; at most 1000 rad")) << e;
  // Through zero the turn is L(a² + b²)/(2(a + b)): here 100·(100 + 1)/(2·11) ≈ 459 rad, which loads.
  RoadNetwork net;
  const cw::Status st = parse_xodr(
      test::road_xml(100, test::geometry_xml(0, 0, 0, 0, 100, "<spiral curvStart=\"-10\" curvEnd=\"1\"/>")),
      "through_zero.xodr", net);
  EXPECT_TRUE(st) << st.message();
}

// The sharpest spiral the parser accepts, far from its curvature zero (the explicit-heading branch of
// eval_spiral on every point): the network loads, projects and meshes in bounded time.
TEST(BadInput, the_sharpest_accepted_spiral_loads_and_meshes) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(
      test::road_xml(99, test::geometry_xml(0, 0, 0, 0, 99, "<spiral curvStart=\"10\" curvEnd=\"9.9\"/>")),
      "sharp.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const Geometry& g = net.roads[0].geometry[0];
  EXPECT_GT(g.sp_panel, 0.0);  // the tabulated branch is the one taken
  const RoadLocator locator(net);
  EXPECT_GE(locator.chord_count(), 495u);  // 99 m in the 0.2 m chords a 10 1/m curve needs (5 cm sagitta)
  const RefPoint mid = reference_at(net.roads[0], 50);
  RoadCoord c;
  ASSERT_TRUE(locator.project(mid.x, mid.y, c));
  EXPECT_NEAR(c.s, 50, 1e-6);
}

// Five 1000 km roads sample to 5 million chords (poly3 every metre), beyond the locator's 2^20: before
// the bound its cell-size search never ended. The chords are thinned and a projection still finds s.
TEST(BadInput, a_network_with_more_chords_than_the_cap_builds_its_locator) {
  std::string doc = "<?xml version=\"1.0\"?>\n<OpenDRIVE>\n<header revMajor=\"1\" revMinor=\"6\"/>\n";
  for (int r = 1; r <= 5; ++r) {
    doc += "<road name=\"r\" id=\"" + std::to_string(r) + "\" junction=\"-1\" length=\"1000000\"><planView>" +
           test::geometry_xml(0, 0, 100.0 * r, 0, 1e6, "<poly3 a=\"0\" b=\"0\" c=\"0\" d=\"0\"/>") +
           "</planView>" + test::lanes_xml() + "</road>\n";
  }
  doc += "</OpenDRIVE>\n";
  RoadNetwork net;
  const cw::Status st = parse_xodr(doc, "five_roads.xodr", net);
  ASSERT_TRUE(st) << st.message();
  const RoadLocator locator(net);
  EXPECT_LE(locator.chord_count(), std::size_t{1} << 20);
  EXPECT_GE(locator.chord_count(), 5u * 200000u);
  RoadCoord c;
  ASSERT_TRUE(locator.project(654321.25, 301.0, c));
  EXPECT_EQ(net.roads[static_cast<std::size_t>(c.road)].id, "3");
  EXPECT_NEAR(c.s, 654321.25, 1e-6);
  EXPECT_NEAR(c.t, 1.0, 1e-6);
}

// 240 mutations of a document with every geometry kind, profiles, links and a junction. Each must load
// or fail with an error naming the file; loaded networks must survive queries, projection and meshing
// (the sanitizer build checks memory safety).
TEST(BadInput, mutated_files_load_or_fail_cleanly) {
  const std::string geos = test::geometry_xml(0, 0, 0, 0, 50, "<line/>") +
                           test::geometry_xml(50, 50, 0, 0, 40, "<spiral curvStart=\"0\" curvEnd=\"0.02\"/>");
  RoadNetwork probe;
  cw::Status probe_st = parse_xodr(test::road_xml(90, geos), "probe.xodr", probe);
  ASSERT_TRUE(probe_st) << probe_st.message();
  const RefPoint e = reference_at(probe.roads[0], 90);
  const std::string all = geos + test::geometry_xml(90, e.x, e.y, e.hdg, 30, "<arc curvature=\"0.02\"/>");
  probe_st = parse_xodr(test::road_xml(120, all), "probe.xodr", probe);
  ASSERT_TRUE(probe_st) << probe_st.message();
  const RefPoint e2 = reference_at(probe.roads[0], 120);
  const std::string all2 =
      all + test::geometry_xml(120, e2.x, e2.y, e2.hdg, 25,
                               "<paramPoly3 aU=\"0\" bU=\"25\" cU=\"0\" dU=\"0\" aV=\"0\" bV=\"0\" cV=\"0\" "
                               "dV=\"0\" pRange=\"normalized\"/>");
  const std::string extra =
      "<elevationProfile><elevation s=\"0\" a=\"1\" b=\"0.02\" c=\"0\" d=\"0\"/><elevation s=\"60\" "
      "a=\"2.2\" b=\"0.02\" "
      "c=\"-0.0001\" d=\"0\"/></elevationProfile>"
      "<lateralProfile><superelevation s=\"0\" a=\"0\" b=\"0.001\" c=\"0\" d=\"0\"/></lateralProfile>";
  std::string base = test::road_xml(145, all2, extra);
  probe_st = parse_xodr(base, "probe.xodr", probe);
  ASSERT_TRUE(probe_st) << probe_st.message();
  // A second road and a junction referring to the first.
  const std::string second =
      "<road name=\"b\" id=\"2\" junction=\"7\" length=\"10\"><link><predecessor elementType=\"road\" "
      "elementId=\"1\" "
      "contactPoint=\"end\"/></link><planView>" +
      test::geometry_xml(0, 0, 50, 0, 10, "<poly3 a=\"0\" b=\"0\" c=\"0.01\" d=\"0\"/>") + "</planView>" +
      test::lanes_xml(3.0) +
      "</road><junction id=\"7\" name=\"j\"><connection id=\"0\" incomingRoad=\"1\" connectingRoad=\"2\" "
      "contactPoint=\"start\"><laneLink from=\"-1\" to=\"-1\"/></connection></junction>";
  base.insert(base.find("</OpenDRIVE>"), second);
  probe_st = parse_xodr(base, "probe.xodr", probe);
  ASSERT_TRUE(probe_st) << probe_st.message();

  std::mt19937 rng(4);
  int loaded = 0, failed = 0;
  for (int i = 0; i < 240; ++i) {
    std::string t = base;
    const int kind = i % 5;
    if (kind == 0) {  // flip random bytes
      for (int k = 0; k < 1 + static_cast<int>(rng() % 4); ++k)
        t[rng() % t.size()] = static_cast<char>(rng() % 256);
    } else if (kind == 1) {  // truncate
      t.resize(rng() % t.size());
    } else if (kind == 2) {  // change digits (lengths, coordinates, coefficients, ids)
      for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k) {
        for (int tries = 0; tries < 64; ++tries) {
          const std::size_t at = rng() % t.size();
          if (t[at] >= '0' && t[at] <= '9') {
            t[at] = static_cast<char>('0' + rng() % 10);
            break;
          }
        }
      }
    } else if (kind ==
               3) {  // delete one element (from a '<' to the matching '>' of its start tag or the close tag)
      std::vector<std::size_t> starts;
      for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k] == '<' && k + 1 < t.size() && t[k + 1] != '/' && t[k + 1] != '?') starts.push_back(k);
      }
      const std::size_t at = starts[rng() % starts.size()];
      const std::size_t name_end = t.find_first_of(" />", at + 1);
      const std::string name = t.substr(at + 1, name_end - at - 1);
      const std::size_t open_end = t.find('>', at);
      std::size_t end = open_end + 1;
      if (t[open_end - 1] != '/') {
        const std::size_t close = t.find("</" + name + ">", open_end);
        if (close != std::string::npos) end = close + name.size() + 3;
      }
      t.erase(at, end - at);
    } else {  // insert a large or negative number into an attribute
      std::size_t at = t.find("=\"", rng() % t.size());
      if (at == std::string::npos) at = t.find("=\"");
      const char* numbers[] = {"-", "1e300", "-1e6", "9", "nan", "1e-300", "-0"};
      t.insert(at + 2, numbers[rng() % 7]);
    }
    RoadNetwork net;
    const cw::Status st = parse_xodr(t, "m.xodr", net);
    if (st) {
      ++loaded;
      for (const Road& r : net.roads) {
        for (double s = 0; s <= r.length; s += std::max(1.0, r.length / 50)) {
          const Pose p = pose_at(r, s, 1.0);
          (void)lane_at(r, s, -1.0);
          ASSERT_TRUE(std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
                      std::isfinite(p.position.z))
              << "mutation " << i;
        }
      }
      const RoadLocator loc(net);
      RoadCoord c;
      (void)loc.project(10.0, 1.0, c);
      SurfaceOptions so;
      so.max_step = 5.0;
      (void)build_road_surface(net, so);
    } else {
      ++failed;
      EXPECT_EQ(st.message().rfind("m.xodr", 0), 0u) << "mutation " << i << ": " << st.message();
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(loaded, 0);
  EXPECT_EQ(loaded + failed, 240);
}
