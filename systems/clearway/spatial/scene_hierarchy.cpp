#include "clearway/spatial/scene_hierarchy.hpp"

#include <string>

#include "clearway/platform/assert.hpp"
#include "clearway/spatial/debug_validate.hpp"

namespace cw::spatial {

Status SceneHierarchy::build_static(std::span<const StaticObject> objects) {
  Status s = static_.build(objects);
  if (s) refit_root();
  CW_SPATIAL_VALIDATE(*this);
  return s;
}

void SceneHierarchy::refit_root() {
  const bool has_static = static_.root() != kNullNode, has_dynamic = dynamic_.root() != kNullNode;
  if (has_static && has_dynamic) {
    root_box_ = merge(static_.box(static_.root()), dynamic_.box(dynamic_.root()));
  } else if (has_static) {
    root_box_ = static_.box(static_.root());
  } else if (has_dynamic) {
    root_box_ = dynamic_.box(dynamic_.root());
  } else {
    root_box_ = Aabb{};  // empty
  }
}

void SceneHierarchy::refit() {
  dynamic_.refit();
  refit_root();
  CW_SPATIAL_VALIDATE(*this);
}

void SceneHierarchy::query_frustum(const Frustum& f, std::vector<std::uint32_t>& out,
                                   const FrustumOptions& options) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  CW_ASSERT(options.last_plane.empty() || options.last_plane.size() >= node_capacity(),
            "FrustumOptions::last_plane holds fewer entries than node_capacity()");
  out.clear();
  // One array over the hierarchy's id space: the static part's node i is id 1 + i, the dynamic part's
  // node j is id dynamic_base() + j. A too-short array in a release build turns coherence off.
  std::uint8_t* last = options.last_plane.size() >= node_capacity() ? options.last_plane.data() : nullptr;
  detail::query_frustum(static_.view(), f, out, last ? last + 1 : nullptr, options.stats);
  detail::query_frustum(dynamic_.view(), f, out, last ? last + dynamic_base() : nullptr, options.stats);
}
void SceneHierarchy::query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  out.clear();
  detail::query_aabb(static_.view(), box, out);
  detail::query_aabb(dynamic_.view(), box, out);
}
void SceneHierarchy::query_sphere(const Sphere& s, std::vector<std::uint32_t>& out) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  out.clear();
  detail::query_sphere(static_.view(), s, out);
  detail::query_sphere(dynamic_.view(), s, out);
}
RayHit SceneHierarchy::raycast_closest(const Ray& ray) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  const RaySlab slab(ray);
  RayHit best;
  detail::raycast_closest(static_.view(), slab, best);
  detail::raycast_closest(dynamic_.view(), slab, best);
  return best;
}
void SceneHierarchy::raycast_all(const Ray& ray, std::vector<RayHit>& out) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  const RaySlab slab(ray);
  out.clear();
  detail::raycast_all(static_.view(), slab, out);
  detail::raycast_all(dynamic_.view(), slab, out);
  detail::finish_ray_hits(out);
}
void SceneHierarchy::nearest_k(const Vec3& p, std::uint32_t k, std::vector<Nearest>& out) const {
  CW_ASSERT(!needs_refit(), "call refit() before querying");
  out.clear();
  detail::nearest_k(static_.view(), p, k, out);
  detail::nearest_k(dynamic_.view(), p, k, out);
  detail::finish_nearest(out);
}

Status SceneHierarchy::validate() const {
  if (Status s = static_.validate(); !s) return s;
  if (Status s = dynamic_.validate(); !s) return s;
  auto broken = [](const char* what) {
    return Status{Errc::invalid_tree, std::string("SceneHierarchy::validate: ") + what};
  };
  if (needs_refit()) return Status::ok();
  const Children rc = children(kRoot);
  if (rc.count == 0) {
    if (!empty()) return broken("root without children in a non-empty hierarchy");
    return Status::ok();
  }
  Aabb u = box(rc.ids[0]);
  for (NodeId c : rc) u = merge(u, box(c));
  if (!(u == root_box_)) return broken("root box is not the union of its children's");
  for (NodeId c : rc) {
    if (c >= node_capacity()) return broken("a root child id is outside node_capacity()");
  }
  return Status::ok();
}

}  // namespace cw::spatial
