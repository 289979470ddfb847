#include "clearway/spatial/dynamic_tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "clearway/platform/assert.hpp"
#include "clearway/spatial/debug_validate.hpp"

namespace cw::spatial {

namespace {
Status stale(const char* op, ProxyId id) {
  return {Errc::stale_proxy, std::string(op) + ": proxy {index " + std::to_string(id.index) +
                                        ", generation " + std::to_string(id.generation) +
                                        "} is stale or was never created"};
}
Status broken(const std::string& what) {
  return {Errc::invalid_tree, "DynamicTree::validate: " + what};
}
std::string node_name(std::uint32_t n) {
  return "node " + std::to_string(n);
}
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
    nodes_.resize(grown);
    meta_.resize(grown);
    stale_.resize(grown, 0);
    sah_.resize(grown, 0.0f);
    generation_.resize(grown, 0);
    users_.resize(grown, kNullNode);
    for (std::uint32_t i = old; i < grown; ++i) meta_[i].parent = i + 1 < grown ? i + 1 : kNullNode;
    free_ = old;
    free_count_ += grown - old;
  }
  const std::uint32_t n = free_;
  free_ = meta_[n].parent;
  --free_count_;
  meta_[n].parent = kNullNode;
  set_children(n, kNullNode, kNullNode);
  meta_[n].height = 0;
  stale_[n] = 0;
  users_[n] = kNullNode;
  return n;
}

