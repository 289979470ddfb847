// Components of the spatial system: plain structs (STYLE.md §2).
//
// An entity with WorldBounds is in the scene hierarchy. With the Dynamic tag it is a moving object
// (a car) in the dynamic tree, kept up to date every frame by SpatialUpdate, which also gives it its
// SpatialProxy. Without the tag it is static and enters the static BVH when build_static_hierarchy()
// runs in pre-processing.
#pragma once

#include "clearway/spatial/geometry.hpp"
#include "clearway/spatial/proxy_id.hpp"

namespace cw::spatial {

// The world-space box of the entity's current pose (m). Whoever computes it from a double pose should
// round outward (outward_box) so the float box still contains the object far from the origin.
struct WorldBounds {
  Aabb box;
};

// The entity's box in its own frame (m): its model's bounds. The world_bounds system (world_bounds.hpp)
// turns it into WorldBounds at the entity's pose for every moving entity; whoever changes the entity's
// model changes this too.
struct LocalBounds {
  Aabb box;
};

// Tag: the entity moves, and lives in the dynamic tree.
struct Dynamic {};

// The entity's leaf in the dynamic tree; written by SpatialUpdate, read by anyone who wants its node
// (SceneHierarchy::node_of).
struct SpatialProxy {
  ProxyId id;
};

}  // namespace cw::spatial
