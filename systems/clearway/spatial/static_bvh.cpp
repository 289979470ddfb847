#include "clearway/spatial/static_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "clearway/platform/assert.hpp"
#include "clearway/spatial/debug_validate.hpp"

namespace cw::spatial {

struct StaticBvh::Builder {
  static constexpr int kBins = 16;

  std::span<const StaticObject> objects;
  std::vector<Vec3> centres;
  std::vector<std::uint32_t> ids;
  std::vector<Aabb> boxes;
  std::vector<Link> links;
  std::vector<std::uint32_t> users;
  int height = 0;

  static int bin_of(float c, float lo, double scale) {
    const int b = static_cast<int>((double(c) - double(lo)) * scale);
    return b < 0 ? 0 : (b >= kBins ? kBins - 1 : b);
  }

  // Builds the subtree over ids[begin, end) and returns its node; nodes come out depth first.
  std::uint32_t node(std::uint32_t begin, std::uint32_t end, int depth) {
    const std::uint32_t n = static_cast<std::uint32_t>(links.size());
    links.emplace_back();
    boxes.emplace_back();
    users.push_back(kNullNode);
    height = depth > height ? depth : height;
    Aabb box = objects[ids[begin]].box;
    Aabb cb{centres[ids[begin]], centres[ids[begin]]};
    for (std::uint32_t i = begin + 1; i < end; ++i) {
      box = merge(box, objects[ids[i]].box);
      const Vec3& c = centres[ids[i]];
      cb = merge(cb, Aabb{c, c});
    }
    boxes[n] = box;
    if (end - begin == 1) {
      users[n] = objects[ids[begin]].user;
      return n;
    }
    std::uint32_t mid = split_sah(begin, end, cb, depth);
    if (mid == begin || mid == end) mid = split_median(begin, end, cb);
    const std::uint32_t left = node(begin, mid, depth + 1);
    const std::uint32_t right = node(mid, end, depth + 1);
    links[n].child[0] = left;
    links[n].child[1] = right;
    return n;
  }

  // The binned SAH split: for each axis, 16 bins over the centroid range, every bin boundary costed as
  // area(left)·count(left) + area(right)·count(right). Returns begin when no split applies.
  std::uint32_t split_sah(std::uint32_t begin, std::uint32_t end, const Aabb& cb, int depth) {
    if (depth >= kSahDepth) return begin;
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_bin = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const float lo = cb.min[axis], ext = cb.max[axis] - lo;
      if (!(ext > 0)) continue;
      const double scale = kBins / double(ext);
      std::uint32_t count[kBins] = {};
      Aabb bin_box[kBins];
      for (std::uint32_t i = begin; i < end; ++i) {
        const int b = bin_of(centres[ids[i]][axis], lo, scale);
        bin_box[b] = count[b]++ ? merge(bin_box[b], objects[ids[i]].box) : objects[ids[i]].box;
      }
      double right_area[kBins];
      std::uint32_t right_count[kBins];
      Aabb acc{};
      std::uint32_t acc_n = 0;
      for (int b = kBins - 1; b > 0; --b) {
        if (count[b]) acc = acc_n ? merge(acc, bin_box[b]) : bin_box[b];
        acc_n += count[b];
        right_area[b] = acc_n ? half_area(acc) : 0.0;
        right_count[b] = acc_n;
      }
      acc_n = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        if (count[b]) acc = acc_n ? merge(acc, bin_box[b]) : bin_box[b];
        acc_n += count[b];
        const std::uint32_t rn = right_count[b + 1];
        if (acc_n == 0 || rn == 0) continue;
        const double cost = double(half_area(acc)) * acc_n + right_area[b + 1] * rn;
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = b;
        }
      }
    }
    if (best_axis < 0) return begin;
    const float lo = cb.min[best_axis];
    const double scale = kBins / double(cb.max[best_axis] - lo);
    auto* first = ids.data() + begin;
    auto* last = ids.data() + end;
    auto* m = std::partition(
        first, last, [&](std::uint32_t id) { return bin_of(centres[id][best_axis], lo, scale) <= best_bin; });
    return static_cast<std::uint32_t>(m - ids.data());
  }

  // Half the objects on each side, by centroid along the longest centroid extent (by index order when
  // every centroid coincides, e.g. all cars at one point).
  std::uint32_t split_median(std::uint32_t begin, std::uint32_t end, const Aabb& cb) {
    const std::uint32_t mid = begin + (end - begin) / 2;
    int axis = 0;
    float ext = cb.max.x - cb.min.x;
    if (cb.max.y - cb.min.y > ext) axis = 1, ext = cb.max.y - cb.min.y;
    if (cb.max.z - cb.min.z > ext) axis = 2, ext = cb.max.z - cb.min.z;
    if (ext > 0) {
      std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                       [&](std::uint32_t a, std::uint32_t b) {
                         const float ca = centres[a][axis], cb2 = centres[b][axis];
                         return ca < cb2 || (ca == cb2 && a < b);
                       });
    }
    return mid;
  }
};

