#include "clearway/spatial/static_bvh.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "brute_force.hpp"
#include "query_check.hpp"

using namespace cw::spatial;
using cw::Errc;
using cw::Status;
using namespace cw::spatial::test;

namespace {

std::vector<StaticObject> to_static(const std::vector<Object>& objs) {
  std::vector<StaticObject> out;
  for (const Object& o : objs) out.push_back({o.box, o.user});
  return out;
}

void run_query_test(Query q, std::uint32_t seed) {
  SceneGen gen(seed);
  int nonempty = 0;
  constexpr int kScenes = 10, kPerScene = 1000;  // 10,000 cases over ten scenes
  for (int scene = 0; scene < kScenes; ++scene) {
    std::vector<Object> objs;
    for (std::uint32_t i = 0; i < 600; ++i) objs.push_back({gen.box(), 7 * i + 1});
    StaticBvh bvh;
    ASSERT_TRUE(bvh.build(to_static(objs)));
    ASSERT_TRUE(bvh.validate()) << bvh.validate().message();
    const std::string err = check_query(bvh, objs, gen, q, kPerScene, nonempty);
    ASSERT_TRUE(err.empty()) << err << " (scene " << scene << ")";
  }
  EXPECT_GT(nonempty, kScenes * kPerScene / 10);
}

}  // namespace

TEST(StaticBvh, frustum_query_matches_brute_force) {
  run_query_test(Query::frustum, 11);
}
TEST(StaticBvh, aabb_query_matches_brute_force) {
  run_query_test(Query::aabb, 12);
}
TEST(StaticBvh, sphere_query_matches_brute_force) {
  run_query_test(Query::sphere, 13);
}
TEST(StaticBvh, closest_ray_hit_matches_brute_force) {
  run_query_test(Query::ray_closest, 14);
}
TEST(StaticBvh, all_ray_hits_match_brute_force) {
  run_query_test(Query::ray_all, 15);
}
TEST(StaticBvh, nearest_k_matches_brute_force_in_order) {
  run_query_test(Query::nearest_k, 16);
}

TEST(StaticBvh, has_two_n_minus_one_nodes_and_one_object_per_leaf) {
  SceneGen gen(17);
  std::vector<StaticObject> objs;
  for (std::uint32_t i = 0; i < 1000; ++i) objs.push_back({gen.box(), i});
  StaticBvh bvh;
  ASSERT_TRUE(bvh.build(objs));
  EXPECT_EQ(bvh.node_count(), 1999u);
  std::vector<int> seen(1000, 0);
  for (std::uint32_t n = 0; n < bvh.node_count(); ++n) {
    if (!bvh.is_leaf(n)) continue;
    ASSERT_LT(bvh.user(n), 1000u);
    ++seen[bvh.user(n)];
    EXPECT_EQ(bvh.box(n), objs[bvh.user(n)].box) << "a leaf's box is its object's box";
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_TRUE(bvh.validate());
  EXPECT_LE(bvh.height(), 30) << "binned SAH on a random scene stays shallow";
}

TEST(StaticBvh, sah_build_beats_a_median_split_on_clustered_scenes) {
  // Two far clusters of props and one long road: SAH puts the split between the clusters.
  std::vector<StaticObject> objs;
  SceneGen gen(18, 50);
  for (std::uint32_t i = 0; i < 400; ++i) {
    Aabb b = gen.box();
    const float off = i % 2 ? 5000.0f : -5000.0f;
    b.min.x += off, b.max.x += off;
    objs.push_back({b, i});
  }
  StaticBvh bvh;
  ASSERT_TRUE(bvh.build(objs));
  ASSERT_TRUE(bvh.validate());
  // Root children hold one cluster each.
  const Aabb& l = bvh.box(bvh.child(0, 0));
  const Aabb& r = bvh.box(bvh.child(0, 1));
  EXPECT_TRUE(l.max.x < 0 || l.min.x > 0);
  EXPECT_TRUE(r.max.x < 0 || r.min.x > 0);
  EXPECT_LT(bvh.sah_cost(), 0.5 * static_cast<double>(bvh.node_count()));
}

TEST(StaticBvh, a_bad_box_fails_the_build_and_keeps_the_previous_hierarchy) {
  std::vector<StaticObject> good = {{{{0, 0, 0}, {1, 1, 1}}, 1}, {{{5, 0, 0}, {6, 1, 1}}, 2}};
  StaticBvh bvh;
  ASSERT_TRUE(bvh.build(good));
  std::vector<StaticObject> bad = good;
  bad.push_back({{{0, 0, 0}, {1, NAN, 1}}, 77});
  const Status s = bvh.build(bad);
  EXPECT_EQ(s.code(), Errc::non_finite_box);
  EXPECT_NE(s.message().find("user 77"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("max.y"), std::string::npos) << s.message();
  EXPECT_EQ(bvh.object_count(), 2u);
  EXPECT_TRUE(bvh.validate());
  std::vector<std::uint32_t> out;
  bvh.query_aabb({{-10, -10, -10}, {10, 10, 10}}, out);
  EXPECT_EQ(sorted(out), (std::vector<std::uint32_t>{1, 2}));
}

TEST(StaticBvh, empty_build_gives_an_empty_hierarchy) {
  StaticBvh bvh;
  ASSERT_TRUE(bvh.build({}));
  EXPECT_EQ(bvh.root(), kNullNode);
  EXPECT_TRUE(bvh.validate());
  std::vector<std::uint32_t> out{5};
  bvh.query_aabb({{-1, -1, -1}, {1, 1, 1}}, out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(bvh.raycast_closest({{0, 0, 0}, {1, 0, 0}}).hit());
}
