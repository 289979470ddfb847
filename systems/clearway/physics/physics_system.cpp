#include "clearway/physics/physics_system.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/math/to_int.hpp"

namespace cw::physics {

int substeps_for(std::span<const CarRef> cars, const PhysicsSettings& settings, bool collisions, double dt) {
  if (!(dt > 0)) return 0;
  int n = math::ceil_to_int(dt / settings.max_substep - 1e-9, 1, 4096);
  if (collisions) {
    double fastest = 0, thinnest = 1e300;
    for (const CarRef& c : cars) {
      fastest = std::max(fastest, glm::length(c.car->state.velocity));
      const glm::dvec3 d = c.car->model->params.dimensions;
      thinnest = std::min(thinnest, 0.5 * std::min(d.x, d.z));
    }
    if (fastest > 0) n = std::max(n, math::ceil_to_int(2 * fastest * dt / (0.25 * thinnest), 1, 4096));
  }
  return std::clamp(n, 1, 4096);
}

namespace {

// m: speculative contacts reach this far beyond what the sub-step's motion needs.
constexpr double kSpeculativeSlack = 0.01;

// An upper bound (m/s) on the speed of any point of the car's box: |v| + |ω| × the box's reach.
double point_speed_bound(const RigidCar& c) {
  return glm::length(c.state.velocity) + glm::length(c.state.angular_velocity) * c.model->max_reach;
}

// Whether the car stands on its wheels: upright, with a wheel on the ground.
bool on_wheels(const RigidCar& c) {
  if ((c.state.orientation * glm::dvec3(0, 1, 0)).y < 0.7) return false;
  for (int i = 0; i < c.model->wheel_count; ++i)
    if (c.state.wheels[static_cast<std::size_t>(i)].contact) return true;
  return false;
}
constexpr double kNeverUp = 1e6;  // an up-axis bias no vertical overlap can win against

// The car's body against the ground: the corners of its box with the wheels taken off the bottom (the
// body from the height of the wheel tops up), each below the road surface a contact with the ground,
// resolved like a wall's. Upright on its wheels the body clears the road, and only the suspension
// carries it; a car nose-down off another's bonnet, bottoming out, or rolled onto its side or roof
// lands on its body and slides and rests on the road instead of sinking through it.
Obb body_box(const RigidCar& car) {
  Obb b = car_box(car);
  double lift = 0.0;  // m off the box's bottom: the wheels' radius and bump travel
  for (const WheelParams& w : car.model->params.wheels) lift = std::max(lift, w.tyre.radius + w.suspension.bump);
  lift = std::min(lift, 2.0 * b.half.y - 0.2);
  b.half.y -= 0.5 * lift;
  b.centre += 0.5 * lift * b.axes[1];
  return b;
}

void body_on_ground(RigidCar& car, const Ground& ground, const ContactSettings& settings, double h) {
  const Obb box = body_box(car);
  const double margin = kSpeculativeSlack + h * point_speed_bound(car);
  // One ray under the body's centre first: when every corner is well above that plane (upright on the
  // road), there is nothing to test. Rays start at the body's centre height, inside it: a surface above
  // the car (a bridge, the bank of a cutting) is not the ground it stands on.
  GroundHit under;
  const double reach = 2.0 * (box.half.x + box.half.y + box.half.z) + 1.0;  // below any corner
  if (!ground.raycast(box.centre + glm::dvec3(0, 0.1, 0), glm::dvec3(0, -1, 0), reach, under)) return;
  double lowest = 1e300;
  for (int v = 0; v < 8; ++v) {
    glm::dvec3 p = box.centre;
    for (int k = 0; k < 3; ++k) p += ((v >> k) & 1 ? box.half[k] : -box.half[k]) * box.axes[k];
    lowest = std::min(lowest, glm::dot(p - under.point, under.normal));
  }
  if (lowest > margin + 0.2) return;  // 0.2 m: the road's own curvature under a car's length
  // One manifold of the corners that reach the road, along the surface normal under the body, so the
  // position correction is made once for the deepest corner, not once per corner.
  Contact c;
  c.normal = -under.normal;  // from the car towards the ground, the immovable second body
  c.depth = -1e300;
  for (int v = 0; v < 8; ++v) {
    glm::dvec3 p = box.centre;
    for (int k = 0; k < 3; ++k) p += ((v >> k) & 1 ? box.half[k] : -box.half[k]) * box.axes[k];
    GroundHit hit;
    const double from = std::max(p.y, box.centre.y) + 0.1;
    if (!ground.raycast(glm::dvec3(p.x, from, p.z), glm::dvec3(0, -1, 0), from - p.y + margin + 1.0, hit)) continue;
    const double depth = glm::dot(hit.point - p, under.normal);  // > 0: the corner is below the surface
    if (depth < -margin) continue;
    c.at[c.points] = p;
    c.depth_at[c.points] = depth;
    ++c.points;
    c.depth = std::max(c.depth, depth);
  }
  if (c.points > 0) resolve_contact(car, nullptr, c, settings, h);
}

}  // namespace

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
    for (const CarRef& c : cars) body_on_ground(*c.car, ground, settings.contacts, h);
    if (!collisions) continue;
    Contact contact;
    for (std::size_t i = 0; i < cars.size(); ++i) {
      RigidCar& a = *cars[i].car;
      const double speed_a = point_speed_bound(a);
      for (std::size_t j = i + 1; j < cars.size(); ++j) {
        RigidCar& b = *cars[j].car;
        // Speculative: the boxes grown by what the pair can close in this sub-step.
        const double margin = kSpeculativeSlack + h * (speed_a + point_speed_bound(b));
        const double reach = a.model->max_reach + b.model->max_reach + margin;
        const glm::dvec3 d = b.state.position - a.state.position;
        if (glm::dot(d, d) > reach * reach) continue;  // bounding spheres apart
        const Obb box_b = car_box(b);
        // Two cars standing on their wheels are pushed apart sideways or lengthways, never stacked: the
        // road carries both, and a vertical normal would lift one onto the other.
        const double up_bias = on_wheels(a) && on_wheels(b) ? kNeverUp : kCarPairUpBias;
        if (obb_overlap(grown(car_box(a), margin), box_b, contact, up_bias)) {
          contact.depth -= margin;
          contact.point = contact_point(car_box(a), box_b, contact.normal);  // on the true boxes
          contact_manifold(car_box(a), box_b, margin, contact);
          resolve_contact(a, &b, contact, settings.contacts, h);
        }
      }
      // The barriers within the car's reach; the normal points from the car to the wall, which is the
      // immovable second body.
      const double margin = kSpeculativeSlack + h * speed_a;
      barriers.for_each_near(a.state.position, a.model->max_reach + margin, [&](std::uint32_t w) {
        const Barrier& wall = barriers[w];
        const Obb box = car_box(a);  // again: an earlier contact may have moved the car
        if (wall.across_only ? obb_overlap_across(grown(box, margin), wall.box, 0, contact)
                             : obb_overlap(grown(box, margin), wall.box, contact)) {
          contact.depth -= margin;
          contact.point = contact_point(box, wall.box, contact.normal);
          contact_manifold(box, wall.box, margin, contact);
          resolve_contact(a, nullptr, contact, settings.contacts, h);
        }
      });
    }
  }
}

ecs::Status add_physics_system(ecs::World& world, std::shared_ptr<PhysicsScene> scene) {
  // Refused at set-up, so that the frame loop never meets a scene without ground.
  if (!scene || !scene->ground)
    return ecs::Status(Errc::bad_value, "physics: add_physics_system needs a scene with ground");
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
