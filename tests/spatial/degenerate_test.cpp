// Degenerate input: every car at one point, coordinates at ±1e6 m, zero-size boxes, NaN and inf.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "brute_force.hpp"
#include "query_check.hpp"
#include "clearway/spatial/dynamic_tree.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"
#include "clearway/spatial/static_bvh.hpp"

using namespace cw::spatial;
using cw::Errc;
using cw::Status;
using namespace cw::spatial::test;

namespace {

void check_all_queries(const DynamicTree& tree, const std::vector<Object>& objs, SceneGen& gen, int cases) {
  for (Query q :
       {Query::frustum, Query::aabb, Query::sphere, Query::ray_closest, Query::ray_all, Query::nearest_k}) {
    int nonempty = 0;
    const std::string err = check_query(tree, objs, gen, q, cases, nonempty);
    EXPECT_TRUE(err.empty()) << err;
  }
}

}  // namespace

TEST(DynamicTreeDegenerate, all_cars_at_one_point) {
  DynamicTree tree;
  std::vector<Object> objs;
  std::vector<ProxyId> ids;
  const Aabb same{{10, 20, 0}, {14.6f, 21.8f, 1.45f}};
  for (std::uint32_t i = 0; i < 1000; ++i) {
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy(same, i, id));
    ids.push_back(id);
    objs.push_back({same, i});
    ASSERT_TRUE(tree.validate()) << tree.validate().message();
  }
  tree.refit();
  ASSERT_TRUE(tree.validate()) << tree.validate().message();
  EXPECT_LE(tree.height(), DynamicTree::height_bound(1000));
  // Ties everywhere: nearest-k must still break them by user id.
  std::vector<Nearest> near;
  tree.nearest_k({0, 0, 0}, 5, near);
  ASSERT_EQ(near.size(), 5u);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(near[i].user, i);
  const RayHit hit = tree.raycast_closest({{0, 20.5f, 0.5f}, {1, 0, 0}});
  EXPECT_EQ(hit.user, 0u);
  EXPECT_DOUBLE_EQ(hit.t, 10.0);
  SceneGen gen(21, 30, Vec3{12, 20, 0});
  check_all_queries(tree, objs, gen, 300);
  // All of them move together to another single point, then spread out.
  const Aabb other{{-500, 0, 0}, {-495.4f, 1.8f, 1.45f}};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ASSERT_TRUE(tree.move_proxy(ids[i], other));
    objs[i].box = other;
  }
  tree.refit();
  ASSERT_TRUE(tree.validate()) << tree.validate().message();
  check_all_queries(tree, objs, gen, 100);
}

TEST(DynamicTreeDegenerate, zero_size_boxes_are_found_by_touching_queries) {
  DynamicTree tree;
  std::vector<Object> objs;
  for (std::uint32_t i = 0; i < 200; ++i) {
    const float x = static_cast<float>(i % 20), y = static_cast<float>(i / 20);
    const Aabb point{{x, y, 0}, {x, y, 0}};
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy(point, i, id));
    objs.push_back({point, i});
  }
  tree.refit();
  ASSERT_TRUE(tree.validate());
  std::vector<std::uint32_t> out;
  tree.query_aabb({{3, 4, 0}, {3, 4, 0}}, out);  // a zero-size query on a zero-size box
  EXPECT_EQ(out, (std::vector<std::uint32_t>{83}));
  tree.query_sphere({{5, 5, 0}, 0.0f}, out);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{105}));
  const RayHit hit = tree.raycast_closest({{-1, 2, 0}, {1, 0, 0}});  // grazes points along y = 2
  EXPECT_EQ(hit.user, 40u);
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  SceneGen gen(22, 20, Vec3{10, 5, 0});
  check_all_queries(tree, objs, gen, 300);
  EXPECT_EQ(tree.sah_cost(), tree.sah_cost());  // finite, not NaN, with zero-area leaves
}

