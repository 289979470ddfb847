#include "clearway/game/handover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/collision.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/platform/assert.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"
#include "clearway/traffic/components.hpp"
#include "clearway/traffic/traffic_system.hpp"

namespace cw::game {
namespace {

// A released car goes back to the AI only this far from the player's car (m).
constexpr double kReclaimClearanceM = 1.0;
// The tree holds the cars' boxes from the last frame's spatial update, at most FixedStep's 8 steps
// (1/15 s) old: at 50 m/s a car has moved 3.3 m since, so a 5 m margin finds every car touching now.
constexpr float kTreeMarginM = 5.0f;
// Only cars whose centre is this near the striking box's centre are tested (m; a truck is about 12 m).
constexpr double kContactRadiusM = 12.0;

}  // namespace

ecs::Entity Handover::ai_car_touching(ecs::World& world, const physics::Obb& box) {
  if (!setup_.hierarchy) return {};
  const float reach = static_cast<float>(glm::length(box.half)) + kTreeMarginM;
  const glm::vec3 c(box.centre);
  setup_.hierarchy->dynamic().query_aabb(math::Aabb{c - glm::vec3(reach), c + glm::vec3(reach)}, hits_);
  // Of the cars touching, the nearest (then the lowest entity id), whatever order the tree gave them in.
  ecs::Entity found;
  double found_d = std::numeric_limits<double>::infinity();
  for (const std::uint32_t user : hits_) {
    const ecs::Entity e{user};
    if (!world.alive(e)) continue;
    const traffic::TrafficCar* tc = world.try_get<traffic::TrafficCar>(e);
    const scene::Transform* t = world.try_get<scene::Transform>(e);
    const render::Renderable* r = world.try_get<render::Renderable>(e);
    if (!tc || !t || !r || tc->released) continue;
    const double d = glm::length(t->position - box.centre);
    if (d > kContactRadiusM || d > found_d || (d == found_d && e.id > found.id)) continue;
    const render::RenderModel* m = setup_.renderer->model(r->model);
    if (!m || m->bounds.empty()) continue;
    physics::Contact contact;
    if (!physics::obb_overlap(box, physics::box_at_pose(*t, m->bounds), contact)) continue;
    found = e;
    found_d = d;
  }
  return found;
}

void Handover::hand_to_physics(ecs::World& world, ecs::Entity e) {
  const traffic::TrafficCar* tc = world.try_get<traffic::TrafficCar>(e);
  if (!tc || !setup_.ground || !setup_.traffic || world.has<physics::RigidCar>(e)) return;
  const std::shared_ptr<const physics::CarModel>& model = setup_.models[static_cast<int>(tc->type)];
  if (!model) return;
  traffic::CarState st;
  const double speed = setup_.traffic->sim().state(tc->id, st) ? st.speed : 0.0;
  const scene::Transform t = world.get<scene::Transform>(e);
  physics::RigidCar car = physics::make_car(model);
  if (!physics::place_on_ground(car, *setup_.ground, t.position + glm::dvec3(0, 0.3, 0),
                                scene::heading_of(t.rotation)))
    return;
  if (!setup_.traffic->release(world, e)) return;
  physics::set_speed(car, speed);
  world.add<physics::RigidCar>(e, std::move(car));
  physics::CarControls c;
  c.brake = 0.3;
  world.add<physics::CarControls>(e, c);
  world.add<Released>(e, Released{0.0, 0.0, next_order_++});
  ++handovers_;
}

void Handover::player_contacts(ecs::World& world) {
  ecs::Entity player;
  physics::Obb box;
  world.view<EgoDrive, physics::RigidCar>().each(
      [&](ecs::Entity e, const EgoDrive&, const physics::RigidCar& car) {
        player = e;
        box = physics::car_box(car);
      });
  if (player.is_null() || !setup_.traffic) return;
  const ecs::Entity struck = ai_car_touching(world, box);
  if (!struck.is_null()) hand_to_physics(world, struck);
}

void Handover::released_in_order(ecs::World& world) {
  released_.clear();
  world.view<Released>().each([&](ecs::Entity e, const Released& r) { released_.push_back({r.order, e}); });
  std::sort(released_.begin(), released_.end(),
            [](const InOrder& a, const InOrder& b) { return a.order < b.order; });
}

void Handover::settle(ecs::World& world, const ecs::FrameTime& t) {
  // A released car is a dynamic body too: an AI car it runs into is handed to physics as well.
  released_in_order(world);
  // hand_to_physics adds Released components, not entries of this list: it can be walked as it is.
  for (const InOrder& r : released_) {
    if (const physics::RigidCar* car = world.try_get<physics::RigidCar>(r.entity)) {
      const ecs::Entity struck = ai_car_touching(world, physics::car_box(*car));
      if (!struck.is_null()) hand_to_physics(world, struck);
    }
  }
  // The player's car, looked up again for each released car: a reclaim below removes a RigidCar, and
  // the pool's swap with its last element may move the player's.
  ecs::Entity player;
  world.view<EgoDrive, physics::RigidCar>().each(
      [&](ecs::Entity e, const EgoDrive&, const physics::RigidCar&) { player = e; });
  released_in_order(world);
  for (const InOrder& r : released_) {
    const physics::RigidCar* car = world.try_get<physics::RigidCar>(r.entity);
    Released& rel = world.get<Released>(r.entity);
    if (!car) {
      CW_VERIFY(world.remove<Released>(r.entity), "a released car has its Released component");
      continue;
    }
    rel.age_s += t.dt;
    rel.still_s = glm::length(car->state.velocity) < 0.3 ? rel.still_s + t.dt : 0.0;
    // Back to the AI once it has stood for 3 s or after 20 s, but never while it is within a metre of
    // the player's car: the AI puts it on its lane centre, and a car still pressed against the player
    // would be struck again at once. Traffic refuses it while it touches an AI car (reclaim()); it stays
    // a physics body then, and is tried again next step.
    const physics::RigidCar* mine = player.is_null() ? nullptr : world.try_get<physics::RigidCar>(player);
    physics::Contact contact;
    const bool near_player =
        mine && physics::obb_overlap(physics::grown(physics::car_box(*car), kReclaimClearanceM),
                                     physics::car_box(*mine), contact);
    if ((rel.still_s > 3.0 || rel.age_s > 20.0) && !near_player && setup_.traffic->reclaim(world, r.entity)) {
      CW_VERIFY(world.remove<physics::CarControls>(r.entity) && world.remove<physics::RigidCar>(r.entity) &&
                    world.remove<Released>(r.entity),
                "a released car has its physics components");
    }
  }
}

}  // namespace cw::game
