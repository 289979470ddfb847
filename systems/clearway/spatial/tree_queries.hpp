// The queries, written once over the hot arrays that both trees share (TreeView): boxes and child links
// in two compact arrays, the user ids in a third that only leaves read.
//
// Every query is a depth-first traversal that prunes a subtree when its box fails the same predicate the
// brute-force loop applies to each object (geometry.hpp). Those predicates are monotone in the box, so
// pruning never drops an object that brute force would report, and the answers agree exactly.
//
// The frustum query uses plane masking (Assarsson & Möller 2000): a plane whose inside half-space holds a
// node's whole box holds its children's boxes too, so it is not tested again below that node; a node
// inside all six planes reports its subtree without a test. With FrustumOptions::last_plane it also uses
// their plane coherence: the plane that rejected a node last frame most likely rejects it again, so it
// is tested first. Only the order of the tests changes, so the answer and the nodes visited are exactly
// those without it.
//
// The set queries append in traversal order; the ray and nearest queries keep a running best, so
// SceneHierarchy can run them over the static and the dynamic part in turn.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "clearway/spatial/geometry.hpp"

namespace cw::spatial {

inline constexpr std::uint32_t kNullNode = 0xFFFFFFFFu;

// The children of a node. A leaf has child[0] == kNullNode; every internal node has two children.
struct Link {
  std::uint32_t child[2] = {kNullNode, kNullNode};
};

// Plane-test counts of frustum queries (one test: one plane against one box).
struct FrustumStats {
  std::uint64_t plane_tests = 0;
  std::uint64_t nodes_visited = 0;
};

struct FrustumOptions {
  // Plane coherence state, owned by the caller and indexed by node id: the plane (0-5) that last rejected
  // each node. Size it by the structure's node_capacity(); any contents are valid (a value above 5 means
  // "none"), so it needs no clearing when nodes are recycled. Empty: no coherence.
  std::span<std::uint8_t> last_plane;
  FrustumStats* stats = nullptr;  // when given, the counts are added to it
};

struct TreeView {
  const Aabb* boxes = nullptr;           // tight box of every node
  const Link* links = nullptr;           // children of every node
  const std::uint32_t* users = nullptr;  // user id of every leaf
  std::uint32_t root = kNullNode;
};

namespace detail {
void query_frustum(const TreeView& t, const Frustum& f, std::vector<std::uint32_t>& out);
// `last_plane` (may be null) is indexed by the view's node index.
void query_frustum(const TreeView& t, const Frustum& f, std::vector<std::uint32_t>& out,
                   std::uint8_t* last_plane, FrustumStats* stats);
void query_aabb(const TreeView& t, const Aabb& box, std::vector<std::uint32_t>& out);
void query_sphere(const TreeView& t, const Sphere& s, std::vector<std::uint32_t>& out);
// Keeps the closest hit in `best` (by t, then user id).
void raycast_closest(const TreeView& t, const RaySlab& ray, RayHit& best);
void raycast_all(const TreeView& t, const RaySlab& ray, std::vector<RayHit>& out);
// `heap` is a max-heap under closer() of at most k entries; finish_nearest sorts it ascending.
void nearest_k(const TreeView& t, const Vec3& p, std::uint32_t k, std::vector<Nearest>& heap);
void finish_nearest(std::vector<Nearest>& heap);
void finish_ray_hits(std::vector<RayHit>& hits);
// SAH cost (MacDonald & Booth 1990) with unit traversal and intersection costs and one object per leaf:
// the sum of every node's half area over the root's. Zero for an empty tree.
double sah_cost(const TreeView& t);
}  // namespace detail

}  // namespace cw::spatial
