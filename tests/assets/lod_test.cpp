#include "assets/lod.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

using namespace cw::assets;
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
  std::string error;
  ASSERT_TRUE(build_lod_chain(sphere, LodOptions{}, chain, error)) << error;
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
  std::string error;
  ASSERT_TRUE(build_lod_chain(sphere, LodOptions{}, chain, error)) << error;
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
  std::string error;
  EXPECT_FALSE(build_lod_chain(make_uv_sphere(1, 16, 8), o, chain, error));
  EXPECT_NE(error.find("not in (0, 1)"), std::string::npos) << error;
}

TEST(LodCache, second_request_is_served_from_disk_with_identical_levels) {
  const fs::path dir = fresh_dir("hit");
  const MeshData sphere = make_uv_sphere(1.0f, 48, 24);
  LodChain a, b;
  bool from_cache = true;
  std::string error;
  ASSERT_TRUE(lod_chain_cached(sphere, LodOptions{}, dir, a, from_cache, error)) << error;
  EXPECT_FALSE(from_cache);
  ASSERT_TRUE(lod_chain_cached(sphere, LodOptions{}, dir, b, from_cache, error)) << error;
  EXPECT_TRUE(from_cache);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    EXPECT_EQ(a.levels[l].indices, b.levels[l].indices);
    ASSERT_EQ(a.levels[l].vertices.size(), b.levels[l].vertices.size());
    EXPECT_EQ(std::memcmp(a.levels[l].vertices.data(), b.levels[l].vertices.data(),
                          a.levels[l].vertices.size() * sizeof(cw::gfx::Vertex)),
              0);
  }
}

TEST(LodCache, corrupt_cache_file_is_rebuilt_not_an_error) {
  const fs::path dir = fresh_dir("corrupt");
  const MeshData sphere = make_uv_sphere(1.0f, 32, 16);
  LodChain chain;
  bool from_cache = false;
  std::string error;
  ASSERT_TRUE(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache, error)) << error;
  for (const auto& entry : fs::directory_iterator(dir)) {
    fs::resize_file(entry.path(), fs::file_size(entry.path()) / 2);  // truncate every cache file
  }
  ASSERT_TRUE(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache, error)) << error;
  EXPECT_FALSE(from_cache);
  EXPECT_EQ(chain.levels.size(), 4u);
  ASSERT_TRUE(lod_chain_cached(sphere, LodOptions{}, dir, chain, from_cache, error)) << error;
  EXPECT_TRUE(from_cache);  // the rebuilt file is good again
}

TEST(LodCache, different_source_or_options_do_not_share_an_entry) {
  const fs::path dir = fresh_dir("keys");
  LodChain chain;
  bool from_cache = false;
  std::string error;
  ASSERT_TRUE(lod_chain_cached(make_uv_sphere(1.0f, 32, 16), LodOptions{}, dir, chain, from_cache, error));
  ASSERT_TRUE(lod_chain_cached(make_uv_sphere(1.1f, 32, 16), LodOptions{}, dir, chain, from_cache, error));
  EXPECT_FALSE(from_cache);
  LodOptions o;
  o.ratios = {0.5f};
  ASSERT_TRUE(lod_chain_cached(make_uv_sphere(1.0f, 32, 16), o, dir, chain, from_cache, error));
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
  EXPECT_NEAR(projected_diameter_px(1.0f, 10.0f, 3.14159265f / 2.0f, 720), 72.0f, 1e-3f);
}
