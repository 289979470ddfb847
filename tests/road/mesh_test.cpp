// Road surface, guardrail, junction and terrain meshes, and their tiles.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <sstream>

#include "clearway/road/generator.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/scene_tiles.hpp"
#include "clearway/road/xodr.hpp"
#include "road/xodr_text.hpp"

using namespace cw::road;
namespace fs = std::filesystem;

namespace {

RoadNetwork parse(const std::string& text, const char* name) {
  RoadNetwork net;
  const cw::Status st = parse_xodr(text, name, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

// Every triangle's winding normal points the way its vertex normals do (counter-clockwise from outside).
void expect_winding_matches_normals(const WorldMesh& m, const char* what) {
  int bad = 0;
  for (std::size_t t = 0; t < m.triangles(); ++t) {
    const std::uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
    const glm::dvec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    if (glm::length(n) < 1e-9) continue;  // degenerate where a lane has zero width
    const float* vn = m.vertices[a].normal;
    if (glm::dot(n, glm::dvec3(vn[0], vn[1], vn[2])) <= 0) ++bad;
  }
  EXPECT_EQ(bad, 0) << what << ": " << bad << " of " << m.triangles() << " triangles face the wrong way";
}

}  // namespace

TEST(Surface, winding_matches_normals_for_every_mesh_kind) {
  for (const std::string& text : {make_hills_xodr(), make_town_xodr(), make_highway_xodr()}) {
    const RoadNetwork net = parse(text, "gen.xodr");
    const RoadSurface s = build_road_surface(net);
    EXPECT_GT(s.road.triangles(), 0u);
    expect_winding_matches_normals(s.road, "road");
    expect_winding_matches_normals(s.shoulder, "shoulder");
    expect_winding_matches_normals(s.junction, "junction");
    expect_winding_matches_normals(s.guardrail, "guardrail");
  }
  TerrainOptions to;
  to.spacing = 8;
  const RoadNetwork hills = parse(make_hills_xodr(), "hills.xodr");
  expect_winding_matches_normals(terrain_mesh(build_heightfield(hills, to), to), "terrain");
}

// Reference: the road's own (s, t) → z (elevation and superelevation), at every road vertex, found back
// by projection; and v = s / 12 m.
TEST(Surface, vertices_follow_elevation_and_superelevation_and_v_is_s_over_12m) {
  const RoadNetwork net = parse(make_hills_xodr(), "hills.xodr");
  SurfaceOptions o;
  o.guardrails = false;
  const RoadSurface s = build_road_surface(net, o);
  const RoadLocator loc(net);
  for (std::size_t i = 0; i < s.road.positions.size(); i += 7) {
    const glm::dvec3 p = from_engine(s.road.positions[i]);
    RoadCoord c;
    ASSERT_TRUE(loc.project(p.x, p.y, p.z, c));
    EXPECT_NEAR(c.dz, 0.0, 1e-6) << "vertex " << i;
    EXPECT_NEAR(s.road.vertices[i].uv[1] * 12.0, c.s, 2e-3) << "vertex " << i;
    // u lies on its marking column's inner or outer lane edge (surface.hpp: mark_atlas_u).
    const double cu = s.road.vertices[i].uv[0] * kMarkColumns;
    const double frac = cu - std::floor(cu);
    EXPECT_TRUE(std::abs(frac - kMarkMargin) < 1e-5 || std::abs(frac - (1.0 - kMarkMargin)) < 1e-5) << frac;
  }
  // Lanes are not drawn through each other: the driving lanes of a two-lane road give two strips.
  EXPECT_GT(s.shoulder.triangles(), 0u);
  EXPECT_TRUE(s.junction.positions.empty());
}

TEST(Surface, sampling_is_finer_on_curves_than_on_straights) {
  const std::string geos = test::geometry_xml(0, 0, 0, 0, 200, "<line/>") +
                           test::geometry_xml(200, 200, 0, 0, 100, "<arc curvature=\"0.05\"/>");
  const RoadNetwork net = parse(test::road_xml(300, geos), "c.xodr");
  const std::vector<double> ss = surface_samples(net.roads[0], 0, 300, SurfaceOptions{});
  double max_straight = 0, max_curve = 0;
  for (std::size_t i = 0; i + 1 < ss.size(); ++i) {
    const double d = ss[i + 1] - ss[i];
    (ss[i] < 200 ? max_straight : max_curve) = std::max(ss[i] < 200 ? max_straight : max_curve, d);
  }
  EXPECT_NEAR(max_straight, 10.0, 1e-9);
  EXPECT_LT(max_curve, 3.0);
  EXPECT_DOUBLE_EQ(ss.front(), 0.0);
  EXPECT_DOUBLE_EQ(ss.back(), 300.0);
  EXPECT_TRUE(std::find(ss.begin(), ss.end(), 200.0) != ss.end());  // the geometry boundary is a sample
}

TEST(Surface, junctions_get_one_floor_instead_of_overlapping_connecting_lanes) {
  const RoadNetwork net = parse(make_town_xodr(), "town.xodr");
  const RoadSurface s = build_road_surface(net);
  EXPECT_GT(s.junction.triangles(), 16u * 3u);
  // No road-kind vertex lies inside a junction's square (|dx|, |dy| < 12 m − 1 cm from a centre).
  for (const glm::dvec3& e : s.road.positions) {
    const glm::dvec3 p = from_engine(e);
    const double fx = std::remainder(p.x, 120.0), fy = std::remainder(p.y, 120.0);
    EXPECT_FALSE(std::abs(fx) < 11.99 && std::abs(fy) < 11.99) << p.x << ", " << p.y;
  }
}

// Reference: the road surface z at the terrain point's projection, minus the 0.15 m sink.
TEST(Terrain, sits_just_below_the_road_and_has_hills_away_from_it) {
  const RoadNetwork net = parse(make_hills_xodr(), "hills.xodr");
  TerrainOptions o;
  o.spacing = 6.0;
  const Heightfield f = build_heightfield(net, o);
  ASSERT_GT(f.nx, 10);
  const RoadLocator loc(net, 2.0, 0.0);
  int on_road = 0;
  float lo = 1e9f, hi = -1e9f;
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) {
      const double x = f.x0 + i * f.spacing, y = f.y0 + j * f.spacing;
      RoadCoord c;
      if (loc.project(x, y, c) && c.outside == 0) {
        ++on_road;
        const double z = pose_at(net.roads[static_cast<std::size_t>(c.road)], c.s, c.t).position.z;
        EXPECT_NEAR(f.at(i, j), z - o.sink, 0.02) << x << ", " << y;
      }
      lo = std::min(lo, static_cast<float>(f.at(i, j)));
      hi = std::max(hi, static_cast<float>(f.at(i, j)));
    }
  }
  EXPECT_GT(on_road, 500);
  EXPECT_GT(hi - lo, 30.0f);
  // Deterministic in the seed, different across seeds.
  EXPECT_EQ(value_noise(3.3, 4.4, 9), value_noise(3.3, 4.4, 9));
  EXPECT_NE(value_noise(3.3, 4.4, 9), value_noise(3.3, 4.4, 10));
  for (double x = -5; x < 5; x += 0.37) {
    EXPECT_LE(std::abs(fbm(x, 0.5 * x, 1)), 1.0);
    EXPECT_NEAR(value_noise(x, 2.0, 1), value_noise(x + 1e-7, 2.0, 1), 1e-5);  // continuous
  }
}

