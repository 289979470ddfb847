#include "clearway/assets/lod.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "status_check.hpp"

using namespace cw::assets;
using cw::test::succeeded;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(CW_TEST_OUT_DIR) / "lod" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Weld, box_corners_merge_into_eight_vertices) {
  const MeshData box = make_box({1, 2, 3});
  ASSERT_EQ(box.vertices.size(), 24u);
  const MeshData w = weld(box, 1e-5f);
  EXPECT_EQ(w.vertices.size(), 8u);
  EXPECT_EQ(w.triangles(), 12u);
}

TEST(Weld, degenerate_triangles_are_dropped) {
  MeshData m;
  m.vertices = {
      {{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {0, 0}}, {{1e-7f, 0, 0}, {0, 0, 1}, {0, 0}}};
  m.indices = {0, 1, 2};
  EXPECT_EQ(weld(m, 1e-5f).triangles(), 0u);
}

TEST(CreaseNormals, box_keeps_hard_edges) {
  const MeshData n = with_crease_normals(weld(make_box({1, 1, 1}), 1e-5f), 45.0f);
  EXPECT_EQ(n.vertices.size(), 24u);  // each corner splits into three face normals
  for (const cw::gfx::Vertex& v : n.vertices) {
    const float ax = std::abs(v.normal[0]), ay = std::abs(v.normal[1]), az = std::abs(v.normal[2]);
    EXPECT_NEAR(std::max({ax, ay, az}), 1.0f, 1e-6f);
  }
}

TEST(CreaseNormals, sphere_normals_are_smooth_and_radial) {
  const MeshData n = with_crease_normals(weld(make_uv_sphere(2.0f, 32, 16), 1e-5f), 45.0f);
  for (const cw::gfx::Vertex& v : n.vertices) {
    const glm::vec3 radial = glm::normalize(glm::make_vec3(v.position));
    EXPECT_GT(glm::dot(radial, glm::make_vec3(v.normal)), 0.99f);
  }
}

TEST(LodChain, levels_have_the_requested_triangle_fractions) {
  const MeshData sphere = make_uv_sphere(1.0f, 96, 48);  // 9,024 triangles
  LodChain chain;
  ASSERT_TRUE(succeeded(build_lod_chain(sphere, LodOptions{}, chain)));
  ASSERT_EQ(chain.levels.size(), 4u);
  EXPECT_EQ(chain.levels[0].triangles(), sphere.triangles());
  const float expected[3] = {0.5f, 0.25f, 0.10f};
  for (int l = 1; l <= 3; ++l) {
    const float ratio =
        static_cast<float>(chain.levels[static_cast<std::size_t>(l)].triangles()) / sphere.triangles();
    EXPECT_NEAR(ratio, expected[l - 1], 0.01f) << "level " << l;
  }
}

TEST(LodChain, decimated_surface_stays_close_to_the_sphere) {
  const MeshData sphere = make_uv_sphere(1.0f, 96, 48);
  LodChain chain;
  ASSERT_TRUE(succeeded(build_lod_chain(sphere, LodOptions{}, chain)));
  // Quadric collapses place vertices near the original surface: within 1% of the radius for LOD1 and
  // 3% for LOD3 (10% of the triangles).
  const float tolerance[4] = {1e-5f, 0.01f, 0.02f, 0.03f};
  for (std::size_t l = 0; l < chain.levels.size(); ++l) {
    float worst = 0.0f;
    for (const cw::gfx::Vertex& v : chain.levels[l].vertices) {
      worst = std::max(worst, std::abs(glm::length(glm::make_vec3(v.position)) - 1.0f));
    }
    EXPECT_LT(worst, tolerance[l]) << "level " << l;
    for (std::uint32_t i : chain.levels[l].indices) ASSERT_LT(i, chain.levels[l].vertices.size());
  }
}

TEST(LodChain, bad_ratio_is_an_error) {
  LodOptions o;
  o.ratios = {0.5f, 1.5f};
  LodChain chain;
  const cw::Status st = build_lod_chain(make_uv_sphere(1, 16, 8), o, chain);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_value);
  EXPECT_NE(st.message().find("not in (0, 1)"), std::string::npos) << st.message();
}