TEST(DynamicTreeDegenerate, coordinates_at_a_million_metres_agree_with_brute_force) {
  for (const float sign : {1.0f, -1.0f}) {
    SceneGen gen(23, 2000, Vec3{sign * 1e6f, sign * 1e6f, 0});
    DynamicTree tree;
    std::vector<Object> objs;
    std::vector<ProxyId> ids;
    for (std::uint32_t i = 0; i < 400; ++i) {
      const Aabb b = gen.box();
      ProxyId id;
      ASSERT_TRUE(tree.create_proxy(b, i, id));
      objs.push_back({b, i});
      ids.push_back(id);
    }
    // Moves of 0.01 m are below the float spacing (0.0625 m) at 1e6 m: the boxes stay put, exactly.
    for (int frame = 0; frame < 20; ++frame) {
      for (std::size_t i = 0; i < objs.size(); ++i) {
        Aabb b = objs[i].box;
        const float d = frame % 2 ? 0.7f : 0.01f;
        b.min.x += d, b.max.x += d;
        ASSERT_TRUE(tree.move_proxy(ids[i], b));
        objs[i].box = b;
      }
    }
    tree.refit();
    ASSERT_TRUE(tree.validate()) << tree.validate().message();
    check_all_queries(tree, objs, gen, 500);
  }
}

TEST(DynamicTreeDegenerate, outward_rounding_keeps_a_double_box_inside_its_float_box) {
  const double lo[3] = {1e6 + 0.03, -1e6 - 0.01, 0.1};
  const double hi[3] = {1e6 + 4.63, -1e6 + 1.79, 1.45};
  const Aabb b = outward_box(lo, hi);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(double(b.min[i]), lo[i]);
    EXPECT_GE(double(b.max[i]), hi[i]);
    EXPECT_LT(lo[i] - double(b.min[i]), 0.13) << "at most one float step (0.0625 m at 1e6 m) beyond";
    EXPECT_LT(double(b.max[i]) - hi[i], 0.13);
  }
}

TEST(DynamicTreeDegenerate, nan_and_inf_boxes_are_rejected_and_the_tree_is_unharmed) {
  SceneGen gen(24);
  DynamicTree tree;
  std::vector<Object> objs;
  std::vector<ProxyId> ids;
  for (std::uint32_t i = 0; i < 300; ++i) {
    const Aabb b = gen.box();
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy(b, i, id));
    objs.push_back({b, i});
    ids.push_back(id);
  }
  tree.refit();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();

  ProxyId none;
  Status s = tree.create_proxy({{0, 0, nan}, {1, 1, 1}}, 4242, none);
  EXPECT_EQ(s.code(), Errc::non_finite_box);
  EXPECT_NE(s.message().find("user 4242"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("min.z is NaN"), std::string::npos) << s.message();
  EXPECT_TRUE(none.is_null());

  s = tree.create_proxy({{0, 0, 0}, {inf, 1, 1}}, 4243, none);
  EXPECT_EQ(s.code(), Errc::non_finite_box);
  EXPECT_NE(s.message().find("max.x is infinite"), std::string::npos) << s.message();

  s = tree.create_proxy({{0, 0, 0}, {2e9f, 1, 1}}, 4244, none);
  EXPECT_EQ(s.code(), Errc::out_of_range);

  s = tree.create_proxy({{3, 0, 0}, {1, 1, 1}}, 4245, none);
  EXPECT_EQ(s.code(), Errc::inverted_box);
  EXPECT_NE(s.message().find("min.x"), std::string::npos) << s.message();

  // A move to a NaN box changes nothing: the car keeps its previous box.
  s = tree.move_proxy(ids[5], {{nan, 0, 0}, {1, 1, 1}});
  EXPECT_EQ(s.code(), Errc::non_finite_box);
  EXPECT_NE(s.message().find("user 5"), std::string::npos) << s.message();
  s = tree.move_proxy(ids[6], {{0, 0, 0}, {1, -inf, 1}});
  EXPECT_EQ(s.code(), Errc::non_finite_box);
  tree.refit();
  EXPECT_EQ(tree.proxy_count(), 300u);
  EXPECT_EQ(tree.box(ids[5].index), objs[5].box);
  EXPECT_EQ(tree.box(ids[6].index), objs[6].box);
  ASSERT_TRUE(tree.validate()) << tree.validate().message();
  check_all_queries(tree, objs, gen, 300);
}
