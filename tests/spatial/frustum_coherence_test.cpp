// Plane coherence in the frustum query (Assarsson & Möller 2000): the same answer, in the same order,
// with fewer plane tests when the camera moves smoothly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "brute_force.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"

using namespace cw::spatial;
using namespace cw::spatial::test;

namespace {

// A camera driving a circle through the scene at 60 Hz, turning 0.5° a frame.
Frustum camera(int frame) {
  const float a = 0.0087266f * static_cast<float>(frame);  // rad
  const Vec3 eye{300.0f * std::cos(a), 300.0f * std::sin(a), 1.2f};
  const Vec3 forward{-std::sin(a), std::cos(a), -0.02f};
  return Frustum::perspective(eye, forward, {0, 0, 1}, 1.0471976f, 16.0f / 9.0f, 0.1f, 400.0f);
}

}  // namespace

TEST(FrustumCoherence, gives_the_same_answer_in_the_same_order_with_fewer_plane_tests) {
  SceneGen gen(41);
  SceneHierarchy h;
  std::vector<StaticObject> st;
  for (std::uint32_t i = 0; i < 3000; ++i) st.push_back({gen.box(), i});
  ASSERT_TRUE(h.build_static(st));
  std::vector<ProxyId> cars;
  std::vector<Aabb> boxes;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    ProxyId id;
    boxes.push_back(gen.box());
    ASSERT_TRUE(h.dynamic().create_proxy(boxes.back(), 100000 + i, id));
    cars.push_back(id);
  }
  h.refit();
  // Any initial contents are valid, including values that name no plane.
  std::vector<std::uint8_t> state(h.node_capacity());
  for (std::uint8_t& s : state) s = static_cast<std::uint8_t>(gen.integer(0, 255));
  FrustumStats with, without;
  std::vector<std::uint32_t> a, b;
  std::uint64_t reported = 0;
  for (int frame = 0; frame < 300; ++frame) {
    for (std::size_t i = 0; i < cars.size(); ++i) {
      boxes[i].min.x += 0.4f, boxes[i].max.x += 0.4f;
      ASSERT_TRUE(h.dynamic().move_proxy(cars[i], boxes[i]));
    }
    h.refit();
    if (state.size() < h.node_capacity()) state.resize(h.node_capacity(), 0xFF);
    const Frustum f = camera(frame);
    h.query_frustum(f, a, {state, &with});
    h.query_frustum(f, b, {{}, &without});
    ASSERT_EQ(a, b) << "frame " << frame;
    reported += a.size();
  }
  EXPECT_GT(reported, 300u * 50u) << "the camera sees something";
  EXPECT_EQ(with.nodes_visited, without.nodes_visited) << "only the order of the plane tests changes";
  // Only the nodes that a plane rejects can save tests (a node that straddles tests every plane still
  // in its mask either way), so the saving is a few per cent in a scene like this one.
  EXPECT_LT(with.plane_tests, without.plane_tests) << with.plane_tests << " vs " << without.plane_tests;
}

TEST(FrustumCoherence, matches_brute_force_on_each_part_alone) {
  SceneGen gen(42);
  std::vector<Object> objs;
  std::vector<StaticObject> st;
  DynamicTree tree;
  for (std::uint32_t i = 0; i < 800; ++i) {
    objs.push_back({gen.box(), i});
    st.push_back({objs.back().box, i});
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy(objs.back().box, i, id));
  }
  tree.refit();
  StaticBvh bvh;
  ASSERT_TRUE(bvh.build(st));
  std::vector<std::uint8_t> tree_state(tree.node_capacity(), 0xFF), bvh_state(bvh.node_count(), 0xFF);
  std::vector<std::uint32_t> out;
  for (int i = 0; i < 10000; ++i) {
    // Unrelated random frusta: the state left by one is mostly a wrong hint for the next, which must
    // cost tests, never answers.
    const Frustum f = gen.frustum();
    const auto want = brute_frustum(objs, f);
    tree.query_frustum(f, out, {tree_state, nullptr});
    ASSERT_EQ(sorted(out), want) << "dynamic tree, case " << i;
    bvh.query_frustum(f, out, {bvh_state, nullptr});
    ASSERT_EQ(sorted(out), want) << "static BVH, case " << i;
  }
}
