// The dynamic tree's full rebuild by binned SAH (Wald 2007), and the quality guard that calls it when the
// tracked SAH cost has drifted too far above the last rebuild's (dynamic_tree.hpp). The incremental
// operations (insert, remove, move, rotations, refit) are in dynamic_tree.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "clearway/platform/assert.hpp"
#include "clearway/spatial/debug_validate.hpp"
#include "clearway/spatial/dynamic_tree.hpp"

namespace cw::spatial {

void DynamicTree::guard_quality() {
  if (config_.rebuild_ratio <= 0 || proxies_ < config_.rebuild_min_leaves) return;
  const double n = proxies_, n_ref = reference_leaves_;
  // The SAH cost of a good tree grows about linearly with the leaf count when the leaves spread over
  // the same area (every level's nodes then cover about the same total area as the level above), so
  // the reference is scaled by it; a count that halved or doubled makes the reference meaningless.
  const bool stale_reference = reference_leaves_ == 0 || n > 2 * n_ref || 2 * n < n_ref;
  if (stale_reference || tracked_sah_cost() > config_.rebuild_ratio * reference_cost_ * (n / n_ref))
    rebuild();
}

namespace {
constexpr int kRebuildBins = 16;
int bin_of(float c, float lo, double scale) {
  const int b = static_cast<int>((double(c) - double(lo)) * scale);
  return b < 0 ? 0 : (b >= kRebuildBins ? kRebuildBins - 1 : b);
}
int ceil_log2(std::uint32_t n) {
  int h = 0;
  while ((std::uint64_t{1} << h) < n) ++h;
  return h;
}
}  // namespace

void DynamicTree::rebuild() {
  CW_ASSERT(!dirty_, kNeedsRefit);
  // Every internal node goes back to the free list (a new generation each); the leaves stay where they
  // are.
  build_.clear();
  for (std::uint32_t n = 0; n < node_capacity(); ++n) {
    if (meta_[n].height == 0) {
      build_.push_back({boxes_[n], boxes_[n].centre(), n});
    } else if (meta_[n].height > 0) {
      free_node(n);
    }
  }
  ++rebuilds_;
  if (build_.empty()) {
    root_ = kNullNode;
    return;
  }
  root_ = build_range(0, static_cast<std::uint32_t>(build_.size()));
  meta_[root_].parent = kNullNode;
  reference_cost_ = tracked_sah_cost();
  reference_leaves_ = proxies_;
  CW_SPATIAL_VALIDATE(*this);
}

std::uint32_t DynamicTree::build_range(std::uint32_t begin, std::uint32_t end) {
  const std::uint32_t n = end - begin;
  if (n == 1) return build_[begin].id;
  // A subtree of n leaves built at its minimal height H = ceil(log2 n) is AVL-balanced when both
  // children are, at their minimal heights, with heights H − 1 and H − 1 or H − 2: each side gets at
  // most 2^(H−1) leaves and, from H = 3 on, more than 2^(H−3).
  const int h = ceil_log2(n);
  std::uint32_t min_side = n > (1u << (h - 1)) ? n - (1u << (h - 1)) : 1u;
  if (h >= 3 && min_side < (1u << (h - 3)) + 1) min_side = (1u << (h - 3)) + 1;
  if (min_side < 1) min_side = 1;
  const std::uint32_t mid = split_range(begin, end, min_side);
  const std::uint32_t left = build_range(begin, mid);
  const std::uint32_t right = build_range(mid, end);
  const std::uint32_t node = allocate_node();
  set_children(node, left, right);
  meta_[left].parent = node;
  meta_[right].parent = node;
  meta_[node].height =
      1 + (meta_[left].height > meta_[right].height ? meta_[left].height : meta_[right].height);
  nodes_[node].fat = merge(nodes_[left].fat, nodes_[right].fat);
  boxes_[node] = merge(boxes_[left], boxes_[right]);
  sah_[node] = node_area_sum(node);
  return node;
}

std::uint32_t DynamicTree::split_range(std::uint32_t begin, std::uint32_t end, std::uint32_t min_side) {
  // Binned SAH as in StaticBvh, over only the bin boundaries that leave at least min_side leaves on
  // each side; the median of the longest centroid axis when none does.
  const std::uint32_t n = end - begin;
  BuildItem* first = build_.data() + begin;
  BuildItem* last = build_.data() + end;
  Aabb cb;
  for (const BuildItem* it = first; it != last; ++it) cb.grow(it->centre);
  // Only the longest centroid axis is binned (as in Wald 2007's fast builder): a third of the work of
  // binning all three, which is what a rebuild spends its time on, at a small cost in quality
  // (BM_rebuild_10k_cars reports the SAH ratio to StaticBvh, which bins all three).
  const Vec3 cext = cb.extent();
  int longest = 0;
  if (cext.y > cext[longest]) longest = 1;
  if (cext.z > cext[longest]) longest = 2;
  double scale[3] = {0.0, 0.0, 0.0};
  if (cext[longest] > 0) scale[longest] = kRebuildBins / double(cext[longest]);
  std::uint32_t count[3][kRebuildBins] = {};
  Aabb bin_box[3][kRebuildBins];
  if (scale[longest] > 0) {
    const float lo = cb.min[longest];
    const double sc = scale[longest];
    for (const BuildItem* it = first; it != last; ++it) {
      const int b = bin_of(it->centre[longest], lo, sc);
      ++count[longest][b];
      bin_box[longest][b] = merge(bin_box[longest][b], it->box);
    }
  }
  double best_cost = std::numeric_limits<double>::infinity();
  int best_axis = -1, best_bin = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (scale[axis] == 0.0) continue;
    double right_area[kRebuildBins];
    Aabb acc;
    for (int b = kRebuildBins - 1; b > 0; --b) {
      acc = merge(acc, bin_box[axis][b]);
      right_area[b] = acc.empty() ? 0.0 : double(half_area(acc));
    }
    acc = Aabb{};
    std::uint32_t left_n = 0;
    for (int b = 0; b < kRebuildBins - 1; ++b) {
      acc = merge(acc, bin_box[axis][b]);
      left_n += count[axis][b];
      if (left_n < min_side || n - left_n < min_side) continue;
      const double cost = double(half_area(acc)) * left_n + right_area[b + 1] * (n - left_n);
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_bin = b;
      }
    }
  }
  if (best_axis >= 0) {
    const float lo = cb.min[best_axis];
    const double sc = scale[best_axis];
    BuildItem* m = std::partition(
        first, last, [&](const BuildItem& it) { return bin_of(it.centre[best_axis], lo, sc) <= best_bin; });
    return static_cast<std::uint32_t>(m - build_.data());
  }
  const int axis = longest;
  std::nth_element(first, first + n / 2, last, [axis](const BuildItem& a, const BuildItem& b) {
    return a.centre[axis] < b.centre[axis] || (a.centre[axis] == b.centre[axis] && a.id < b.id);
  });
  return begin + n / 2;
}

}  // namespace cw::spatial
