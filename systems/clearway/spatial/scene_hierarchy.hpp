// The one hierarchy that visibility traverses: a root whose children are the static BVH's root and the
// dynamic tree's root (whichever are not empty).
//
//   SceneHierarchy h;
//   h.build_static(objects);                    // pre-processing
//   h.dynamic().create_proxy(box, car.id, id);  // or spatial_update() from the ECS
//   h.refit();                                  // once per frame, after the moves
//   for (NodeId c : h.children(h.root())) ...   // h.box(c), h.is_leaf(c), h.entity(c)
//
// Node ids (NodeId) are indices into one id space: 0 is the root, then the static nodes, then the
// dynamic tree's node pool. Size per-node arrays (visibility history) by node_capacity(); it only grows
// as the dynamic pool grows, and existing ids keep their meaning. A car's leaf keeps its id for its
// whole life. A dynamic internal node can be recycled when cars are re-inserted: generation(id) then
// changes, which tells visibility that the history at that id belongs to a new node (CHC treats such a
// node as seen for the first time). build_static() again renumbers everything.
//
// Boxes are tight: a leaf's box is the object's current box (for a car, this frame's, not the fat box
// that the dynamic tree keeps for its own update logic) and every other box the union of its children's,
// refitted by refit().
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "clearway/ecs/entity.hpp"
#include "clearway/spatial/dynamic_tree.hpp"
#include "clearway/spatial/geometry.hpp"
#include "clearway/spatial/static_bvh.hpp"

namespace cw::spatial {

using NodeId = std::uint32_t;

// The children of a node, at most two. Iterable: for (NodeId c : h.children(n)).
struct Children {
  NodeId ids[2] = {kNullNode, kNullNode};
  std::uint32_t count = 0;
  const NodeId* begin() const { return ids; }
  const NodeId* end() const { return ids + count; }
};

class SceneHierarchy {
 public:
  static constexpr NodeId kRoot = 0;

  SceneHierarchy() = default;
  explicit SceneHierarchy(const DynamicTree::Config& config) : dynamic_(config) {}

  // Builds the static part (pre-processing). Fails, keeping the previous one, on a bad box.
  Status build_static(std::span<const StaticObject> objects);

  DynamicTree& dynamic() { return dynamic_; }
  const DynamicTree& dynamic() const { return dynamic_; }
  const StaticBvh& static_part() const { return static_; }

  // Refits the dynamic tree's tight boxes and the root box. Call once per frame after the moves.
  void refit();
  bool needs_refit() const { return dynamic_.needs_refit(); }

  // ---- traversal ------------------------------------------------------------------------------------
  NodeId root() const { return kRoot; }
  Children children(NodeId n) const {
    Children c;
    if (n == kRoot) {
      if (static_.root() != kNullNode) c.ids[c.count++] = 1;
      if (dynamic_.root() != kNullNode) c.ids[c.count++] = dynamic_base() + dynamic_.root();
    } else if (n < dynamic_base()) {
      if (!static_.is_leaf(n - 1)) {
        c.ids[0] = 1 + static_.child(n - 1, 0);
        c.ids[1] = 1 + static_.child(n - 1, 1);
        c.count = 2;
      }
    } else if (!dynamic_.is_leaf(n - dynamic_base())) {
      c.ids[0] = dynamic_base() + dynamic_.child(n - dynamic_base(), 0);
      c.ids[1] = dynamic_base() + dynamic_.child(n - dynamic_base(), 1);
      c.count = 2;
    }
    return c;
  }
  // The root is never a leaf, even when the scene is empty (it then has no children and an empty box).
  bool is_leaf(NodeId n) const {
    if (n == kRoot) return false;
    return n < dynamic_base() ? static_.is_leaf(n - 1) : dynamic_.is_leaf(n - dynamic_base());
  }
  const Aabb& box(NodeId n) const {
    if (n == kRoot) return root_box_;
    return n < dynamic_base() ? static_.box(n - 1) : dynamic_.box(n - dynamic_base());
  }
  // The user id of a leaf (an ecs::Entity's id when the ECS fills the hierarchy).
  std::uint32_t user(NodeId n) const {
    return n < dynamic_base() ? static_.user(n - 1) : dynamic_.user(n - dynamic_base());
  }
  ecs::Entity entity(NodeId n) const { return ecs::Entity{user(n)}; }
  bool is_dynamic(NodeId n) const { return n >= dynamic_base(); }
  // Changes when the id is reused for another node (dynamic internal nodes only); 0 elsewhere.
  std::uint32_t generation(NodeId n) const {
    return n >= dynamic_base() ? dynamic_.generation(n - dynamic_base()) : 0u;
  }
  std::uint32_t node_capacity() const { return dynamic_base() + dynamic_.node_capacity(); }
  // The node of a car's leaf.
  NodeId node_of(ProxyId id) const { return dynamic_base() + id.index; }
  // True when the root has no children.
  bool empty() const { return static_.root() == kNullNode && dynamic_.root() == kNullNode; }

  // ---- queries over both parts (exact; see tree_queries.hpp). Results are cleared first. -------------
  // options.last_plane, when not empty, must hold node_capacity() entries (by node id); see
  // FrustumOptions in tree_queries.hpp. The answer is the same with or without it.
  void query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                     const FrustumOptions& options = {}) const;
  void query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const;
  void query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const;
  RayHit raycast_closest(const Ray& ray) const;
  void raycast_all(const Ray& ray, std::vector<RayHit>& out) const;
  void nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const;

  // Both parts' invariants, the root box as the union of theirs, and the id mapping.
  // Debug and sanitizer builds also run it after every structural change (spatial/debug_validate.hpp).
  Status validate() const;

 private:
  NodeId dynamic_base() const { return 1 + static_.node_count(); }
  void refit_root();

  StaticBvh static_;
  DynamicTree dynamic_;
  Aabb root_box_;  // the empty box until refit_root()
};

}  // namespace cw::spatial
