// The dynamic AABB tree for moving objects (cars), after Box2D's dynamic tree (E. Catto, b2DynamicTree
// in v2.4 and dynamic_tree.c in v3).
//
// - Nodes live in an index-based pool with a free list, never behind pointers. A car's leaf keeps its
//   node index for the car's whole life, so visibility history indexed by node survives every update.
//   Internal nodes are recycled when a leaf is re-inserted; each free bumps the node's generation, so
//   a ProxyId kept past destroy_proxy() (or history kept for a recycled internal node) is detected.
// - Every leaf has a fat box: its box grown by `margin` (m) and stretched along the predicted motion,
//   `prediction` times the last displacement (Box2D v2.4's b2_aabbMultiplier). A move whose new box
//   stays inside the fat box costs one store; only a box that leaves its fat box, or a fat box that has
//   become much larger than needed, is removed and re-inserted.
// - The tree's structure is kept in fat boxes. Insertion picks the sibling with the branch-and-bound
//   SAH search of Bittner, Hapala & Havran (2012), as Box2D v3 does. On the way back up every ancestor
//   is rebalanced AVL-style (Box2D v2.4's Balance, which keeps |h(left) − h(right)| ≤ 1 at every node),
//   then offered one of the four child/grandchild swaps of Kopta et al. (2012) when it lowers the
//   surface area without breaking the balance.
// - Traversal and queries read tight boxes: a leaf's box is the object's current box, an internal box
//   the union of its children's. refit() recomputes them in one bottom-up pass after a batch of moves
//   (O(nodes), no allocation); the queries and box() require a refitted tree. Every second refit also
//   offers each internal node the same balance-keeping rotations, judged on the tight boxes, which is
//   what keeps the tree close to a rebuild as traffic reshuffles (spatial_bench: SAH within about
//   1.1-1.3× of a full binned-SAH rebuild after 10 minutes of traffic).
// - Re-insertion walks up only while something changes: once an ancestor keeps its place, height and
//   fat box, nothing above it can change either.
//
// Height bound, checked by validate(): the tree is AVL-balanced with every internal node having two
// children, so a tree of height h holds at least Fib(h + 2) leaves; hence h ≤ log_φ(n) ≈ 1.44·log2(n).
// validate() checks the exact bound (the largest h with Fib(h + 2) ≤ n), and that every node's balance
// is at most 1.
#pragma once

#include <cstdint>
#include <vector>

#include "spatial/geometry.hpp"
#include "spatial/proxy_id.hpp"
#include "spatial/status.hpp"
#include "spatial/tree_queries.hpp"

namespace cw::spatial {

class DynamicTree {
 public:
  struct Config {
    float margin = 0.25f;  // m added on every side of a fat box
    // Fat boxes reach this many displacements (frames of motion) ahead. Measured with 10,000 cars at
    // 22-33 m/s, 60 Hz (spatial_bench): 4 → 2,000 re-insertions per frame, 1.8 ms; 12 → 770, 1.0 ms;
    // 16 → 580, 0.8 ms but a worse tree.
    float prediction = 12.0f;
    float max_reach = 16.0f;  // m: a predicted stretch beyond this is a teleport and is not applied
    // Every rotation_period-th refit() (0: never) also offers every internal node a rotation judged on
    // tight boxes, taken when it shrinks the changed child's area by more than min_rotation_gain (the
    // threshold keeps nodes from flapping between two near-equal layouts).
    std::uint32_t rotation_period = 2;
    float min_rotation_gain = 0.05f;
  };

  DynamicTree() = default;
  explicit DynamicTree(const Config& config) : config_(config) {}

  // ---- proxies --------------------------------------------------------------------------------------
  // Inserts an object with box `box` and opaque id `user`. Refuses a bad box (check_box) and leaves the
  // tree unchanged.
  SpatialStatus create_proxy(const Aabb& box, std::uint32_t user, ProxyId& out);
  SpatialStatus destroy_proxy(ProxyId id);
  // Sets the object's current box. Re-inserts only when it leaves the fat box (or the fat box grew too
  // large); `reinserted`, when given, says which. A stale id or a bad box changes nothing.
  SpatialStatus move_proxy(ProxyId id, const Aabb& box, bool* reinserted = nullptr);
  bool valid(ProxyId id) const {
    return id.index < height_.size() && height_[id.index] == 0 && generation_[id.index] == id.generation;
  }
  std::uint32_t proxy_count() const { return proxies_; }
  ProxyId proxy_of(std::uint32_t leaf) const { return {leaf, generation_[leaf]}; }