void DynamicTree::free_node(std::uint32_t node) {
  meta_[node].parent = free_;
  set_children(node, kNullNode, kNullNode);
  meta_[node].height = -1;
  stale_[node] = 0;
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

Status DynamicTree::create_proxy(const Aabb& box, std::uint32_t user, ProxyId& out) {
  if (!box_is_sound(box)) return check_box(box, "create_proxy", user);
  const std::uint32_t leaf = allocate_node();
  boxes_[leaf] = box;
  nodes_[leaf].fat = fatten(box, Vec3{}, 0.0f);
  users_[leaf] = user;
  insert_leaf(leaf);
  ++proxies_;
  dirty_ = true;
  out = ProxyId{leaf, generation_[leaf]};
  CW_SPATIAL_VALIDATE(*this);
  return Status::ok();
}

Status DynamicTree::destroy_proxy(ProxyId id) {
  if (!valid(id)) return stale("destroy_proxy", id);
  remove_leaf(id.index);
  free_node(id.index);
  --proxies_;
  dirty_ = true;
  CW_SPATIAL_VALIDATE(*this);
  return Status::ok();
}

Status DynamicTree::move_proxy(ProxyId id, const Aabb& box, bool* reinserted) {
  if (reinserted) *reinserted = false;
  if (!valid(id)) return stale("move_proxy", id);
  const std::uint32_t leaf = id.index;
  if (!box_is_sound(box)) return check_box(box, "move_proxy", users_[leaf]);
  const Vec3 c0 = boxes_[leaf].centre(), c1 = box.centre();
  const Vec3 d{c1.x - c0.x, c1.y - c0.y, c1.z - c0.z};
  boxes_[leaf] = box;
  dirty_ = true;
  if (contains(nodes_[leaf].fat, box)) {
    // Its ancestors' tight boxes are marked stale in refit(), which first decides whether marking pays.
    if (!refit_all_) {
      if (moved_.size() < node_capacity()) {
        moved_.push_back(leaf);
      } else {
        refit_all_ = true;  // more moves than nodes: refit() refits everything anyway
      }
    }
    // As Box2D v2.4, keep the fat box unless it is far larger than a fresh one would be (a car that
    // stopped after a fast stretch): here, longer on some axis by more than eight margins. Only sizes
    // are compared, so a fat box that the car is still driving through is kept.
    const Aabb& fat = nodes_[leaf].fat;
    const float slack = 10.0f * config_.margin;  // the fresh box's own 2 margins, plus 8
    bool oversized = false;
    for (int i = 0; i < 3; ++i) {
      const float reach = config_.prediction * d[i];
      const float stretch =
          reach >= -config_.max_reach && reach <= config_.max_reach ? std::fabs(reach) : 0.0f;
      oversized |= (fat.max[i] - fat.min[i]) > (box.max[i] - box.min[i]) + stretch + slack;
    }
    if (!oversized) return Status::ok();
  }
  remove_leaf(leaf);
  nodes_[leaf].fat = fatten(box, d, 0.0f);
  insert_leaf(leaf);
  if (reinserted) *reinserted = true;
  CW_SPATIAL_VALIDATE(*this);
  return Status::ok();
}

void DynamicTree::replace_child(std::uint32_t parent, std::uint32_t old_child, std::uint32_t new_child) {
  if (links_[parent].child[0] == old_child) {
    set_child(parent, 0, new_child);
  } else {
    CW_ASSERT(links_[parent].child[1] == old_child, "replace_child: not a child of this parent");
    set_child(parent, 1, new_child);
  }
}

void DynamicTree::update_node(std::uint32_t n) {
  const std::uint32_t a = links_[n].child[0], b = links_[n].child[1];
  meta_[n].height = 1 + (meta_[a].height > meta_[b].height ? meta_[a].height : meta_[b].height);
  nodes_[n].fat = merge(nodes_[a].fat, nodes_[b].fat);
}

std::uint32_t DynamicTree::find_best_sibling(const Aabb& d) const {
  // Branch and bound over the SAH cost of inserting `d` as the sibling of a node (Bittner et al. 2012;
  // Box2D v3 b2FindBestSibling): the cost is the new parent's area plus the area growth of every
  // ancestor. Only a node of height ≤ 1 (a leaf, or a node whose children are both leaves) may become
  // the sibling, so the new parent (heights ≤ 1 and 0) is balanced and the AVL rebalancing on the way
  // up needs one rotation per node. Reads only nodes_: see UpdateNode.
  const float area_d = half_area(d);
  std::uint32_t index = root_;
  float direct = half_area(merge(nodes_[root_].fat, d));
  float inherited = 0;
  std::uint32_t best = kNullNode;
  float best_cost = std::numeric_limits<float>::infinity();
  while (true) {
    const UpdateNode& node = nodes_[index];
    if (node.child[0] == kNullNode) {  // a leaf: only the root can get here
      best = index;
      break;
    }
    const std::uint32_t c[2] = {node.child[0], node.child[1]};
    const UpdateNode* cn[2] = {&nodes_[c[0]], &nodes_[c[1]]};
    const bool leaf[2] = {cn[0]->child[0] == kNullNode, cn[1]->child[0] == kNullNode};
    if (leaf[0] && leaf[1]) {  // height 1
      const float cost = direct + inherited;
      if (cost < best_cost) {
        best = index;
        best_cost = cost;
      }
    }
    inherited += direct - half_area(node.fat);
    float lower[2], direct_c[2];
    for (int i = 0; i < 2; ++i) {
      direct_c[i] = half_area(merge(cn[i]->fat, d));
      if (leaf[i]) {
        const float cost = direct_c[i] + inherited;
        if (cost < best_cost) {
          best = c[i];
          best_cost = cost;
        }
        lower[i] = std::numeric_limits<float>::infinity();
      } else {
        const float shrink = area_d - half_area(cn[i]->fat);
        lower[i] = inherited + direct_c[i] + (shrink < 0.0f ? shrink : 0.0f);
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
    meta_[leaf].parent = kNullNode;
    return;
  }
  const std::uint32_t sibling = find_best_sibling(nodes_[leaf].fat);
  const std::uint32_t old_parent = meta_[sibling].parent;
  const std::uint32_t np = allocate_node();
  meta_[np].parent = old_parent;
  set_children(np, sibling, leaf);
  if (old_parent != kNullNode) {
    replace_child(old_parent, sibling, np);
  } else {
    root_ = np;
  }
  meta_[sibling].parent = np;
  meta_[leaf].parent = np;
  update_node(np);
  stale_[np] = 1;
  mark_up(old_parent);
  rotate<false>(np, 0.0f);  // whether it rotated does not matter here
  fix_upwards(old_parent);
}

void DynamicTree::remove_leaf(std::uint32_t leaf) {
  if (leaf == root_) {
    root_ = kNullNode;
    return;
  }
  const std::uint32_t p = meta_[leaf].parent;
  const std::uint32_t gp = meta_[p].parent;
  const std::uint32_t sibling = links_[p].child[0] == leaf ? links_[p].child[1] : links_[p].child[0];
  meta_[leaf].parent = kNullNode;
  if (gp != kNullNode) {
    replace_child(gp, p, sibling);
    meta_[sibling].parent = gp;
    free_node(p);
    stale_[gp] = 1;
    mark_up(meta_[gp].parent);
    fix_upwards(gp);
  } else {
    root_ = sibling;
    meta_[sibling].parent = kNullNode;
    free_node(p);
  }
}

void DynamicTree::fix_upwards(std::uint32_t node) {
  while (node != kNullNode) {
    const std::int32_t old_height = meta_[node].height;
    const Aabb old_fat = nodes_[node].fat;
    const std::uint32_t balanced = balance(node);
    update_node(balanced);
    const bool rotated = rotate<false>(balanced, 0.0f);
    // Nothing above can change once a node keeps its place, height and fat box: every ancestor's
    // height and box are functions of its children's. This early out keeps a re-insertion local.
    if (balanced == node && !rotated && meta_[node].height == old_height && nodes_[node].fat == old_fat)
      return;
    node = meta_[balanced].parent;
  }
}

std::uint32_t DynamicTree::balance(std::uint32_t a) {
  // Box2D v2.4 b2DynamicTree::Balance: when one child is two levels taller, it takes a's place, keeps
  // its taller child and gives the shorter one to a. With both subtrees balanced and the imbalance
  // exactly 2 (one insertion or removal below), both a and its new parent come out balanced.
  if (meta_[a].height < 2) return a;
  const std::uint32_t b = links_[a].child[0], c = links_[a].child[1];
  const int bal = meta_[c].height - meta_[b].height;
  if (bal >= -1 && bal <= 1) return a;
  const int side = bal > 1 ? 1 : 0;
  const std::uint32_t x = links_[a].child[side];
  const std::uint32_t f = links_[x].child[0], g = links_[x].child[1];
  // With equal heights either grandchild may go down; the one that makes a's new box smaller does.
  const std::uint32_t y = links_[a].child[1 - side];
  const bool keep_f = meta_[f].height != meta_[g].height ? meta_[f].height > meta_[g].height
                                                         : half_area(merge(nodes_[y].fat, nodes_[g].fat)) <=
                                                               half_area(merge(nodes_[y].fat, nodes_[f].fat));
  const std::uint32_t big = keep_f ? f : g, small = keep_f ? g : f;
  const std::uint32_t up = meta_[a].parent;
  meta_[x].parent = up;
  if (up != kNullNode) {
    replace_child(up, a, x);
  } else {
    root_ = x;
  }
  meta_[a].parent = x;
  set_children(x, a, big);
  set_child(a, side, small);
  meta_[small].parent = a;
  update_node(a);
  update_node(x);
  stale_[a] = 1;  // both lost or gained a child; x's parent `up` is marked when a was
  stale_[x] = 1;
  mark_up(up);
  dirty_ = true;
  return x;
}

template <bool kTight>
bool DynamicTree::rotate(std::uint32_t a, float min_gain) {
  // Tree rotations (Kopta, Ize, Spjut, Brunvand, Davis & Kensler 2012; Box2D v3 b2RotateNodes): swap a
  // child with a grandchild on the other side when that shrinks the surface area of the node that
  // changes. a's own box holds the same leaves either way. A swap is only taken when it keeps both
  // changed nodes balanced and leaves a's height as it was, so the AVL rebalancing above is unaffected.
  if (meta_[a].height < 2) return false;
  const auto box = [this](std::uint32_t n) -> const Aabb& { return kTight ? boxes_[n] : nodes_[n].fat; };
  float best_gain = 0;
  int best_side = -1, best_grand = -1;
  for (int side = 0; side < 2; ++side) {
    // `side` is the child that keeps its place and loses a grandchild; the other child moves down.
    const std::uint32_t down = links_[a].child[1 - side];
    const std::uint32_t s = links_[a].child[side];
    if (meta_[s].height == 0) continue;
    const float area_s = half_area(box(s));
    for (int gi = 0; gi < 2; ++gi) {
      const std::uint32_t up = links_[s].child[gi], keep = links_[s].child[1 - gi];
      const int h_s = 1 + (meta_[down].height > meta_[keep].height ? meta_[down].height : meta_[keep].height);
      if (std::abs(meta_[down].height - meta_[keep].height) > 1 || std::abs(meta_[up].height - h_s) > 1)
        continue;
      if (1 + (meta_[up].height > h_s ? meta_[up].height : h_s) != meta_[a].height) continue;
      const float gain = area_s - half_area(merge(box(down), box(keep)));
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
  set_child(a, 1 - best_side, up);
  meta_[up].parent = a;
  set_child(s, best_grand, down);
  meta_[down].parent = s;
  update_node(s);
  update_node(a);
  if (kTight) {
    // Called on a node whose subtree is refitted: s gets its tight box now, a right after.
    boxes_[s] = merge(boxes_[down], boxes_[links_[s].child[1 - best_grand]]);
    sah_[s] = node_area_sum(s);
  } else {
    stale_[s] = 1;
    stale_[a] = 1;
    mark_up(meta_[a].parent);
    dirty_ = true;
  }
  return true;
}

void DynamicTree::refit() {
  if (!dirty_) return;
  dirty_ = false;
  // When many leaves moved (the usual frame: every car drives), nearly every internal node needs a new
  // box, and walking up from each moved leaf to mark its ancestors costs a dependent load per level for
  // nothing; refit them all. When few moved (parked cars, a traffic jam), mark their paths and refit
  // only those. One in eight is where, with 10,000 cars (spatial_bench), marking starts to cost more
  // than it saves.
  const bool all = refit_all_ || moved_.size() * 8 >= proxies_;
  if (!all) {
    for (const std::uint32_t leaf : moved_) {
      // A leaf moved and later destroyed (its node free, or reused) needs nothing; marking a reused
      // node's parent is only extra work.
      if (meta_[leaf].height >= 0) mark_up(meta_[leaf].parent);
    }
  }
  moved_.clear();
  refit_all_ = false;
  if (root_ == kNullNode || links_[root_].child[0] == kNullNode) return;
  if (all) {
    refit_subtree<true>();
  } else if (stale_[root_]) {
    refit_subtree<false>();
  }
  guard_quality();
  CW_SPATIAL_VALIDATE(*this);
}

double DynamicTree::tracked_sah_cost() const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  if (root_ == kNullNode) return 0;
  const double root_area = half_area(boxes_[root_]);
  return root_area > 0 ? double(subtree_area(root_)) / root_area : 0.0;
}

template <bool kAll>
void DynamicTree::refit_subtree() {
  const bool rotate_now = config_.rotation_period > 0 && ++refits_ % config_.rotation_period == 0;
  // Depth first, children before parents, over every internal node (kAll) or the marked ones only: a
  // subtree none of whose leaves moved keeps its boxes and is not entered. A node is pushed marked 1
  // (kAll marks it on the way down), re-marked 2 once its children are pushed above it, and refitted
  // when it surfaces again.
  scratch_.clear();
  scratch_.push_back(root_);
  if (kAll) stale_[root_] = 1;
  while (!scratch_.empty()) {
    const std::uint32_t n = scratch_.back();
    const Link& l = links_[n];
    if (stale_[n] == 1) {
      stale_[n] = 2;
      for (const std::uint32_t c : l.child) {
        if (kAll) {
          if (links_[c].child[0] == kNullNode) continue;
          stale_[c] = 1;
        } else if (!stale_[c]) {
          continue;
        }
        scratch_.push_back(c);
      }
      continue;
    }
    scratch_.pop_back();
    // Every node below n is refitted by now, so a rotation can be judged on the tight boxes, the ones
    // that traversal pays for (Kopta et al. 2012 rotate the whole tree each frame the same way). n's
    // leaves, height and box stay the same, so nothing above notices.
    if (rotate_now && meta_[n].height >= 2) rotate<true>(n, config_.min_rotation_gain);
    boxes_[n] = merge(boxes_[l.child[0]], boxes_[l.child[1]]);
    sah_[n] = node_area_sum(n);
    stale_[n] = 0;
  }
}

Status DynamicTree::validate() const {
  const std::uint32_t cap = node_capacity();
  // The free list: only free nodes, no cycle, and as long as the count says.
  std::uint32_t listed = 0;
  for (std::uint32_t n = free_; n != kNullNode; n = meta_[n].parent) {
    if (n >= cap) return broken("free list points outside the pool at " + node_name(n));
    if (meta_[n].height != -1) return broken("free list holds " + node_name(n) + ", which is in use");
    if (++listed > cap) return broken("free list has a cycle");
  }
  if (listed != free_count_) {
    return broken("free list has " + std::to_string(listed) + " nodes, the count says " +
                  std::to_string(free_count_));
  }
  std::uint32_t marked_free = 0;
  for (std::uint32_t n = 0; n < cap; ++n) marked_free += meta_[n].height == -1 ? 1u : 0u;
  if (marked_free != listed) return broken("a node is marked free but not on the free list");

  if (root_ == kNullNode) {
    if (proxies_ != 0) return broken("empty tree with a proxy count of " + std::to_string(proxies_));
    if (listed != cap) return broken("empty tree with nodes in use");
    return Status::ok();
  }
  if (root_ >= cap || meta_[root_].height < 0) return broken("root is not a node in use");
  if (meta_[root_].parent != kNullNode) return broken("root has a parent");

  std::vector<std::uint8_t> seen(cap, 0);
  std::vector<std::uint32_t> stack{root_};
  std::uint32_t reached = 0, leaves = 0;
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    if (seen[n]) return broken(node_name(n) + " is reached twice");
    seen[n] = 1;
    ++reached;
    if (meta_[n].height < 0) return broken(node_name(n) + " is in the tree and on the free list");
    const Link& l = links_[n];
    if (nodes_[n].child[0] != l.child[0] || nodes_[n].child[1] != l.child[1]) {
      return broken(node_name(n) + ": the update copy of its children differs from links_");
    }
    if (stale_[n] && meta_[n].parent != kNullNode && !stale_[meta_[n].parent]) {
      return broken(node_name(n) + " is marked stale but its parent is not");
    }
    if (!dirty_ && stale_[n]) return broken(node_name(n) + " is marked stale in a refitted tree");
    if (l.child[0] == kNullNode) {
      if (l.child[1] != kNullNode) return broken(node_name(n) + " has one child");
      if (stale_[n]) return broken("leaf " + node_name(n) + " is marked stale");
      if (meta_[n].height != 0)
        return broken("leaf " + node_name(n) + " has height " + std::to_string(meta_[n].height));
      if (!contains(nodes_[n].fat, boxes_[n]))
        return broken("leaf " + node_name(n) + ": box outside its fat box");
      if (check_box(boxes_[n], "leaf", users_[n]).code() != Errc::ok) {
        return broken("leaf " + node_name(n) + " holds a bad box");
      }
      ++leaves;
      continue;
    }
    int h[2];
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t c = l.child[i];
      if (c >= cap) return broken(node_name(n) + " has a child outside the pool");
      if (meta_[c].parent != n)
        return broken(node_name(c) + " does not name " + node_name(n) + " as its parent");
      if (!contains(nodes_[n].fat, nodes_[c].fat))
        return broken(node_name(c) + ": fat box outside its parent's");
      if (!dirty_) {
        if (!contains(boxes_[n], boxes_[c])) return broken(node_name(c) + ": box outside its parent's");
      }
      h[i] = meta_[c].height;
      stack.push_back(c);
    }
    if (!dirty_ && !(boxes_[n] == merge(boxes_[l.child[0]], boxes_[l.child[1]]))) {
      return broken(node_name(n) + ": box is not the union of its children's");
    }
    if (!dirty_ && !(sah_[n] == node_area_sum(n))) {
      return broken(node_name(n) + ": the SAH sum the quality guard reads is out of date");
    }
    if (meta_[n].height != 1 + (h[0] > h[1] ? h[0] : h[1]))
      return broken(node_name(n) + " has a wrong height");
    if (std::abs(h[0] - h[1]) > 1) return broken(node_name(n) + " is out of balance");
  }
  if (reached + listed != cap) {
    return broken(std::to_string(cap - reached - listed) + " nodes are neither in the tree nor free");
  }
  if (leaves != proxies_) {
    return broken(std::to_string(leaves) + " leaves but " + std::to_string(proxies_) + " proxies");
  }
  if (meta_[root_].height > height_bound(leaves)) {
    return broken("height " + std::to_string(meta_[root_].height) + " exceeds the bound " +
                  std::to_string(height_bound(leaves)) + " for " + std::to_string(leaves) + " leaves");
  }
  return Status::ok();
}

}  // namespace cw::spatial
