#include "clearway/spatial/scene_hierarchy.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "brute_force.hpp"
#include "query_check.hpp"

using namespace cw::spatial;
using namespace cw::spatial::test;

namespace {

// Half the objects static, half moving.
struct Scene {
  SceneHierarchy h;
  std::vector<Object> objs;  // static first, then cars
  std::vector<ProxyId> cars;
  std::size_t statics = 0;

  void build(SceneGen& gen, std::uint32_t n_static, std::uint32_t n_cars) {
    std::vector<StaticObject> st;
    for (std::uint32_t i = 0; i < n_static; ++i) {
      st.push_back({gen.box(), 2 * i});
      objs.push_back({st.back().box, st.back().user});
    }
    ASSERT_TRUE(h.build_static(st));
    statics = objs.size();
    for (std::uint32_t i = 0; i < n_cars; ++i) {
      const Aabb b = gen.box();
      ProxyId id;
      ASSERT_TRUE(h.dynamic().create_proxy(b, 2 * i + 1, id));
      cars.push_back(id);
      objs.push_back({b, 2 * i + 1});
    }
    h.refit();
  }
  void move_cars(SceneGen& gen) {
    for (std::size_t i = 0; i < cars.size(); ++i) {
      Aabb& b = objs[statics + i].box;
      const float d = gen.uniform(-4, 4);
      b.min.y += d, b.max.y += d;
      ASSERT_TRUE(h.dynamic().move_proxy(cars[i], b));
    }
    h.refit();
  }
};

void run_query_test(Query q, std::uint32_t seed) {
  SceneGen gen(seed);
  Scene s;
  s.build(gen, 300, 300);
  int nonempty = 0;
  for (int round = 0; round < 10; ++round) {  // 10,000 cases
    ASSERT_TRUE(s.h.validate()) << s.h.validate().message();
    const std::string err = check_query(s.h, s.objs, gen, q, 1000, nonempty);
    ASSERT_TRUE(err.empty()) << err << " (round " << round << ")";
    s.move_cars(gen);
  }
  EXPECT_GT(nonempty, 1000);
}

// Walks the hierarchy from the root the way visibility will.
struct Walk {
  std::map<std::uint32_t, Aabb> leaves;  // user → box
  std::vector<NodeId> nodes;
  std::string error;
};
Walk walk(const SceneHierarchy& h) {
  Walk w;
  std::vector<NodeId> stack{h.root()};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    w.nodes.push_back(n);
    if (n >= h.node_capacity()) w.error = "node id beyond node_capacity()";
    const Children c = h.children(n);
    if (h.is_leaf(n)) {
      if (c.count != 0) w.error = "a leaf with children";
      if (!w.leaves.emplace(h.user(n), h.box(n)).second) w.error = "a user reached twice";
      continue;
    }
    if (n != h.root() && c.count != 2) w.error = "an internal node without two children";
    if (c.count > 0) {
      Aabb u = h.box(c.ids[0]);
      for (NodeId k : c) u = merge(u, h.box(k));
      if (!(u == h.box(n))) w.error = "a box that is not the union of its children's (not tight)";
    }
    for (NodeId k : c) stack.push_back(k);
  }
  return w;
}

}  // namespace

TEST(SceneHierarchy, frustum_query_matches_brute_force) {
  run_query_test(Query::frustum, 31);
}
TEST(SceneHierarchy, aabb_query_matches_brute_force) {
  run_query_test(Query::aabb, 32);
}
TEST(SceneHierarchy, sphere_query_matches_brute_force) {
  run_query_test(Query::sphere, 33);
}
TEST(SceneHierarchy, closest_ray_hit_matches_brute_force) {
  run_query_test(Query::ray_closest, 34);
}
TEST(SceneHierarchy, all_ray_hits_match_brute_force) {
  run_query_test(Query::ray_all, 35);
}
TEST(SceneHierarchy, nearest_k_matches_brute_force_in_order) {
  run_query_test(Query::nearest_k, 36);
}

TEST(SceneHierarchy, traversal_from_the_root_reaches_every_object_once_with_tight_boxes) {
  SceneGen gen(37);
  Scene s;
  s.build(gen, 200, 150);
  for (int frame = 0; frame < 30; ++frame) {
    const Walk w = walk(s.h);
    ASSERT_TRUE(w.error.empty()) << w.error;
    ASSERT_EQ(w.leaves.size(), s.objs.size());
    for (const Object& o : s.objs) {
      ASSERT_TRUE(w.leaves.count(o.user));
      // The car's current box, not its fat box.
      EXPECT_EQ(w.leaves.at(o.user), o.box) << "user " << o.user;
    }
    EXPECT_EQ(s.h.children(s.h.root()).count, 2u);
    s.move_cars(gen);
  }
}