TEST(Tiles, tiles_are_bounded_keep_every_triangle_and_place_vertices_by_origin) {
  const RoadNetwork net = parse(make_hills_xodr(), "hills.xodr");
  SceneOptions o;
  o.terrain.spacing = 8.0;
  o.tile_size = 128.0;
  const std::vector<Tile> tiles = build_scene_tiles(net, o);
  const RoadSurface s = build_road_surface(net, o.surface);
  std::size_t road_tris = 0;
  int kinds[5] = {0, 0, 0, 0, 0};
  for (const Tile& t : tiles) {
    ++kinds[static_cast<int>(t.kind)];
    if (t.kind == TileKind::road) road_tris += t.mesh.triangles();
    ASSERT_FALSE(t.bounds.empty());
    // A tile's cell is 128 m; triangles overhang it by at most their own size (≤ 12 m here).
    EXPECT_LE(t.bounds.extent().x, 128.0f + 24.0f) << to_string(t.kind);
    EXPECT_LE(t.bounds.extent().z, 128.0f + 24.0f) << to_string(t.kind);
    for (const cw::gfx::Vertex& v : t.mesh.vertices) {
      const glm::vec3 w = glm::vec3(t.origin) + glm::vec3(v.position[0], v.position[1], v.position[2]);
      cw::math::Aabb grown = t.bounds;
      grown.min -= glm::vec3(0.01f);
      grown.max += glm::vec3(0.01f);
      ASSERT_TRUE(grown.contains(w));
    }
    for (std::uint32_t idx : t.mesh.indices) ASSERT_LT(idx, t.mesh.vertices.size());
  }
  EXPECT_EQ(road_tris, s.road.triangles());
  EXPECT_GT(kinds[static_cast<int>(TileKind::road)], 20);
  EXPECT_GT(kinds[static_cast<int>(TileKind::terrain)], 20);
  EXPECT_GT(kinds[static_cast<int>(TileKind::guardrail)], 20);
}

TEST(Tiles, every_esmini_file_meshes_into_tiles) {
  const std::string dir = std::string(CW_SHARED_DATA) + "/xodr";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " is absent (../shared/data is not beside the repository)";
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".xodr") continue;
    RoadNetwork net;
    const cw::Status st = load_xodr(e.path().string(), net);
    ASSERT_TRUE(st) << st.message();
    SceneOptions o;
    o.terrain.spacing = 8.0;
    const std::vector<Tile> tiles = build_scene_tiles(net, o);
    std::size_t road = 0;
    for (const Tile& t : tiles) road += t.kind == TileKind::road ? t.mesh.triangles() : 0;
    EXPECT_GT(road, 0u) << e.path();
  }
}
