#include "clearway/spatial/world_bounds.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/spatial/components.hpp"

namespace cw::spatial {

math::Aabb world_box(const scene::Transform& t, const math::Aabb& local) {
  if (local.empty()) return math::Aabb{};
  const glm::mat4 rs = glm::scale(glm::mat4_cast(t.rotation), t.scale);
  const math::Aabb turned = math::transform(local, rs);
  const double lo[3] = {t.position.x + turned.min.x, t.position.y + turned.min.y,
                        t.position.z + turned.min.z};
  const double hi[3] = {t.position.x + turned.max.x, t.position.y + turned.max.y,
                        t.position.z + turned.max.z};
  return outward_box(lo, hi);
}

void update_world_bounds(ecs::World& world) {
  world.view<scene::Transform, LocalBounds, WorldBounds, Dynamic>().each(
      [](const scene::Transform& t, const LocalBounds& local, WorldBounds& wb, const Dynamic&) {
        const math::Aabb b = world_box(t, local.box);
        if (!b.empty()) wb.box = b;
      });
}

ecs::Status add_world_bounds_system(ecs::World& world) {
  return world.schedule().add<LocalBounds, WorldBounds>(
      "world_bounds", ecs::Phase::late_update,
      [](ecs::World& w, const ecs::FrameTime&) { update_world_bounds(w); });
}

}  // namespace cw::spatial
