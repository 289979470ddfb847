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
//   the union of its children's. refit() recomputes them after a batch of moves, children before
//   parents, with no allocation once its scratch has grown; the queries and box() require a refitted
//   tree. When few leaves moved it walks up from each to mark the ancestors whose boxes changed and
//   refits only those; when many moved (every car driving) it refits every internal node without the
//   marking walk. Every second refit also offers each internal node it refits the same balance-keeping
//   rotations, judged on the tight boxes, which slows the drift away from a rebuild as traffic
//   reshuffles.
// - The quality guard (Config::rebuild_ratio): refit() keeps, per internal node, the sum of the half
//   areas in its subtree, so the SAH cost is known after every refit at O(1) cost. When it exceeds
//   1.3× the cost right after the last rebuild (scaled by the leaf count), the tree is rebuilt
//   (rebuild(): AVL-balanced binned SAH, leaf ids kept). The threshold 1.3 sits on a rebuilt tree that
//   is itself about 1.15× StaticBvh (the AVL constraint), so the bound it keeps is about 1.3 × 1.15 ≈ 1.5,
//   the spatial target (README, "make bench BENCH=spatial", gives the measured drift and rebuild rate).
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

#include "clearway/spatial/geometry.hpp"
#include "clearway/spatial/proxy_id.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/spatial/tree_queries.hpp"

namespace cw::spatial {

class DynamicTree {
 public:
  struct Config {
    float margin = 0.25f;  // m added on every side of a fat box
    // Fat boxes reach this many displacements (frames of motion) ahead. Fewer re-insertions cost less
    // per frame, fatter boxes make insertion choose worse; the quality guard (below) bounds how far the
    // tree drifts either way. 20 re-inserts a third fewer leaves a frame than 12 at 10,000 cars, for a
    // slightly worse tree (README, spatial benchmarks).
    float prediction = 20.0f;
    float max_reach = 16.0f;  // m: a predicted stretch beyond this is a teleport and is not applied
    // Every rotation_period-th refit() (0: never) also offers every internal node a rotation judged on
    // tight boxes, taken when it shrinks the changed child's area by more than min_rotation_gain (the
    // threshold keeps nodes from flapping between two near-equal layouts).
    std::uint32_t rotation_period = 2;
    float min_rotation_gain = 0.05f;
    // The quality guard (0: off). refit() keeps the tree's SAH cost up to date at no extra pass (see
    // tracked_sah_cost()) and rebuilds the tree (rebuild()) when the cost exceeds rebuild_ratio times
    // the cost right after the last rebuild, scaled by the leaf count since then; or when the leaf count
    // has halved or doubled since then, or was never rebuilt at all (the reference is stale). Trees of
    // fewer than rebuild_min_leaves leaves are left alone.
    float rebuild_ratio = 1.3f;
    std::uint32_t rebuild_min_leaves = 64;
  };

  DynamicTree() = default;
  explicit DynamicTree(const Config& config) : config_(config) {}

