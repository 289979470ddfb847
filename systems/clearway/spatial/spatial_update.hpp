// The spatial update system (DESIGN.md §3: after physics, before camera and visibility): keeps the
// dynamic tree equal to the ECS, then refits the hierarchy's tight boxes.
//
// Each frame, for every entity with WorldBounds and Dynamic:
//   - no SpatialProxy yet (or a proxy that is stale or belongs to another entity): a proxy is created
//     with the entity's id as its user id, and SpatialProxy is set;
//   - otherwise the proxy is moved to the entity's box (re-inserted only when it leaves its fat box).
// Then every proxy that no entity claimed this frame (the entity was destroyed, or lost WorldBounds or
// Dynamic) is destroyed, and a left-over SpatialProxy is removed. A box with NaN, inf or min > max is
// refused: the entity keeps its previous box in the tree (or gets no proxy), the tree is unharmed, and
// the refusal is counted in stats() with the message in last_error(). Nothing allocates per frame once
// the tree and the scratch arrays have grown to the scene.
//
//   SceneHierarchy hierarchy;
//   SpatialUpdate spatial(hierarchy);
//   world.schedule().add("spatial_update", Phase::late_update, std::ref(spatial));
//
// Register it with no needed components (as above): declaring WorldBounds or Dynamic would make the
// schedule skip it once the last car is gone, and that car's proxy would never be removed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clearway/ecs/entity.hpp"
#include "clearway/ecs/schedule.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"
#include "clearway/platform/status.hpp"

namespace cw::ecs {
class World;
}

namespace cw::spatial {

struct SpatialUpdateStats {
  std::uint32_t moved = 0;       // proxies moved this frame
  std::uint32_t reinserted = 0;  // of those, re-inserted because they left their fat box
  std::uint32_t created = 0;
  std::uint32_t destroyed = 0;
  std::uint32_t rejected = 0;  // bad boxes refused this frame
};

class SpatialUpdate {
 public:
  explicit SpatialUpdate(SceneHierarchy& hierarchy) : hierarchy_(hierarchy) {}

  // The system.
  void operator()(ecs::World& world, const ecs::FrameTime& time);

  const SpatialUpdateStats& stats() const { return stats_; }
  // The most recent refusal's message ("move_proxy (user 1048577): box max.y is NaN"), empty if none.
  const std::string& last_error() const { return last_error_; }

 private:
  void reject(const Status& s);

  SceneHierarchy& hierarchy_;
  SpatialUpdateStats stats_;
  std::string last_error_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> seen_;   // by dynamic node: the stamp of the last frame it was claimed
  std::vector<ecs::Entity> pending_;  // entities that need a new proxy this frame
};

// Registers `update` as "spatial_update" in the late_update phase, with no needed components (above).
ecs::Status add_spatial_update_system(ecs::World& world, SpatialUpdate& update);

// Builds the static part of `hierarchy` from every entity with WorldBounds and without Dynamic
// (pre-processing). The user ids are the entities' ids.
Status build_static_hierarchy(ecs::World& world, SceneHierarchy& hierarchy);

}  // namespace cw::spatial