TEST(LodCache, second_request_is_served_from_disk_with_identical_levels) {
  const fs::path dir = fresh_dir("hit");
  const MeshData sphere = make_uv_sphere(1.0f, 48, 24);
  LodChain a, b;
  bool from_cache = true;
  ASSERT_TRUE(succeeded(lod_chain_cached(sphere, LodOptions{}, dir, a, from_cache)));
  EXPECT_FALSE(from_cache);
  ASSERT_TRUE(succeeded(lod_chain_cached(sphere, LodOptions{}, dir, b, from_cache)));
  EXPECT_TRUE(from_cache);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    EXPECT_EQ(a.levels[l].indices, b.levels[l].indices);
    ASSERT_EQ(a.levels[l].vertices.size(), b.levels[l].vertices.size());
    EXPECT_EQ(std::memcmp(a.levels[l].vertices.data(), b.levels[l].vertices.data(),
                          a.levels[l].vertices.size() * sizeof(cw::gfx::Vertex)),
              0);
  }
  EXPECT_EQ(a.error_m, b.error_m);  // each level's deviation travels with it
}

TEST(LodCache, corrupt_cache_file_is_rebuilt_not_an_error) {
  const fs::path dir = fresh_dir("corrupt");
  const MeshData sphere = make_uv_sphere(1.0f, 32, 16);
  LodChain chain;
  bool from_cache = false;
  ASSERT_TRUE(succeeded(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache)));
  for (const auto& entry : fs::directory_iterator(dir)) {
    fs::resize_file(entry.path(), fs::file_size(entry.path()) / 2);  // truncate every cache file
  }
  ASSERT_TRUE(succeeded(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache)));
  EXPECT_FALSE(from_cache);
  EXPECT_EQ(chain.levels.size(), 4u);
  ASSERT_TRUE(succeeded(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache)));
  EXPECT_TRUE(from_cache);  // the rebuilt file is good again
}

TEST(LodCache, different_source_or_options_do_not_share_an_entry) {
  const fs::path dir = fresh_dir("keys");
  LodChain chain;
  bool from_cache = false;
  ASSERT_TRUE(
      succeeded(lod_chain_cached(make_uv_sphere(1.0f, 32, 16), LodOptions{}, dir, chain, from_cache)));
  ASSERT_TRUE(
      succeeded(lod_chain_cached(make_uv_sphere(1.1f, 32, 16), LodOptions{}, dir, chain, from_cache)));
  EXPECT_FALSE(from_cache);
  LodOptions o;
  o.ratios = {0.5f};
  ASSERT_TRUE(succeeded(lod_chain_cached(make_uv_sphere(1.0f, 32, 16), o, dir, chain, from_cache)));
  EXPECT_FALSE(from_cache);
  EXPECT_EQ(chain.levels.size(), 2u);
}

TEST(LodSelector, picks_levels_by_projected_size_with_hysteresis) {
  LodSelector s;  // thresholds 160, 70, 28 px, hysteresis 15%
  EXPECT_EQ(s.select(0, 500.0f), 0u);
  EXPECT_EQ(s.select(0, 100.0f), 1u);
  EXPECT_EQ(s.select(0, 10.0f), 3u);
  // Near the 160 px threshold: from LOD0 it takes < 136 px to go coarser, from LOD1 > 184 px to go finer.
  EXPECT_EQ(s.select(0, 150.0f), 0u);
  EXPECT_EQ(s.select(0, 135.0f), 1u);
  EXPECT_EQ(s.select(1, 170.0f), 1u);
  EXPECT_EQ(s.select(1, 185.0f), 0u);
  // A size that wobbles around a threshold does not flicker.
  std::uint32_t level = 0, changes = 0;
  for (int i = 0; i < 100; ++i) {
    const std::uint32_t next = s.select(level, 160.0f + ((i % 2) ? 10.0f : -10.0f));
    changes += next != level;
    level = next;
  }
  EXPECT_EQ(changes, 0u);
}

TEST(LodSelector, projected_diameter_follows_the_pinhole_formula) {
  // A 2 m sphere (r = 1) at 10 m, 90° vertical field of view, 720 px tall: 2/10 · 360 / tan 45° = 72 px.
  EXPECT_NEAR(projected_diameter_px(1.0f, 10.0f, std::numbers::pi_v<float> / 2.0f, 720), 72.0f, 1e-3f);
}

