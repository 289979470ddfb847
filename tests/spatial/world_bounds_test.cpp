// The world_bounds system (world_bounds.hpp): a moving entity's world box is its own box at its pose,
// checked against the eight corners transformed one by one in double (the box must hold them all, and
// be no looser than float rounding of them), at random poses from the origin out to 10^6 m; static
// entities keep their box, and a box that is empty leaves the old one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/world_bounds.hpp"

using namespace cw;

TEST(WorldBounds, The_world_box_holds_every_corner_and_is_tight_to_float_rounding) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double reach = std::pow(10.0, 6.0 * (0.5 * unit(rng) + 0.5));  // 1 m to 10^6 m from the origin
    scene::Transform t;
    t.position = glm::dvec3(unit(rng), unit(rng), unit(rng)) * reach;
    t.rotation = glm::normalize(glm::quat(static_cast<float>(unit(rng)), static_cast<float>(unit(rng)),
                                          static_cast<float>(unit(rng)), static_cast<float>(unit(rng))));
    t.scale = glm::vec3(1.0f);
    const glm::vec3 half(1.0f + 1.5f * static_cast<float>(unit(rng) + 1.0), 0.8f, 2.3f);
    const math::Aabb local{-half, half};
    const math::Aabb w = spatial::world_box(t, local);
    ASSERT_FALSE(w.empty());
    // The reference: each corner rotated in double and placed at the double position.
    const glm::dmat3 r = glm::dmat3(glm::mat3_cast(t.rotation));
    glm::dvec3 lo(1e300), hi(-1e300);
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 corner((c & 1) ? half.x : -half.x, (c & 2) ? half.y : -half.y,
                              (c & 4) ? half.z : -half.z);
      const glm::dvec3 p = t.position + r * corner;
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    for (int a = 0; a < 3; ++a) {
      // Holds every corner, allowing the float rotation's own error (1e-6 of the half extent).
      EXPECT_LE(static_cast<double>(w.min[a]), lo[a] + 1e-5) << i;
      EXPECT_GE(static_cast<double>(w.max[a]), hi[a] - 1e-5) << i;
      // No looser than two float steps at that distance beyond the exact box.
      const double ulp = std::nextafter(static_cast<float>(std::abs(hi[a]) + 10.0), INFINITY) -
                         static_cast<float>(std::abs(hi[a]) + 10.0);
      EXPECT_LE(lo[a] - static_cast<double>(w.min[a]), 2.0 * ulp + 1e-4) << i;
      EXPECT_LE(static_cast<double>(w.max[a]) - hi[a], 2.0 * ulp + 1e-4) << i;
    }
  }
}

TEST(WorldBounds, Only_moving_entities_are_updated_and_an_empty_box_keeps_the_old_one) {
  ecs::World w;
  const math::Aabb unit{glm::vec3(-1.0f), glm::vec3(1.0f)};
  const math::Aabb old{glm::vec3(100.0f), glm::vec3(101.0f)};
  auto make = [&](bool dynamic, const math::Aabb& local) {
    const ecs::Entity e = w.create();
    w.add<scene::Transform>(
        e, scene::Transform{glm::dvec3(10.0, 0.0, 0.0), glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    w.add<spatial::LocalBounds>(e, spatial::LocalBounds{local});
    w.add<spatial::WorldBounds>(e, spatial::WorldBounds{old});
    if (dynamic) w.add<spatial::Dynamic>(e);
    return e;
  };
  const ecs::Entity moving = make(true, unit), fixed = make(false, unit), blank = make(true, math::Aabb{});
  ASSERT_TRUE(spatial::add_world_bounds_system(w));
  w.run_frame(1.0 / 60);
  const math::Aabb& m = w.get<spatial::WorldBounds>(moving).box;
  EXPECT_FLOAT_EQ(m.min.x, 9.0f);
  EXPECT_FLOAT_EQ(m.max.x, 11.0f);
  EXPECT_FLOAT_EQ(m.min.y, -1.0f);
  EXPECT_EQ(w.get<spatial::WorldBounds>(fixed).box.min.x, old.min.x);
  EXPECT_EQ(w.get<spatial::WorldBounds>(blank).box.max.z, old.max.z);
}
