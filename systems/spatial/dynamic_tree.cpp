#include "spatial/dynamic_tree.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "platform/assert.hpp"

namespace cw::spatial {

namespace {
SpatialStatus stale(const char* op, ProxyId id) {
  return {SpatialErrc::stale_proxy, std::string(op) + ": proxy {index " + std::to_string(id.index) +
                                        ", generation " + std::to_string(id.generation) +
                                        "} is stale or was never created"};
}
SpatialStatus broken(const std::string& what) {
  return {SpatialErrc::invalid_tree, "DynamicTree::validate: " + what};
}
std::string node_name(std::uint32_t n) {
  return "node " + std::to_string(n);
}
constexpr const char* kNeedsRefit = "call refit() after moving, creating or destroying proxies";
}  // namespace

int DynamicTree::height_bound(std::uint32_t leaves) {
  // The largest h with Fib(h + 2) <= leaves: the fewest leaves of an AVL-balanced full binary tree of
  // height h satisfy L(0) = 1, L(1) = 2, L(h) = L(h − 1) + L(h − 2).
  if (leaves <= 1) return 0;
  std::uint64_t prev = 1, cur = 2;  // L(h − 1), L(h) for h = 1
  int h = 1;
  while (true) {
    const std::uint64_t next = prev + cur;
    if (next > leaves) return h;
    prev = cur;
    cur = next;
    ++h;
  }
}

std::uint32_t DynamicTree::allocate_node() {
  if (free_ == kNullNode) {
    const std::uint32_t old = node_capacity();
    const std::uint32_t grown = old < 16 ? 16 : old * 2;
    boxes_.resize(grown);
    links_.resize(grown);
    fat_.resize(grown);
    parent_.resize(grown);
    height_.resize(grown, -1);
    generation_.resize(grown, 0);
    users_.resize(grown, kNullNode);
    for (std::uint32_t i = old; i < grown; ++i) parent_[i] = i + 1 < grown ? i + 1 : kNullNode;
    free_ = old;
    free_count_ += grown - old;
  }
  const std::uint32_t n = free_;
  free_ = parent_[n];
  --free_count_;
  parent_[n] = kNullNode;
  links_[n] = Link{};
  height_[n] = 0;
  users_[n] = kNullNode;
  return n;
}

void DynamicTree::free_node(std::uint32_t node) {
  parent_[node] = free_;
  links_[node] = Link{};
  height_[node] = -1;
  ++generation_[node];
  users_[node] = kNullNode;
  free_ = node;
  ++free_count_;
}

Aabb DynamicTree::fatten(const Aabb& box, const Vec3& d, float extra) const {
  const float m = config_.margin + extra;
  float lo[3] = {box.min.x - m, box.min.y - m, box.min.z - m};
  float hi[3] = {box.max.x + m, box.max.y + m, box.max.z + m};
  for (int i = 0; i < 3; ++i) {
    const float s = config_.prediction * d[i];
    // A jump beyond max_reach is a teleport (a car re-entering the road), not motion to extrapolate.
    if (!(s >= -config_.max_reach && s <= config_.max_reach)) continue;
    if (s < 0) {
      lo[i] += s;
    } else {
      hi[i] += s;
    }
  }
  return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
}

SpatialStatus DynamicTree::create_proxy(const Aabb& box, std::uint32_t user, ProxyId& out) {
  if (SpatialStatus s = check_box(box, "create_proxy", user); !s) return s;
  const std::uint32_t leaf = allocate_node();
  boxes_[leaf] = box;
  fat_[leaf] = fatten(box, Vec3{}, 0.0f);
  users_[leaf] = user;
  insert_leaf(leaf);
  ++proxies_;
  dirty_ = true;
  out = ProxyId{leaf, generation_[leaf]};
  return SpatialStatus::ok();
}

SpatialStatus DynamicTree::destroy_proxy(ProxyId id) {
  if (!valid(id)) return stale("destroy_proxy", id);
  remove_leaf(id.index);
  free_node(id.index);
  --proxies_;
  dirty_ = true;
  return SpatialStatus::ok();
}

SpatialStatus DynamicTree::move_proxy(ProxyId id, const Aabb& box, bool* reinserted) {
  if (reinserted) *reinserted = false;
  if (!valid(id)) return stale("move_proxy", id);
  const std::uint32_t leaf = id.index;
  if (SpatialStatus s = check_box(box, "move_proxy", users_[leaf]); !s) return s;
  const Vec3 c0 = boxes_[leaf].centre(), c1 = box.centre();
  const Vec3 d{c1.x - c0.x, c1.y - c0.y, c1.z - c0.z};
  boxes_[leaf] = box;
  dirty_ = true;
  if (contains(fat_[leaf], box)) {
    // As Box2D v2.4, keep the fat box unless it is far larger than a fresh one would be (a car that
    // stopped after a fast stretch): here, longer on some axis by more than eight margins. Only sizes
    // are compared, so a fat box that the car is still driving through is kept.
    const Aabb& fat = fat_[leaf];
    const float slack = 10.0f * config_.margin;  // the fresh box's own 2 margins, plus 8
    bool oversized = false;
    for (int i = 0; i < 3; ++i) {
      const float reach = config_.prediction * d[i];
      const float stretch =
          reach >= -config_.max_reach && reach <= config_.max_reach ? std::fabs(reach) : 0.0f;
      oversized |= (fat.max[i] - fat.min[i]) > (box.max[i] - box.min[i]) + stretch + slack;
    }
    if (!oversized) return SpatialStatus::ok();
  }
  remove_leaf(leaf);
  fat_[leaf] = fatten(box, d, 0.0f);
  insert_leaf(leaf);
  if (reinserted) *reinserted = true;
  return SpatialStatus::ok();
}

void DynamicTree::replace_child(std::uint32_t parent, std::uint32_t old_child, std::uint32_t new_child) {
  Link& l = links_[parent];
  if (l.child[0] == old_child) {
    l.child[0] = new_child;
  } else {
    CW_ASSERT(l.child[1] == old_child, "replace_child: not a child of this parent");
    l.child[1] = new_child;
  }
}

void DynamicTree::update_node(std::uint32_t n) {
  const std::uint32_t a = links_[n].child[0], b = links_[n].child[1];
  height_[n] = 1 + (height_[a] > height_[b] ? height_[a] : height_[b]);
  fat_[n] = merge(fat_[a], fat_[b]);
}

std::uint32_t DynamicTree::find_best_sibling(const Aabb& d) const {
  // Branch and bound over the SAH cost of inserting `d` as the sibling of a node (Bittner et al. 2012;
  // Box2D v3 b2FindBestSibling): the cost is the new parent's area plus the area growth of every
  // ancestor. Only a node of height ≤ 1 may become the sibling, so the new parent (heights ≤ 1 and 0)
  // is balanced and the AVL rebalancing on the way up needs one rotation per node.
  const float area_d = half_area(d);
  std::uint32_t index = root_;
  float direct = half_area(merge(fat_[root_], d));
  float inherited = 0;
  std::uint32_t best = kNullNode;
  float best_cost = std::numeric_limits<float>::infinity();
  while (true) {
    if (height_[index] <= 1) {
      const float cost = direct + inherited;
      if (cost < best_cost) {
        best = index;
        best_cost = cost;
      }
    }
    if (height_[index] == 0) break;
    inherited += direct - half_area(fat_[index]);
    const std::uint32_t c[2] = {links_[index].child[0], links_[index].child[1]};
    float lower[2], direct_c[2];
    bool leaf[2];
    for (int i = 0; i < 2; ++i) {
      direct_c[i] = half_area(merge(fat_[c[i]], d));
      leaf[i] = height_[c[i]] == 0;
      if (leaf[i]) {
        const float cost = direct_c[i] + inherited;
        if (cost < best_cost) {
          best = c[i];
          best_cost = cost;
        }
        lower[i] = std::numeric_limits<float>::infinity();
      } else {
        lower[i] = inherited + direct_c[i] + std::fmin(area_d - half_area(fat_[c[i]]), 0.0f);
      }
    }
    if (leaf[0] && leaf[1]) break;
    if (best != kNullNode && best_cost <= lower[0] && best_cost <= lower[1]) break;
    const int next = leaf[0] ? 1 : (leaf[1] ? 0 : (lower[1] < lower[0] ? 1 : 0));
    index = c[next];
    direct = direct_c[next];
  }
  CW_ASSERT(best != kNullNode, "find_best_sibling found no sibling");
  return best;
}

void DynamicTree::insert_leaf(std::uint32_t leaf) {
  if (root_ == kNullNode) {
    root_ = leaf;
    parent_[leaf] = kNullNode;
    return;
  }
  const std::uint32_t sibling = find_best_sibling(fat_[leaf]);
  const std::uint32_t old_parent = parent_[sibling];
  const std::uint32_t np = allocate_node();
  parent_[np] = old_parent;
  links_[np].child[0] = sibling;
  links_[np].child[1] = leaf;
  if (old_parent != kNullNode) {
    replace_child(old_parent, sibling, np);
  } else {
    root_ = np;
  }
  parent_[sibling] = np;
  parent_[leaf] = np;
  update_node(np);
  (void)rotate(np, fat_.data(), 0.0f);
  fix_upwards(old_parent);
}

void DynamicTree::remove_leaf(std::uint32_t leaf) {
  if (leaf == root_) {
    root_ = kNullNode;
    return;
  }
  const std::uint32_t p = parent_[leaf];
  const std::uint32_t gp = parent_[p];
  const std::uint32_t sibling = links_[p].child[0] == leaf ? links_[p].child[1] : links_[p].child[0];
  parent_[leaf] = kNullNode;
  if (gp != kNullNode) {
    replace_child(gp, p, sibling);
    parent_[sibling] = gp;
    free_node(p);
    fix_upwards(gp);
  } else {
    root_ = sibling;
    parent_[sibling] = kNullNode;
    free_node(p);
  }
}

void DynamicTree::fix_upwards(std::uint32_t node) {
  while (node != kNullNode) {
    const std::int32_t old_height = height_[node];
    const Aabb old_fat = fat_[node];
    const std::uint32_t balanced = balance(node);
    update_node(balanced);
    const bool rotated = rotate(balanced, fat_.data(), 0.0f);
    // Nothing above can change once a node keeps its place, height and fat box: every ancestor's
    // height and box are functions of its children's. This early out keeps a re-insertion local.
    if (balanced == node && !rotated && height_[node] == old_height && fat_[node] == old_fat) return;
    node = parent_[balanced];
  }
}

std::uint32_t DynamicTree::balance(std::uint32_t a) {
  // Box2D v2.4 b2DynamicTree::Balance: when one child is two levels taller, it takes a's place, keeps
  // its taller child and gives the shorter one to a. With both subtrees balanced and the imbalance
  // exactly 2 (one insertion or removal below), both a and its new parent come out balanced.
  if (height_[a] < 2) return a;
  const std::uint32_t b = links_[a].child[0], c = links_[a].child[1];
  const int bal = height_[c] - height_[b];
  if (bal >= -1 && bal <= 1) return a;
  const int side = bal > 1 ? 1 : 0;
  const std::uint32_t x = links_[a].child[side];
  const std::uint32_t f = links_[x].child[0], g = links_[x].child[1];
  // With equal heights either grandchild may go down; the one that makes a's new box smaller does.
  const std::uint32_t y = links_[a].child[1 - side];
  const bool keep_f = height_[f] != height_[g]
                          ? height_[f] > height_[g]
                          : half_area(merge(fat_[y], fat_[g])) <= half_area(merge(fat_[y], fat_[f]));
  const std::uint32_t big = keep_f ? f : g, small = keep_f ? g : f;
  const std::uint32_t up = parent_[a];
  parent_[x] = up;
  if (up != kNullNode) {
    replace_child(up, a, x);
  } else {
    root_ = x;
  }
  parent_[a] = x;
  links_[x].child[0] = a;
  links_[x].child[1] = big;
  links_[a].child[side] = small;
  parent_[small] = a;
  update_node(a);
  update_node(x);
  dirty_ = true;
  return x;
}

bool DynamicTree::rotate(std::uint32_t a, const Aabb* boxes, float min_gain) {
  // Tree rotations (Kopta, Ize, Spjut, Brunvand, Davis & Kensler 2012; Box2D v3 b2RotateNodes): swap a
  // child with a grandchild on the other side when that shrinks the surface area of the node that
  // changes. a's own box holds the same leaves either way. A swap is only taken when it keeps both
  // changed nodes balanced and leaves a's height as it was, so the AVL rebalancing above is unaffected.
  if (height_[a] < 2) return false;
  float best_gain = 0;
  int best_side = -1, best_grand = -1;
  for (int side = 0; side < 2; ++side) {
    // `side` is the child that keeps its place and loses a grandchild; the other child moves down.
    const std::uint32_t down = links_[a].child[1 - side];
    const std::uint32_t s = links_[a].child[side];
    if (height_[s] == 0) continue;
    const float area_s = half_area(boxes[s]);
    for (int gi = 0; gi < 2; ++gi) {
      const std::uint32_t up = links_[s].child[gi], keep = links_[s].child[1 - gi];
      const int h_s = 1 + (height_[down] > height_[keep] ? height_[down] : height_[keep]);
      if (std::abs(height_[down] - height_[keep]) > 1 || std::abs(height_[up] - h_s) > 1) continue;
      if (1 + (height_[up] > h_s ? height_[up] : h_s) != height_[a]) continue;
      const float gain = area_s - half_area(merge(boxes[down], boxes[keep]));
      if (gain > best_gain && gain > min_gain * area_s) {
        best_gain = gain;
        best_side = side;
        best_grand = gi;
      }
    }
  }
  if (best_side < 0) return false;
  const std::uint32_t s = links_[a].child[best_side];
  const std::uint32_t down = links_[a].child[1 - best_side];
  const std::uint32_t up = links_[s].child[best_grand];
  links_[a].child[1 - best_side] = up;
  parent_[up] = a;
  links_[s].child[best_grand] = down;
  parent_[down] = s;
  update_node(s);
  update_node(a);
  boxes_[s] = merge(boxes_[down], boxes_[links_[s].child[1 - best_grand]]);
  dirty_ = true;
  return true;
}

void DynamicTree::refit() {
  if (!dirty_) return;
  if (root_ == kNullNode) {
    dirty_ = false;
    return;
  }
  const bool rotate_now = config_.rotation_period > 0 && ++refits_ % config_.rotation_period == 0;
  // Breadth-first order puts every parent before its children; walking it backwards refits children
  // first.
  scratch_.clear();
  scratch_.push_back(root_);
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    const Link& l = links_[scratch_[i]];
    if (l.child[0] == kNullNode) continue;
    scratch_.push_back(l.child[0]);
    scratch_.push_back(l.child[1]);
  }
  for (std::size_t i = scratch_.size(); i-- > 0;) {
    const std::uint32_t n = scratch_[i];
    const Link& l = links_[n];
    if (l.child[0] == kNullNode) continue;
    // Every node below n is refitted by now, so a rotation can be judged on the tight boxes, the ones
    // that traversal pays for (Kopta et al. 2012 rotate the whole tree each frame the same way). n's
    // leaves, height and box stay the same, so nothing above notices.
    if (rotate_now && height_[n] >= 2) (void)rotate(n, boxes_.data(), config_.min_rotation_gain);
    boxes_[n] = merge(boxes_[l.child[0]], boxes_[l.child[1]]);
  }
  dirty_ = false;
}

