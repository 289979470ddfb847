#include "physics/physics_system.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "ecs/world.hpp"

namespace cw::physics {

int substeps_for(std::span<const CarRef> cars, const PhysicsSettings& settings, bool collisions, double dt) {
  if (!(dt > 0)) return 0;
  int n = static_cast<int>(std::ceil(dt / settings.max_substep - 1e-9));
  if (collisions) {
    double fastest = 0, thinnest = 1e300;
    for (const CarRef& c : cars) {
      fastest = std::max(fastest, glm::length(c.car->state.velocity));
      const glm::dvec3 d = c.car->model->params.dimensions;
      thinnest = std::min(thinnest, 0.5 * std::min(d.x, d.z));
    }
    if (fastest > 0) n = std::max(n, static_cast<int>(std::ceil(2 * fastest * dt / (0.25 * thinnest))));
  }
  return std::clamp(n, 1, 4096);
}

void step_cars(std::span<const CarRef> cars, const Ground& ground, const BarrierSet& barriers,
               const PhysicsSettings& settings, double dt) {
  const bool collisions = cars.size() > 1 || !barriers.empty();
  const int n = substeps_for(cars, settings, collisions, dt);
  if (n == 0) return;
  const double h = dt / n;
  const CarControls rest{};
  for (int k = 0; k < n; ++k) {
    if (settings.integrator == Integrator::rk4) {
      for (const CarRef& c : cars) step_car_rk4(*c.car, c.controls ? *c.controls : rest, ground, h);
    } else {
      for (const CarRef& c : cars) step_car(*c.car, c.controls ? *c.controls : rest, ground, h);
    }
    if (!collisions) continue;
    Contact contact;
    for (std::size_t i = 0; i < cars.size(); ++i) {
      RigidCar& a = *cars[i].car;
      const Obb box_a = car_box(a);
      for (std::size_t j = i + 1; j < cars.size(); ++j) {
        RigidCar& b = *cars[j].car;
        const double reach = a.model->max_reach + b.model->max_reach;
        const glm::dvec3 d = b.state.position - a.state.position;
        if (glm::dot(d, d) > reach * reach) continue;  // bounding spheres apart
        if (obb_overlap(box_a, car_box(b), contact))
          resolve_contact(a, &b, contact, settings.restitution, settings.friction);
      }
      // The barriers within the car's reach; the normal points from the car to the wall, which is the
      // immovable second body.
      barriers.for_each_near(a.state.position, a.model->max_reach, [&](std::uint32_t w) {
        const Barrier& wall = barriers[w];
        const Obb box = car_box(a);  // again: an earlier contact may have moved the car
        if (wall.across_only ? obb_overlap_across(box, wall.box, 0, contact)
                             : obb_overlap(box, wall.box, contact))
          resolve_contact(a, nullptr, contact, settings.restitution, settings.friction);
      });
    }
  }
}

ecs::Status add_physics_system(ecs::World& world, std::shared_ptr<PhysicsScene> scene) {
  // A scene without ground is a programming error at set-up, never a frame-loop failure.
  if (!scene || !scene->ground)
    throw std::invalid_argument("physics: add_physics_system needs a scene with ground");
  auto refs = std::make_shared<std::vector<CarRef>>();
  return world.schedule().add<RigidCar, scene::Transform>(
      "physics", ecs::Phase::simulation, [scene, refs](ecs::World& w, const ecs::FrameTime& t) {
        refs->clear();
        w.view<RigidCar>().each([&](ecs::Entity e, RigidCar& car) {
          if (car.model) refs->push_back({&car, w.try_get<CarControls>(e)});
        });
        step_cars(*refs, *scene->ground, scene->barriers, scene->settings, t.dt);
        w.view<RigidCar, scene::Transform>().each([](RigidCar& car, scene::Transform& tr) {
          const glm::vec3 scale = tr.scale;
          tr = car_transform(car);
          tr.scale = scale;
        });
      });
}

}  // namespace cw::physics
