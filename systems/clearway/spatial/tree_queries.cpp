#include "clearway/spatial/tree_queries.hpp"

#include "clearway/platform/assert.hpp"
#include "clearway/spatial/dynamic_tree.hpp"

#include <algorithm>
#include <array>

namespace cw::spatial::detail {

namespace {

// A traversal stack that lives on the machine stack for any tree of sane height and spills to the heap
// only past 64 entries (a depth no tree here reaches; see the height bounds in the tree headers).
template <class T>
class Stack {
 public:
  bool empty() const { return size_ == 0; }
  void push(const T& v) {
    if (size_ < inline_.size()) {
      inline_[size_] = v;
    } else {
      spill_.push_back(v);
    }
    ++size_;
  }
  T pop() {
    --size_;
    if (size_ < inline_.size()) return inline_[size_];
    const T v = spill_.back();
    spill_.pop_back();
    return v;
  }

 private:
  std::array<T, 64> inline_;
  std::vector<T> spill_;
  std::size_t size_ = 0;
};

}  // namespace

namespace {
template <bool kCoherent>
void frustum_walk(const TreeView& t, const Frustum& f, std::vector<std::uint32_t>& out,
                  std::uint8_t* last_plane, FrustumStats& stats) {
  if (t.root == kNullNode) return;
  struct Item {
    std::uint32_t node;
    std::uint32_t mask;  // bit i set: plane i still has to be tested
  };
  std::uint64_t tests = 0, visited = 0;
  Stack<Item> stack;
  stack.push({t.root, 0x3Fu});
  while (!stack.empty()) {
    const Item it = stack.pop();
    ++visited;
    std::uint32_t mask = it.mask;
    if (mask != 0) {
      const Aabb& b = t.boxes[it.node];
      bool outside = false;
      std::uint32_t first = 6;
      if constexpr (kCoherent) {
        first = last_plane[it.node];
        if (first < 6 && (mask & (1u << first))) {
          ++tests;
          const Plane& p = f.planes[first];
          if (max_distance(p, b) < 0) continue;
          if (min_distance(p, b) >= 0) mask &= ~(1u << first);
        } else {
          first = 6;
        }
      }
      for (std::uint32_t i = 0; i < 6; ++i) {
        const std::uint32_t bit = 1u << i;
        if (!(mask & bit) || i == first) continue;
        ++tests;
        const Plane& p = f.planes[i];
        if (max_distance(p, b) < 0) {
          outside = true;
          if constexpr (kCoherent) last_plane[it.node] = static_cast<std::uint8_t>(i);
          break;
        }
        if (min_distance(p, b) >= 0) mask &= ~bit;
      }
      if (outside) continue;
    }
    const Link& l = t.links[it.node];
    if (l.child[0] == kNullNode) {
      out.push_back(t.users[it.node]);
      continue;
    }
    stack.push({l.child[1], mask});
    stack.push({l.child[0], mask});
  }
  stats.plane_tests += tests;
  stats.nodes_visited += visited;
}
}  // namespace

void query_frustum(const TreeView& t, const Frustum& f, std::vector<std::uint32_t>& out) {
  FrustumStats ignored;
  frustum_walk<false>(t, f, out, nullptr, ignored);
}

void query_frustum(const TreeView& t, const Frustum& f, std::vector<std::uint32_t>& out,
                   std::uint8_t* last_plane, FrustumStats* stats) {
  FrustumStats local;
  FrustumStats& s = stats ? *stats : local;
  if (last_plane) {
    frustum_walk<true>(t, f, out, last_plane, s);
  } else {
    frustum_walk<false>(t, f, out, nullptr, s);
  }
}

void query_aabb(const TreeView& t, const Aabb& box, std::vector<std::uint32_t>& out) {
  if (t.root == kNullNode) return;
  Stack<std::uint32_t> stack;
  stack.push(t.root);
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    if (!overlaps(t.boxes[n], box)) continue;
    const Link& l = t.links[n];
    if (l.child[0] == kNullNode) {
      out.push_back(t.users[n]);
      continue;
    }
    stack.push(l.child[1]);
    stack.push(l.child[0]);
  }
}

void query_sphere(const TreeView& t, const Sphere& s, std::vector<std::uint32_t>& out) {
  if (t.root == kNullNode) return;
  Stack<std::uint32_t> stack;
  stack.push(t.root);
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    if (!overlaps(t.boxes[n], s)) continue;
    const Link& l = t.links[n];
    if (l.child[0] == kNullNode) {
      out.push_back(t.users[n]);
      continue;
    }
    stack.push(l.child[1]);
    stack.push(l.child[0]);
  }
}

