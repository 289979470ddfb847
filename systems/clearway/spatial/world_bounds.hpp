// The world_bounds system: each moving entity's world box (WorldBounds) from its own box (LocalBounds) at
// its pose (scene::Transform), once per frame before the spatial update moves it in the dynamic tree.
// Static entities keep the box they entered the static BVH with.
#pragma once

#include "clearway/ecs/error.hpp"
#include "clearway/math/aabb.hpp"
#include "clearway/scene/components.hpp"

namespace cw::ecs {
class World;
}

namespace cw::spatial {

// The world box of `local` at pose `t`: the box under the rotation and scale (Arvo 1990: the extents of
// a transformed box from the absolute matrix), offset in double and rounded outward to float
// (outward_box), so the float box still holds the object far from the origin (floats are 6 cm apart at
// 1e6 m). Empty when `local` is.
math::Aabb world_box(const scene::Transform& t, const math::Aabb& local);

// WorldBounds from LocalBounds for every entity with Transform, LocalBounds, WorldBounds and Dynamic.
void update_world_bounds(ecs::World& world);

// Registers it as "world_bounds" in the late_update phase.
ecs::Status add_world_bounds_system(ecs::World& world);

}  // namespace cw::spatial