int StaticBvh::height_bound(std::uint32_t objects) {
  int log2n = 0;
  while ((std::uint64_t{1} << log2n) < objects) ++log2n;
  return kSahDepth + log2n;
}

void StaticBvh::clear() {
  boxes_.clear();
  links_.clear();
  users_.clear();
  objects_ = 0;
  height_ = -1;
}

Status StaticBvh::build(std::span<const StaticObject> objects) {
  for (const StaticObject& o : objects) {
    if (Status s = check_box(o.box, "StaticBvh::build", o.user); !s) return s;
  }
  if (objects.empty()) {
    clear();
    return Status::ok();
  }
  Builder b;
  b.objects = objects;
  b.centres.reserve(objects.size());
  b.ids.resize(objects.size());
  for (std::uint32_t i = 0; i < objects.size(); ++i) {
    b.centres.push_back(objects[i].box.centre());
    b.ids[i] = i;
  }
  b.boxes.reserve(2 * objects.size() - 1);
  b.links.reserve(2 * objects.size() - 1);
  b.users.reserve(2 * objects.size() - 1);
  b.node(0, static_cast<std::uint32_t>(objects.size()), 0);  // the root, node 0
  boxes_ = std::move(b.boxes);
  links_ = std::move(b.links);
  users_ = std::move(b.users);
  objects_ = static_cast<std::uint32_t>(objects.size());
  height_ = b.height;
  CW_SPATIAL_VALIDATE(*this);
  return Status::ok();
}

void StaticBvh::query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                              const FrustumOptions& options) const {
  CW_ASSERT(options.last_plane.empty() || options.last_plane.size() >= node_count(),
            "FrustumOptions::last_plane holds fewer entries than node_count()");
  out.clear();
  // A too-short array in a release build turns coherence off rather than write past its end.
  std::uint8_t* last = options.last_plane.size() >= node_count() ? options.last_plane.data() : nullptr;
  detail::query_frustum(view(), f, out, last, options.stats);
}
void StaticBvh::query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const {
  out.clear();
  detail::query_aabb(view(), box, out);
}
void StaticBvh::query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const {
  out.clear();
  detail::query_sphere(view(), s, out);
}
RayHit StaticBvh::raycast_closest(const Ray& ray) const {
  RayHit best;
  detail::raycast_closest(view(), RaySlab(ray), best);
  return best;
}
void StaticBvh::raycast_all(const Ray& ray, std::vector<RayHit>& out) const {
  out.clear();
  detail::raycast_all(view(), RaySlab(ray), out);
  detail::finish_ray_hits(out);
}
void StaticBvh::nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const {
  out.clear();
  detail::nearest_k(view(), p, k, out);
  detail::finish_nearest(out);
}

Status StaticBvh::validate() const {
  auto broken = [](const std::string& what) {
    return Status{Errc::invalid_tree, "StaticBvh::validate: " + what};
  };
  const std::uint32_t count = node_count();
  if (count == 0) return objects_ == 0 ? Status::ok() : broken("objects but no nodes");
  if (count != 2 * objects_ - 1) return broken("node count is not 2n - 1");
  std::vector<std::uint8_t> seen(count, 0);
  struct Item {
    std::uint32_t node;
    int depth;
  };
  std::vector<Item> stack{{0, 0}};
  std::uint32_t leaves = 0;
  int max_depth = 0;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const std::uint32_t n = it.node;
    if (seen[n]) return broken("node " + std::to_string(n) + " is reached twice");
    seen[n] = 1;
    max_depth = it.depth > max_depth ? it.depth : max_depth;
    const Link& l = links_[n];
    if (l.child[0] == kNullNode) {
      if (l.child[1] != kNullNode) return broken("node " + std::to_string(n) + " has one child");
      ++leaves;
      continue;
    }
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t c = l.child[i];
      if (c >= count || c <= n) return broken("node " + std::to_string(n) + " has a bad child index");
      if (!contains(boxes_[n], boxes_[c])) return broken("node " + std::to_string(c) + " outside its parent");
      stack.push_back({c, it.depth + 1});
    }
    if (!(boxes_[n] == merge(boxes_[l.child[0]], boxes_[l.child[1]]))) {
      return broken("node " + std::to_string(n) + ": box is not the union of its children's");
    }
  }
  if (leaves != objects_) return broken("leaf count differs from the object count");
  if (max_depth != height_) return broken("stored height is wrong");
  if (height_ > height_bound(objects_)) return broken("height exceeds the bound");
  return Status::ok();
}

}  // namespace cw::spatial