  // ---- proxies --------------------------------------------------------------------------------------
  // Inserts an object with box `box` and opaque id `user`. Refuses a bad box (check_box) and leaves the
  // tree unchanged.
  Status create_proxy(const Aabb& box, std::uint32_t user, ProxyId& out);
  Status destroy_proxy(ProxyId id);
  // Sets the object's current box. Re-inserts only when it leaves the fat box (or the fat box grew too
  // large); `reinserted`, when given, says which. A stale id or a bad box changes nothing.
  Status move_proxy(ProxyId id, const Aabb& box, bool* reinserted = nullptr);
  bool valid(ProxyId id) const {
    return id.index < nodes_.size() && meta_[id.index].height == 0 && generation_[id.index] == id.generation;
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
  std::uint32_t parent(std::uint32_t node) const { return meta_[node].parent; }
  const Aabb& box(std::uint32_t node) const { return boxes_[node]; }
  const Aabb& fat_box(std::uint32_t node) const { return nodes_[node].fat; }
  std::uint32_t user(std::uint32_t node) const { return users_[node]; }
  std::uint32_t generation(std::uint32_t node) const { return generation_[node]; }
  bool in_use(std::uint32_t node) const { return node < nodes_.size() && meta_[node].height >= 0; }
  // Node indices are < node_capacity(); size per-node arrays by it (it only grows).
  std::uint32_t node_capacity() const { return static_cast<std::uint32_t>(nodes_.size()); }
  int height() const { return root_ == kNullNode ? -1 : meta_[root_].height; }
  // The largest height validate() accepts for n leaves (the AVL bound above).
  static int height_bound(std::uint32_t leaves);

  TreeView view() const { return {boxes_.data(), links_.data(), users_.data(), root_}; }

  // ---- queries (exact; see tree_queries.hpp). Results are cleared first. ----------------------------
  // options.last_plane, when not empty, must hold node_capacity() entries (by node id); see
  // FrustumOptions in tree_queries.hpp. The answer is the same with or without it.
  void query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                     const FrustumOptions& options = {}) const;
  void query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const;
  void query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const;
  RayHit raycast_closest(const Ray& ray) const;
  void raycast_all(const Ray& ray, std::vector<RayHit>& out) const;                 // sorted by (t, user)
  void nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const;  // by (d², user)

  // SAH cost of the tight boxes (tree_queries.hpp), by a full walk. O(nodes).
  double sah_cost() const;
  // The same cost from the per-subtree sums that refit() keeps: O(1), float sums (relative error below
  // about 1e-5 of sah_cost()). Requires a refitted tree.
  double tracked_sah_cost() const;

  // Rebuilds the whole tree by binned SAH over the leaves' tight boxes (Wald 2007; 16 centroid bins on
  // each axis), with the split sizes held to what keeps the tree AVL-balanced at its minimal height
  // ceil(log2 n). Leaves keep their node ids (and ProxyIds); every internal node is freed and
  // allocated again, so its generation changes and visibility history sees new nodes. Requires a
  // refitted tree; refitted afterwards. O(n log n) and no allocation once the scratch has grown:
  // spatial_bench BM_rebuild_10k_cars measures it.
  void rebuild();
  // Rebuilds so far, by the quality guard or by rebuild().
  std::uint32_t rebuilds() const { return rebuilds_; }

  // Checks every invariant: links and parents agree, every leaf reachable once, the free list holds
  // exactly the other nodes, heights are right and within height_bound(), balance ≤ 1, each fat box
  // contains its children's (and a leaf's fat box its tight box), and, when refitted, every tight box is
  // exactly the union of its children's and every subtree SAH sum current; nodes marked stale have
  // marked parents, and none is marked in a refitted tree. Returns the first broken invariant.
  // O(nodes).
  // Debug and sanitizer builds also run it after every structural change (spatial/debug_validate.hpp).
  Status validate() const;

 private:
  // The contract every query and rebuild checks (CW_ASSERT): the tight boxes are current.
  static constexpr const char* kNeedsRefit = "call refit() after moving, creating or destroying proxies";

  // What the insertion descent reads, in one 32-byte record: a node's fat box and its children (a copy
  // of links_, which queries read next to the tight boxes). The descent is a chain of dependent loads,
  // one per level (a node's record gives its children, whose records give their boxes and children),
  // where separate arrays for links, fat boxes and heights cost two to three per level.
  struct UpdateNode {
    Aabb fat;  // m
    std::uint32_t child[2] = {kNullNode, kNullNode};
  };
  static_assert(sizeof(UpdateNode) == 32, "UpdateNode is meant to fill half a cache line");
  struct Meta {
    std::uint32_t parent = kNullNode;  // the next free node for a free node
    std::int32_t height = -1;          // 0 leaf, -1 free
  };
  void set_child(std::uint32_t n, int i, std::uint32_t c) {
    links_[n].child[i] = c;
    nodes_[n].child[i] = c;
  }
  void set_children(std::uint32_t n, std::uint32_t c0, std::uint32_t c1) {
    set_child(n, 0, c0);
    set_child(n, 1, c1);
  }

