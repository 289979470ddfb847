#include "clearway/spatial/spatial_update.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/spatial/components.hpp"

using namespace cw::ecs;
using namespace cw::spatial;
using cw::Errc;
using cw::Status;

namespace {

struct LaneSpeed {
  float v = 0;  // m/s along +x
};

Aabb car_box(float x, float y) {
  return {{x, y, 0}, {x + 4.6f, y + 1.8f, 1.45f}};
}

// Every car entity's proxy is valid, names the entity and holds the entity's current box, and the tree
// has no other proxy.
::testing::AssertionResult tree_matches_world(World& w, const SceneHierarchy& h) {
  std::uint32_t cars = 0;
  std::string err;
  w.view<WorldBounds, Dynamic>().each([&](Entity e, WorldBounds& b, Dynamic&) {
    ++cars;
    const SpatialProxy* p = w.try_get<SpatialProxy>(e);
    if (!p) {
      err = "a car without SpatialProxy";
      return;
    }
    if (!h.dynamic().valid(p->id))
      err = "a stale SpatialProxy";
    else if (h.entity(h.node_of(p->id)) != e)
      err = "a proxy naming another entity";
    else if (!(h.box(h.node_of(p->id)) == b.box))
      err = "a leaf box that is not the car's box";
  });
  if (!err.empty()) return ::testing::AssertionFailure() << err;
  if (h.dynamic().proxy_count() != cars) {
    return ::testing::AssertionFailure() << h.dynamic().proxy_count() << " proxies for " << cars << " cars";
  }
  if (Status s = h.validate(); !s) return ::testing::AssertionFailure() << s.message();
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(SpatialUpdate, keeps_the_dynamic_tree_equal_to_the_moving_entities) {
  World w;
  SceneHierarchy h;
  SpatialUpdate spatial(h);
  std::vector<Entity> cars;
  for (int i = 0; i < 300; ++i) {
    const Entity e = w.create();
    const float lane = 3.5f * static_cast<float>(i % 3);
    w.add<WorldBounds>(e, WorldBounds{car_box(static_cast<float>(i / 3) * 12.0f, lane)});
    w.add<Dynamic>(e);
    w.add<LaneSpeed>(e, LaneSpeed{20.0f + 2.0f * static_cast<float>(i % 7)});
    cars.push_back(e);
  }
  std::vector<Entity> props;
  for (int i = 0; i < 50; ++i) {
    const Entity e = w.create();
    w.add<WorldBounds>(
        e, WorldBounds{{{static_cast<float>(i) * 40.0f, 15, 0}, {static_cast<float>(i) * 40.0f + 5, 20, 8}}});
    props.push_back(e);
  }
  ASSERT_TRUE(build_static_hierarchy(w, h));
  EXPECT_EQ(h.static_part().object_count(), 50u);

  const Status drive = w.schedule().add<WorldBounds, LaneSpeed>(
      "drive", Phase::simulation, [](World& world, const FrameTime& t) {
        world.view<WorldBounds, LaneSpeed>().each([&t](WorldBounds& b, LaneSpeed& s) {
          const float dx = s.v * static_cast<float>(t.dt);  // m
          b.box.min.x += dx;
          b.box.max.x += dx;
        });
      });
  ASSERT_TRUE(drive) << drive.message();
  ASSERT_TRUE(w.schedule().add("spatial_update", Phase::late_update, std::ref(spatial)));

  std::uint32_t reinserted = 0;
  std::vector<ProxyId> first_ids;
  for (int frame = 0; frame < 240; ++frame) {
    w.run_frame(1.0 / 60);
    ASSERT_TRUE(tree_matches_world(w, h)) << "frame " << frame;
    if (frame == 0) {
      EXPECT_EQ(spatial.stats().created, 300u);
      for (Entity e : cars) first_ids.push_back(w.get<SpatialProxy>(e).id);
    } else {
      EXPECT_EQ(spatial.stats().moved, static_cast<std::uint32_t>(w.count<Dynamic>()));
    }
    reinserted += spatial.stats().reinserted;

    if (frame == 60) {  // ten cars leave the world, five stop being dynamic
      for (int i = 0; i < 10; ++i) ASSERT_TRUE(w.destroy(cars[static_cast<std::size_t>(i)]));
      for (int i = 10; i < 15; ++i) ASSERT_TRUE(w.remove<Dynamic>(cars[static_cast<std::size_t>(i)]));
    }
    if (frame == 61) {
      EXPECT_EQ(spatial.stats().destroyed, 15u);
      EXPECT_EQ(h.dynamic().proxy_count(), 285u);
      EXPECT_FALSE(w.has<SpatialProxy>(cars[12])) << "a car that stopped moving loses its proxy";
    }
  }
  EXPECT_GT(reinserted, 0u);
  EXPECT_LT(reinserted, 285u * 240u / 2) << "most frames a car stays inside its fat box";
  // Leaf ids of the cars that stayed are the ones they got on the first frame.
  for (std::size_t i = 15; i < cars.size(); ++i) EXPECT_EQ(w.get<SpatialProxy>(cars[i]).id, first_ids[i]);
  // The props are still found; a car is found where it is now.
  std::vector<std::uint32_t> out;
  h.query_aabb(w.get<WorldBounds>(props[3]).box, out);
  EXPECT_NE(std::find(out.begin(), out.end(), props[3].id), out.end());
  h.query_aabb(w.get<WorldBounds>(cars[100]).box, out);
  EXPECT_NE(std::find(out.begin(), out.end(), cars[100].id), out.end());
}

TEST(SpatialUpdate, a_nan_box_is_refused_and_the_car_keeps_its_last_box) {
  World w;
  SceneHierarchy h;
  SpatialUpdate spatial(h);
  ASSERT_TRUE(w.schedule().add("spatial_update", Phase::late_update, std::ref(spatial)));
  const Entity a = w.create(), b = w.create();
  w.add<WorldBounds>(a, WorldBounds{car_box(0, 0)});
  w.add<Dynamic>(a);
  w.add<WorldBounds>(b, WorldBounds{car_box(10, 0)});
  w.add<Dynamic>(b);
  w.run_frame(1.0 / 60);
  ASSERT_TRUE(tree_matches_world(w, h));

  w.get<WorldBounds>(a).box.max.y = std::numeric_limits<float>::quiet_NaN();
  w.run_frame(1.0 / 60);
  EXPECT_EQ(spatial.stats().rejected, 1u);
  EXPECT_NE(spatial.last_error().find("NaN"), std::string::npos) << spatial.last_error();
  EXPECT_NE(spatial.last_error().find(std::to_string(a.id)), std::string::npos) << spatial.last_error();
  EXPECT_EQ(h.box(h.node_of(w.get<SpatialProxy>(a).id)), car_box(0, 0));
  EXPECT_TRUE(h.validate());

  // A new car born with a NaN box gets no proxy until its box is sound.
  const Entity c = w.create();
  w.add<WorldBounds>(c, WorldBounds{{{0, 0, 0}, {std::numeric_limits<float>::infinity(), 1, 1}}});
  w.add<Dynamic>(c);
  w.get<WorldBounds>(a).box = car_box(1, 0);
  w.run_frame(1.0 / 60);
  EXPECT_EQ(spatial.stats().rejected, 1u);
  EXPECT_FALSE(w.has<SpatialProxy>(c));
  EXPECT_EQ(h.dynamic().proxy_count(), 2u);
  w.get<WorldBounds>(c).box = car_box(30, 0);
  w.run_frame(1.0 / 60);
  EXPECT_TRUE(tree_matches_world(w, h));
  EXPECT_EQ(h.dynamic().proxy_count(), 3u);
}

TEST(SpatialUpdate, removes_the_last_car_when_it_is_destroyed) {
  World w;
  SceneHierarchy h;
  SpatialUpdate spatial(h);
  ASSERT_TRUE(w.schedule().add("spatial_update", Phase::late_update, std::ref(spatial)));
  const Entity a = w.create();
  w.add<WorldBounds>(a, WorldBounds{car_box(0, 0)});
  w.add<Dynamic>(a);
  w.run_frame(1.0 / 60);
  EXPECT_EQ(h.dynamic().proxy_count(), 1u);
  ASSERT_TRUE(w.destroy(a));
  w.run_frame(1.0 / 60);
  EXPECT_EQ(h.dynamic().proxy_count(), 0u);
  EXPECT_TRUE(h.empty());
  EXPECT_TRUE(h.validate());
}
