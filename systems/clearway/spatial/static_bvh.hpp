// The static part of the scene hierarchy: a bounding volume hierarchy over the objects that never move
// (road and terrain tiles, props), built once in pre-processing.
//
// Why a BVH and not the thesis's octree: a BVH node's box is the tight union of its objects, so a box
// query (the occlusion query of CHC) covers only what is there, where an octree cell covers its whole
// cube; every object sits in exactly one leaf, where an octree must either split objects that straddle
// cells or hold them high up in large cells; and a binary BVH over n objects has exactly 2n − 1 nodes
// whatever the layout, where a road scene (long, flat, mostly empty) leaves an octree deep and sparse.
// The same binary node layout as the dynamic tree also lets one traversal serve both parts.
//
// Build: binned SAH (Wald 2007, "On fast construction of SAH-based bounding volume hierarchies";
// SAH after MacDonald & Booth 1990) with 16 centroid bins on each of the three axes and one object per
// leaf. Below depth kSahDepth, and when all centroids coincide, it splits at the median instead, so the
// height is at most kSahDepth + ceil(log2 n) whatever the input (validate() checks it).
//
// Nodes are stored depth first; node ids are indices, fixed until the next build(). Hot data (boxes,
// child links) is kept apart from the leaves' user ids.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "clearway/spatial/geometry.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/spatial/tree_queries.hpp"

namespace cw::spatial {

struct StaticObject {
  Aabb box;                // m
  std::uint32_t user = 0;  // opaque id (an ecs::Entity's id in the ECS)
};

class StaticBvh {
 public:
  static constexpr int kSahDepth = 40;

  // Replaces the hierarchy by one over `objects`. A bad box fails the whole build with a message naming
  // the object and the field; the previous hierarchy is then kept unchanged.
  Status build(std::span<const StaticObject> objects);
  void clear();

  std::uint32_t root() const { return links_.empty() ? kNullNode : 0u; }
  bool is_leaf(std::uint32_t node) const { return links_[node].child[0] == kNullNode; }
  std::uint32_t child(std::uint32_t node, int i) const { return links_[node].child[i]; }
  const Aabb& box(std::uint32_t node) const { return boxes_[node]; }
  std::uint32_t user(std::uint32_t node) const { return users_[node]; }
  std::uint32_t node_count() const { return static_cast<std::uint32_t>(links_.size()); }
  std::uint32_t object_count() const { return objects_; }
  int height() const { return height_; }
  static int height_bound(std::uint32_t objects);

  TreeView view() const { return {boxes_.data(), links_.data(), users_.data(), root()}; }

  // Queries (exact; see tree_queries.hpp). Results are cleared first.
  // options.last_plane, when not empty, must hold node_count() entries (by node id); see
  // FrustumOptions in tree_queries.hpp. The answer is the same with or without it.
  void query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                     const FrustumOptions& options = {}) const;
  void query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const;
  void query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const;
  RayHit raycast_closest(const Ray& ray) const;
  void raycast_all(const Ray& ray, std::vector<RayHit>& out) const;
  void nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const;

  double sah_cost() const { return detail::sah_cost(view()); }

  // Links consistent (every node reached once, 2n − 1 nodes, n leaves), every box exactly the union of
  // its children's, height within height_bound().
  // Debug and sanitizer builds also run it after every structural change (spatial/debug_validate.hpp).
  Status validate() const;

 private:
  struct Builder;

  std::vector<Aabb> boxes_;
  std::vector<Link> links_;
  std::vector<std::uint32_t> users_;
  std::uint32_t objects_ = 0;
  int height_ = -1;
};

}  // namespace cw::spatial