void raycast_closest(const TreeView& t, const RaySlab& ray, RayHit& best) {
  if (t.root == kNullNode) return;
  struct Item {
    std::uint32_t node;
    double t_enter;
  };
  Stack<Item> stack;
  double t0 = 0;
  if (!ray.hit(t.boxes[t.root], t0)) return;
  stack.push({t.root, t0});
  while (!stack.empty()) {
    const Item it = stack.pop();
    // Only a strictly farther box is pruned: an equal entry distance may still win the tie on user id.
    if (it.t_enter > best.t) continue;
    const Link& l = t.links[it.node];
    if (l.child[0] == kNullNode) {
      const RayHit cand{t.users[it.node], it.t_enter};
      if (closer(cand, best)) best = cand;
      continue;
    }
    double ta = 0, tb = 0;
    const bool ha = ray.hit(t.boxes[l.child[0]], ta);
    const bool hb = ray.hit(t.boxes[l.child[1]], tb);
    // Nearer child on top of the stack, so it is visited first and shrinks best.t early.
    if (ha && hb) {
      if (ta <= tb) {
        stack.push({l.child[1], tb});
        stack.push({l.child[0], ta});
      } else {
        stack.push({l.child[0], ta});
        stack.push({l.child[1], tb});
      }
    } else if (ha) {
      stack.push({l.child[0], ta});
    } else if (hb) {
      stack.push({l.child[1], tb});
    }
  }
}

void raycast_all(const TreeView& t, const RaySlab& ray, std::vector<RayHit>& out) {
  if (t.root == kNullNode) return;
  Stack<std::uint32_t> stack;
  stack.push(t.root);
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    double t0 = 0;
    if (!ray.hit(t.boxes[n], t0)) continue;
    const Link& l = t.links[n];
    if (l.child[0] == kNullNode) {
      out.push_back({t.users[n], t0});
      continue;
    }
    stack.push(l.child[1]);
    stack.push(l.child[0]);
  }
}

void finish_ray_hits(std::vector<RayHit>& hits) {
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return closer(a, b); });
}

void nearest_k(const TreeView& t, const Vec3& p, std::uint32_t k, std::vector<Nearest>& heap) {
  if (t.root == kNullNode || k == 0) return;
  const auto heap_less = [](const Nearest& a, const Nearest& b) { return closer(a, b); };
  struct Item {
    std::uint32_t node;
    double d2;
  };
  Stack<Item> stack;
  stack.push({t.root, distance2(t.boxes[t.root], p)});
  while (!stack.empty()) {
    const Item it = stack.pop();
    // Equal distance is not pruned: a smaller user id at the same distance still displaces the k-th.
    if (heap.size() == k && it.d2 > heap.front().distance2) continue;
    const Link& l = t.links[it.node];
    if (l.child[0] == kNullNode) {
      const Nearest cand{t.users[it.node], it.d2};
      if (heap.size() < k) {
        heap.push_back(cand);
        std::push_heap(heap.begin(), heap.end(), heap_less);
      } else if (closer(cand, heap.front())) {
        std::pop_heap(heap.begin(), heap.end(), heap_less);
        heap.back() = cand;
        std::push_heap(heap.begin(), heap.end(), heap_less);
      }
      continue;
    }
    const double da = distance2(t.boxes[l.child[0]], p);
    const double db = distance2(t.boxes[l.child[1]], p);
    if (da <= db) {
      stack.push({l.child[1], db});
      stack.push({l.child[0], da});
    } else {
      stack.push({l.child[0], da});
      stack.push({l.child[1], db});
    }
  }
}

void finish_nearest(std::vector<Nearest>& heap) {
  std::sort(heap.begin(), heap.end(), [](const Nearest& a, const Nearest& b) { return closer(a, b); });
}

double sah_cost(const TreeView& t) {
  if (t.root == kNullNode) return 0;
  double sum = 0;
  Stack<std::uint32_t> stack;
  stack.push(t.root);
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    sum += half_area(t.boxes[n]);
    const Link& l = t.links[n];
    if (l.child[0] == kNullNode) continue;
    stack.push(l.child[1]);
    stack.push(l.child[0]);
  }
  const double root_area = half_area(t.boxes[t.root]);
  // All objects at one point: every box has zero area and every tree is as good as any other.
  return root_area > 0 ? sum / root_area : 0.0;
}

}  // namespace cw::spatial::detail

namespace cw::spatial {

// ---- DynamicTree's queries: the walks above over its arrays ---------------------------------------

void DynamicTree::query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                                const FrustumOptions& options) const {
  CW_ASSERT(!dirty_, kNeedsRefit);
  CW_ASSERT(options.last_plane.empty() || options.last_plane.size() >= node_capacity(),
            "FrustumOptions::last_plane holds fewer entries than node_capacity()");
  out.clear();
  // A too-short array in a release build turns coherence off rather than write past its end.
  std::uint8_t* last = options.last_plane.size() >= node_capacity() ? options.last_plane.data() : nullptr;
  detail::query_frustum(view(), f, out, last, options.stats);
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

}  // namespace cw::spatial