TEST(SceneHierarchy, node_ids_of_cars_and_static_nodes_survive_updates) {
  SceneGen gen(38);
  Scene s;
  s.build(gen, 100, 100);
  std::vector<NodeId> car_nodes;
  for (ProxyId id : s.cars) car_nodes.push_back(s.h.node_of(id));
  const Walk before = walk(s.h);
  std::map<NodeId, Aabb> static_boxes;
  for (NodeId n : before.nodes)
    if (n != s.h.root() && !s.h.is_dynamic(n)) static_boxes[n] = s.h.box(n);
  for (int frame = 0; frame < 100; ++frame) s.move_cars(gen);
  for (std::size_t i = 0; i < s.cars.size(); ++i) {
    const NodeId n = s.h.node_of(s.cars[i]);
    EXPECT_EQ(n, car_nodes[i]);
    EXPECT_TRUE(s.h.is_leaf(n));
    EXPECT_EQ(s.h.entity(n).id, s.objs[s.statics + i].user);
    EXPECT_EQ(s.h.box(n), s.objs[s.statics + i].box);
    EXPECT_LT(n, s.h.node_capacity());
  }
  for (const auto& [n, b] : static_boxes) EXPECT_EQ(s.h.box(n), b);
}

TEST(SceneHierarchy, recycled_internal_nodes_change_generation) {
  SceneHierarchy h;
  ProxyId a, b, c;
  ASSERT_TRUE(h.dynamic().create_proxy({{0, 0, 0}, {1, 1, 1}}, 1, a));
  ASSERT_TRUE(h.dynamic().create_proxy({{5, 0, 0}, {6, 1, 1}}, 2, b));
  h.refit();
  const NodeId parent = h.children(h.root()).ids[0];
  ASSERT_FALSE(h.is_leaf(parent));
  const std::uint32_t gen_before = h.generation(parent);
  ASSERT_TRUE(h.dynamic().destroy_proxy(b));
  ASSERT_TRUE(h.dynamic().create_proxy({{9, 0, 0}, {10, 1, 1}}, 3, c));
  h.refit();
  const NodeId parent_after = h.children(h.root()).ids[0];
  EXPECT_EQ(parent_after, parent) << "the freed internal node is reused";
  EXPECT_NE(h.generation(parent_after), gen_before) << "visibility history must see a new node";
  EXPECT_TRUE(h.validate());
}

TEST(SceneHierarchy, empty_and_one_sided_hierarchies_traverse) {
  SceneHierarchy h;
  h.refit();
  EXPECT_TRUE(h.empty());
  EXPECT_EQ(h.children(h.root()).count, 0u);
  EXPECT_FALSE(h.is_leaf(h.root()));
  EXPECT_TRUE(h.validate());
  std::vector<std::uint32_t> out;
  h.query_frustum(Frustum::perspective({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 1.0f, 1.5f, 0.1f, 100), out);
  EXPECT_TRUE(out.empty());

  ProxyId id;
  ASSERT_TRUE(h.dynamic().create_proxy({{10, -1, -1}, {14, 1, 1}}, 5, id));
  h.refit();
  ASSERT_EQ(h.children(h.root()).count, 1u);
  EXPECT_EQ(h.children(h.root()).ids[0], h.node_of(id));
  EXPECT_EQ(h.box(h.root()), (Aabb{{10, -1, -1}, {14, 1, 1}}));
  h.query_frustum(Frustum::perspective({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 1.0f, 1.5f, 0.1f, 100), out);
  EXPECT_EQ(out, (std::vector<std::uint32_t>{5}));
  h.query_frustum(Frustum::perspective({0, 0, 0}, {-1, 0, 0}, {0, 0, 1}, 1.0f, 1.5f, 0.1f, 100), out);
  EXPECT_TRUE(out.empty()) << "behind the camera";
  EXPECT_TRUE(h.validate());
}

TEST(Frustum, from_matrix_matches_the_perspective_planes) {
  // A GL perspective looking down -z from the origin: fov_y 90°, aspect 1, near 1, far 100.
  const float n = 1, f = 100;
  const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -(f + n) / (f - n), -1, 0, 0, -2 * f * n / (f - n), 0};
  const Frustum a = Frustum::from_matrix(m);
  const Frustum b = Frustum::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.5707964f, 1.0f, n, f);
  SceneGen gen(39, 150);
  int inside = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 p{gen.uniform(-150, 150), gen.uniform(-150, 150), gen.uniform(-150, 150)};
    const Aabb pt{p, p};
    EXPECT_EQ(intersects(a, pt), intersects(b, pt)) << p.x << " " << p.y << " " << p.z;
    inside += intersects(a, pt) ? 1 : 0;
  }
  EXPECT_GT(inside, 100);
}