namespace {
// A flat n × n grid of 1 m cells in the xz plane at height y, facing +y.
MeshData flat_grid(int n, float y) {
  MeshData m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.push_back({{static_cast<float>(i), y, static_cast<float>(j)}, {0, 1, 0}, {0, 0}});
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.indices.insert(m.indices.end(),
                       {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
  return m;
}

glm::dvec3 corner(const MeshData& m, std::size_t t, int k) {
  return glm::dvec3(glm::make_vec3(m.vertices[m.indices[3 * t + static_cast<std::size_t>(k)]].position));
}

// Positions (rounded to 1e-5 m) of the vertices on edges that only one triangle uses.
std::set<std::tuple<long, long, long>> boundary_positions(const MeshData& m) {
  const MeshData w = weld(m, 1e-5f);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t t = 0; t < w.triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = w.indices[3 * t + static_cast<std::size_t>(k)],
                    b = w.indices[3 * t + static_cast<std::size_t>((k + 1) % 3)];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::set<std::tuple<long, long, long>> out;
  for (const auto& [e, n] : uses) {
    if (n != 1) continue;
    for (std::uint32_t v : {e.first, e.second}) {
      const float* p = w.vertices[v].position;
      out.insert({std::lround(p[0] * 1e5), std::lround(p[1] * 1e5), std::lround(p[2] * 1e5)});
    }
  }
  return out;
}
}  // namespace

TEST(ClosestPoint, no_point_of_the_triangle_is_nearer) {
  // The defining property of the closest point q of a triangle T to p: q ∈ T and |p − x| ≥ |p − q| for
  // every x ∈ T. Checked on random triangles, points and barycentric samples.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0), w(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const glm::dvec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const glm::dvec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const glm::dvec3 q = closest_point_on_triangle(p, a, b, c);
    // q in the triangle: on its plane, with barycentric coordinates in [0, 1].
    const glm::dvec3 n = glm::cross(b - a, c - a);
    if (glm::length(n) < 1e-3) continue;  // nearly degenerate: the barycentric check below would be ill-posed
    ASSERT_NEAR(glm::dot(q - a, n) / glm::length(n), 0.0, 1e-9);
    const double area = glm::dot(n, n);
    const double wb = glm::dot(glm::cross(q - a, c - a), n) / area,
                 wc = glm::dot(glm::cross(b - a, q - a), n) / area;
    ASSERT_GE(wb, -1e-9);
    ASSERT_GE(wc, -1e-9);
    ASSERT_LE(wb + wc, 1.0 + 1e-9);
    const double dq = glm::length(p - q);
    for (int s = 0; s < 50; ++s) {
      double r1 = w(rng), r2 = w(rng);
      if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;
      ASSERT_GE(glm::length(p - (a + r1 * (b - a) + r2 * (c - a))), dq - 1e-12) << "trial " << trial;
    }
  }
}

TEST(SurfaceDistance, grid_search_equals_brute_force) {
  // Random triangle soups (small and long thin triangles) against random points inside and outside their
  // bounds: the grid must find exactly the brute-force minimum over all triangles.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 10.0f), s(-0.6f, 0.6f);
  for (int soup = 0; soup < 4; ++soup) {
    MeshData m;
    for (int t = 0; t < 300; ++t) {
      const glm::vec3 a(u(rng), u(rng) * 0.3f, u(rng));
      const float stretch = t % 10 == 0 ? 8.0f : 1.0f;
      for (const glm::vec3& p : {a, a + glm::vec3(s(rng) * stretch, s(rng), s(rng)),
                                 a + glm::vec3(s(rng), s(rng), s(rng) * stretch)}) {
        m.indices.push_back(static_cast<std::uint32_t>(m.vertices.size()));
        m.vertices.push_back({{p.x, p.y, p.z}, {0, 1, 0}, {0, 0}});
      }
    }
    const SurfaceDistance grid(m);
    std::uniform_real_distribution<double> q(-5.0, 15.0);
    for (int k = 0; k < 400; ++k) {
      const glm::dvec3 p(q(rng), q(rng) * 0.5, q(rng));
      double best = 1e300;
      for (std::size_t t = 0; t < m.triangles(); ++t)
        best = std::min(best, glm::length(p - closest_point_on_triangle(p, corner(m, t, 0), corner(m, t, 1),
                                                                        corner(m, t, 2))));
      ASSERT_NEAR(grid.distance(p), best, 1e-12) << "soup " << soup << " point " << k;
    }
  }
  EXPECT_TRUE(std::isinf(SurfaceDistance(MeshData{}).distance(glm::dvec3(0.0))));
}

TEST(SurfaceDeviation, is_zero_for_the_same_surface_and_the_offset_for_a_parallel_one) {
  const MeshData a = flat_grid(16, 0.0f);
  EXPECT_NEAR(surface_deviation(a, a), 0.0, 1e-12);  // centroids and midpoints round at 1e-15 m
  // Two parallel 16 m squares 0.25 m apart: every sample is 0.25 m from the other (Hausdorff distance).
  EXPECT_NEAR(surface_deviation(a, flat_grid(16, 0.25f)), 0.25, 1e-6);
  // The same square triangulated twice as finely: the same surface.
  MeshData fine = flat_grid(32, 0.0f);
  for (auto& v : fine.vertices) v.position[0] *= 0.5f, v.position[2] *= 0.5f;
  EXPECT_NEAR(surface_deviation(a, fine), 0.0, 1e-6);
  // One vertex raised by h: the raised vertex is h from the flat square (and nothing is farther).
  MeshData bump = a;
  bump.vertices[8 * 17 + 8].position[1] = 0.4f;
  EXPECT_NEAR(surface_deviation(a, bump), 0.4, 1e-6);
  EXPECT_TRUE(std::isinf(surface_deviation(a, MeshData{})));
}

TEST(LodChain, level_errors_are_the_measured_deviations_and_grow) {
  const MeshData sphere = make_uv_sphere(1.0f, 96, 48);
  LodChain chain;
  ASSERT_TRUE(succeeded(build_lod_chain(sphere, LodOptions{}, chain)));
  ASSERT_EQ(chain.error_m.size(), chain.levels.size());
  EXPECT_EQ(chain.error_m[0], 0.0f);
  for (std::size_t l = 1; l < chain.levels.size(); ++l) {
    EXPECT_GE(chain.error_m[l], chain.error_m[l - 1]);
    EXPECT_GT(chain.error_m[l], 0.0f) << "level " << l;
    EXPECT_GE(chain.error_m[l], static_cast<float>(surface_deviation(sphere, chain.levels[l])) - 1e-7f);
    EXPECT_LT(chain.error_m[l], 0.03f) << "level " << l;  // as in decimated_surface_stays_close_to_the_sphere
  }
}

TEST(LodChain, open_boundaries_keep_every_vertex) {
  // A hemisphere's rim (the boundary where, in a model, another part would join) is kept vertex for
  // vertex at every level, so two parts decimated separately still meet without a crack.
  const MeshData sphere = make_uv_sphere(1.0f, 64, 32);
  MeshData dome;
  dome.vertices = sphere.vertices;
  for (std::size_t t = 0; t < sphere.triangles(); ++t) {
    if (corner(sphere, t, 0).y + corner(sphere, t, 1).y + corner(sphere, t, 2).y > 0.0)
      dome.indices.insert(dome.indices.end(), sphere.indices.begin() + static_cast<long>(3 * t),
                          sphere.indices.begin() + static_cast<long>(3 * t + 3));
  }
  const auto rim = boundary_positions(dome);
  ASSERT_EQ(rim.size(), 64u);
  LodChain chain;
  ASSERT_TRUE(succeeded(build_lod_chain(dome, LodOptions{}, chain)));
  for (std::size_t l = 1; l < chain.levels.size(); ++l) {
    EXPECT_LT(chain.levels[l].triangles(), dome.triangles());
    EXPECT_EQ(boundary_positions(chain.levels[l]), rim) << "level " << l;
  }
}

TEST(LodSelector, picks_the_coarsest_level_within_the_error_tolerance_with_hysteresis) {
  LodSelector s;                                       // tolerance 1 px, hysteresis 15%
  const float near_px[4] = {0.0f, 2.0f, 5.0f, 20.0f};  // every coarser level is visibly off
  const float mid_px[4] = {0.0f, 0.1f, 0.7f, 3.0f};    // level 2 is within 0.85 px
  const float far_px[4] = {0.0f, 0.01f, 0.05f, 0.2f};  // everything is
  EXPECT_EQ(s.select_by_error(0, near_px), 0u);
  EXPECT_EQ(s.select_by_error(3, near_px), 0u);
  EXPECT_EQ(s.select_by_error(0, mid_px), 2u);
  EXPECT_EQ(s.select_by_error(3, mid_px), 2u);
  EXPECT_EQ(s.select_by_error(0, far_px), 3u);
  // In the band (0.85 .. 1.15 px) the current level stays: level 2 at 1.1 px neither drops nor is taken.
  const float band_px[4] = {0.0f, 0.2f, 1.1f, 4.0f};
  EXPECT_EQ(s.select_by_error(2, band_px), 2u);
  EXPECT_EQ(s.select_by_error(1, band_px), 1u);
  const float over_px[4] = {0.0f, 0.2f, 1.2f, 4.0f};
  EXPECT_EQ(s.select_by_error(2, over_px), 1u);
  EXPECT_EQ(s.select_by_error(5, std::span<const float>()), 0u);
}