void DynamicTree::query_frustum(const Frustum& f, std::vector<std::uint32_t>& out) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  out.clear();
  detail::query_frustum(view(), f, out);
}
void DynamicTree::query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  out.clear();
  detail::query_aabb(view(), box, out);
}
void DynamicTree::query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  out.clear();
  detail::query_sphere(view(), s, out);
}
RayHit DynamicTree::raycast_closest(const Ray& ray) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  RayHit best;
  detail::raycast_closest(view(), RaySlab(ray), best);
  return best;
}
void DynamicTree::raycast_all(const Ray& ray, std::vector<RayHit>& out) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  out.clear();
  detail::raycast_all(view(), RaySlab(ray), out);
  detail::finish_ray_hits(out);
}
void DynamicTree::nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  out.clear();
  detail::nearest_k(view(), p, k, out);
  detail::finish_nearest(out);
}
double DynamicTree::sah_cost() const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  return detail::sah_cost(view());
}

SpatialStatus DynamicTree::validate() const {
  const std::uint32_t cap = node_capacity();
  // The free list: only free nodes, no cycle, and as long as the count says.
  std::uint32_t listed = 0;
  for (std::uint32_t n = free_; n != kNullNode; n = parent_[n]) {
    if (n >= cap) return broken("free list points outside the pool at " + node_name(n));
    if (height_[n] != -1) return broken("free list holds " + node_name(n) + ", which is in use");
    if (++listed > cap) return broken("free list has a cycle");
  }
  if (listed != free_count_) {
    return broken("free list has " + std::to_string(listed) + " nodes, the count says " +
                  std::to_string(free_count_));
  }
  std::uint32_t marked_free = 0;
  for (std::uint32_t n = 0; n < cap; ++n) marked_free += height_[n] == -1 ? 1u : 0u;
  if (marked_free != listed) return broken("a node is marked free but not on the free list");

  if (root_ == kNullNode) {
    if (proxies_ != 0) return broken("empty tree with a proxy count of " + std::to_string(proxies_));
    if (listed != cap) return broken("empty tree with nodes in use");
    return SpatialStatus::ok();
  }
  if (root_ >= cap || height_[root_] < 0) return broken("root is not a node in use");
  if (parent_[root_] != kNullNode) return broken("root has a parent");

  std::vector<std::uint8_t> seen(cap, 0);
  std::vector<std::uint32_t> stack{root_};
  std::uint32_t reached = 0, leaves = 0;
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    if (seen[n]) return broken(node_name(n) + " is reached twice");
    seen[n] = 1;
    ++reached;
    if (height_[n] < 0) return broken(node_name(n) + " is in the tree and on the free list");
    const Link& l = links_[n];
    if (l.child[0] == kNullNode) {
      if (l.child[1] != kNullNode) return broken(node_name(n) + " has one child");
      if (height_[n] != 0)
        return broken("leaf " + node_name(n) + " has height " + std::to_string(height_[n]));
      if (!contains(fat_[n], boxes_[n])) return broken("leaf " + node_name(n) + ": box outside its fat box");
      if (check_box(boxes_[n], "leaf", users_[n]).code() != SpatialErrc::ok) {
        return broken("leaf " + node_name(n) + " holds a bad box");
      }
      ++leaves;
      continue;
    }
    int h[2];
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t c = l.child[i];
      if (c >= cap) return broken(node_name(n) + " has a child outside the pool");
      if (parent_[c] != n) return broken(node_name(c) + " does not name " + node_name(n) + " as its parent");
      if (!contains(fat_[n], fat_[c])) return broken(node_name(c) + ": fat box outside its parent's");
      if (!dirty_) {
        if (!contains(boxes_[n], boxes_[c])) return broken(node_name(c) + ": box outside its parent's");
      }
      h[i] = height_[c];
      stack.push_back(c);
    }
    if (!dirty_ && !(boxes_[n] == merge(boxes_[l.child[0]], boxes_[l.child[1]]))) {
      return broken(node_name(n) + ": box is not the union of its children's");
    }
    if (height_[n] != 1 + (h[0] > h[1] ? h[0] : h[1])) return broken(node_name(n) + " has a wrong height");
    if (std::abs(h[0] - h[1]) > 1) return broken(node_name(n) + " is out of balance");
  }
  if (reached + listed != cap) {
    return broken(std::to_string(cap - reached - listed) + " nodes are neither in the tree nor free");
  }
  if (leaves != proxies_) {
    return broken(std::to_string(leaves) + " leaves but " + std::to_string(proxies_) + " proxies");
  }
  if (height_[root_] > height_bound(leaves)) {
    return broken("height " + std::to_string(height_[root_]) + " exceeds the bound " +
                  std::to_string(height_bound(leaves)) + " for " + std::to_string(leaves) + " leaves");
  }
  return SpatialStatus::ok();
}

}  // namespace cw::spatial