  // Recomputes the tight boxes of internal nodes after moves, inserts or removals. Cheap when clean.
  void refit();
  bool needs_refit() const { return dirty_; }

  // ---- traversal (what visibility reads; requires a refitted tree) ------------------------------------
  std::uint32_t root() const { return root_; }
  bool is_leaf(std::uint32_t node) const { return links_[node].child[0] == kNullNode; }
  std::uint32_t child(std::uint32_t node, int i) const { return links_[node].child[i]; }
  std::uint32_t parent(std::uint32_t node) const { return parent_[node]; }
  const Aabb& box(std::uint32_t node) const { return boxes_[node]; }
  const Aabb& fat_box(std::uint32_t node) const { return fat_[node]; }
  std::uint32_t user(std::uint32_t node) const { return users_[node]; }
  std::uint32_t generation(std::uint32_t node) const { return generation_[node]; }
  bool in_use(std::uint32_t node) const { return node < height_.size() && height_[node] >= 0; }
  // Node indices are < node_capacity(); size per-node arrays by it (it only grows).
  std::uint32_t node_capacity() const { return static_cast<std::uint32_t>(height_.size()); }
  int height() const { return root_ == kNullNode ? -1 : height_[root_]; }
  // The largest height validate() accepts for n leaves (the AVL bound above).
  static int height_bound(std::uint32_t leaves);

  TreeView view() const { return {boxes_.data(), links_.data(), users_.data(), root_}; }

  // ---- queries (exact; see tree_queries.hpp). Results are cleared first. ----------------------------
  void query_frustum(const Frustum& f, std::vector<std::uint32_t>& out) const;
  void query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const;
  void query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const;
  RayHit raycast_closest(const Ray& ray) const;
  void raycast_all(const Ray& ray, std::vector<RayHit>& out) const;                 // sorted by (t, user)
  void nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const;  // by (d², user)

  // SAH cost of the tight boxes (tree_queries.hpp).
  double sah_cost() const;

  // Checks every invariant: links and parents agree, every leaf reachable once, the free list holds
  // exactly the other nodes, heights are right and within height_bound(), balance ≤ 1, each fat box
  // contains its children's (and a leaf's fat box its tight box), and, when refitted, every tight box is
  // exactly the union of its children's. Returns the first broken invariant. O(nodes).
  SpatialStatus validate() const;

 private:
  std::uint32_t allocate_node();
  void free_node(std::uint32_t node);
  void insert_leaf(std::uint32_t leaf);
  void remove_leaf(std::uint32_t leaf);
  std::uint32_t find_best_sibling(const Aabb& box) const;
  void fix_upwards(std::uint32_t node);
  std::uint32_t balance(std::uint32_t a);
  bool rotate(std::uint32_t a, const Aabb* boxes, float min_gain);
  void replace_child(std::uint32_t parent, std::uint32_t old_child, std::uint32_t new_child);
  void update_node(std::uint32_t node);
  Aabb fatten(const Aabb& box, const Vec3& displacement, float extra) const;

  Config config_;
  // Hot: what traversal reads.
  std::vector<Aabb> boxes_;  // tight
  std::vector<Link> links_;
  // Cold: what only updates read.
  std::vector<Aabb> fat_;
  std::vector<std::uint32_t> parent_;  // the next free node for a free node
  std::vector<std::int32_t> height_;   // 0 leaf, -1 free
  std::vector<std::uint32_t> generation_;
  std::vector<std::uint32_t> users_;
  std::uint32_t root_ = kNullNode;
  std::uint32_t free_ = kNullNode;
  std::uint32_t proxies_ = 0;
  std::uint32_t free_count_ = 0;
  bool dirty_ = false;
  std::uint32_t refits_ = 0;
  std::vector<std::uint32_t> scratch_;  // refit order, kept to avoid allocation per frame
};

}  // namespace cw::spatial