  std::uint32_t allocate_node();
  void free_node(std::uint32_t node);
  void insert_leaf(std::uint32_t leaf);
  void remove_leaf(std::uint32_t leaf);
  std::uint32_t find_best_sibling(const Aabb& box) const;
  void fix_upwards(std::uint32_t node);
  std::uint32_t balance(std::uint32_t a);
  // kTight: judged on tight boxes, inside refit(); otherwise on fat boxes, during re-insertion.
  template <bool kTight>
  bool rotate(std::uint32_t a, float min_gain);
  void replace_child(std::uint32_t parent, std::uint32_t old_child, std::uint32_t new_child);
  void update_node(std::uint32_t node);
  // Marks `node` and its ancestors as needing a new tight box, stopping at the first one already marked
  // (its ancestors are marked too: a marked node's parent is always marked).
  void mark_up(std::uint32_t node) {
    while (node != kNullNode && !stale_[node]) {
      stale_[node] = 1;
      node = meta_[node].parent;
    }
  }
  Aabb fatten(const Aabb& box, const Vec3& displacement, float extra) const;
  template <bool kAll>
  void refit_subtree();
  // SAH weight of a subtree: its nodes' half areas summed, from the children's sums (a leaf's is its box's
  // half area). One expression, so validate() can recompute it bit for bit.
  float subtree_area(std::uint32_t c) const {
    return links_[c].child[0] == kNullNode ? half_area(boxes_[c]) : sah_[c];
  }
  float node_area_sum(std::uint32_t n) const {
    return half_area(boxes_[n]) + subtree_area(links_[n].child[0]) + subtree_area(links_[n].child[1]);
  }
  void guard_quality();
  std::uint32_t build_range(std::uint32_t begin, std::uint32_t end);
  std::uint32_t split_range(std::uint32_t begin, std::uint32_t end, std::uint32_t min_side);
  std::int32_t height_of(std::uint32_t node) const { return meta_[node].height; }

  Config config_;
  // Hot for traversal: what queries and refit read.
  std::vector<Aabb> boxes_;  // tight
  std::vector<Link> links_;
  // Hot for updates.
  std::vector<UpdateNode> nodes_;
  std::vector<Meta> meta_;
  // Internal nodes whose tight box is out of date (1), or being refitted (2); always 0 for leaves.
  std::vector<std::uint8_t> stale_;
  // Per internal node: the sum of half areas over its subtree (m²), kept by refit().
  std::vector<float> sah_;
  // Cold.
  std::vector<std::uint32_t> generation_;
  std::vector<std::uint32_t> users_;
  std::uint32_t root_ = kNullNode;
  std::uint32_t free_ = kNullNode;
  std::uint32_t proxies_ = 0;
  std::uint32_t free_count_ = 0;
  bool dirty_ = false;
  std::uint32_t refits_ = 0;
  std::vector<std::uint32_t> scratch_;  // refit stack, kept to avoid allocation per frame
  // Leaves moved inside their fat boxes since the last refit (not yet marked), or refit_all_ once
  // there were more of them than nodes.
  std::vector<std::uint32_t> moved_;
  bool refit_all_ = false;
  // The quality guard's reference: cost and leaf count right after the last rebuild (0: none yet).
  double reference_cost_ = 0;
  std::uint32_t reference_leaves_ = 0;
  std::uint32_t rebuilds_ = 0;
  // Rebuild scratch: the leaves with their tight boxes and centroids, reordered in place by the splits.
  struct BuildItem {
    Aabb box;
    Vec3 centre;
    std::uint32_t id;
  };
  std::vector<BuildItem> build_;
};

}  // namespace cw::spatial
