#include "clearway/spatial/spatial_update.hpp"

#include <algorithm>

#include "clearway/ecs/world.hpp"
#include "clearway/platform/assert.hpp"
#include "clearway/spatial/components.hpp"

namespace cw::spatial {

void SpatialUpdate::reject(const Status& s) {
  ++stats_.rejected;
  last_error_ = s.message();
}

void SpatialUpdate::operator()(ecs::World& world, const ecs::FrameTime&) {
  DynamicTree& tree = hierarchy_.dynamic();
  stats_ = SpatialUpdateStats{};
  // Stamps start at 1 so that a fresh seen_ entry (0) never counts as claimed.
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0u);
    stamp_ = 1;
  }
  pending_.clear();
  auto claim = [&](std::uint32_t node) {
    if (node >= seen_.size()) seen_.resize(tree.node_capacity(), 0u);
    seen_[node] = stamp_;
  };

  world.view<WorldBounds, Dynamic, SpatialProxy>().each(
      [&](ecs::Entity e, WorldBounds& b, Dynamic&, SpatialProxy& p) {
        if (!tree.valid(p.id) || tree.user(p.id.index) != e.id) {
          pending_.push_back(e);
          return;
        }
        claim(p.id.index);
        bool reinserted = false;
        if (Status s = tree.move_proxy(p.id, b.box, &reinserted); !s) {
          reject(s);
          return;
        }
        ++stats_.moved;
        stats_.reinserted += reinserted ? 1u : 0u;
      });
  world.view<WorldBounds, Dynamic>(ecs::exclude<SpatialProxy>)
      .each([&](ecs::Entity e, WorldBounds&, Dynamic&) { pending_.push_back(e); });

  // Structural changes after the views, when no pool is being iterated.
  for (const ecs::Entity e : pending_) {
    ProxyId id;
    if (Status s = tree.create_proxy(world.get<WorldBounds>(e).box, e.id, id); !s) {
      reject(s);
      continue;
    }
    claim(id.index);
    // e came from a view of live entities this update, and nothing has destroyed entities since.
    [[maybe_unused]] const bool set = world.set<SpatialProxy>(e, SpatialProxy{id}) != nullptr;
    CW_ASSERT(set, "a pending entity is alive");
    ++stats_.created;
  }

  // Proxies that no entity claimed: their entity is gone or no longer a moving object.
  const std::uint32_t cap = tree.node_capacity();
  if (seen_.size() < cap) seen_.resize(cap, 0u);
  for (std::uint32_t n = 0; n < cap; ++n) {
    if (!tree.in_use(n) || !tree.is_leaf(n) || seen_[n] == stamp_) continue;
    const ecs::Entity owner{tree.user(n)};
    const ProxyId id = tree.proxy_of(n);
    // The id is the tree's own, read from an in-use leaf: it cannot be stale.
    [[maybe_unused]] const Status destroyed = tree.destroy_proxy(id);
    CW_ASSERT(destroyed, "an in-use leaf's proxy id is current");
    ++stats_.destroyed;
    if (const SpatialProxy* p = world.try_get<SpatialProxy>(owner); p && p->id == id) {
      [[maybe_unused]] const bool removed = static_cast<bool>(world.remove<SpatialProxy>(owner));
      CW_ASSERT(removed, "try_get found the proxy component");
    }
  }
  hierarchy_.refit();
}

Status build_static_hierarchy(ecs::World& world, SceneHierarchy& hierarchy) {
  std::vector<StaticObject> objects;
  world.view<WorldBounds>(ecs::exclude<Dynamic>).each([&](ecs::Entity e, WorldBounds& b) {
    objects.push_back(StaticObject{b.box, e.id});
  });
  return hierarchy.build_static(objects);
}

ecs::Status add_spatial_update_system(ecs::World& world, SpatialUpdate& update) {
  // No required components: it must also run on the frame the last car is removed, to drop its proxy.
  return world.schedule().add("spatial_update", ecs::Phase::late_update,
                              [&update](ecs::World& w, const ecs::FrameTime& t) { update(w, t); });
}

}  // namespace cw::spatial
