// The "physics" system: every entity with a RigidCar and a scene::Transform (and optionally CarControls,
// else all controls at rest) is advanced on the ECS fixed step (Phase::simulation, 120 Hz by default), and
// its Transform is written from the car's state afterwards.
//
//   auto scene = std::make_shared<physics::PhysicsScene>();
//   scene->ground = std::make_shared<physics::RoadGround>(net, locator, &terrain);
//   scene->barriers = physics::BarrierSet(physics::guardrail_barriers(net, surface_options));
//   physics::add_physics_system(world, scene);
//
// A frame hitch is bounded by the fixed-step driver's cap (8 steps per frame), never by a longer step.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "clearway/ecs/error.hpp"
#include "clearway/physics/barriers.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/collision.hpp"

namespace cw::ecs {
class World;
}

namespace cw::physics {

struct PhysicsSettings {
  double max_substep = kDefaultMaxSubstep;  // s: the sub-step every vehicle was checked stable at (car.hpp)
  ContactSettings contacts;          // car–car and car–barrier contacts (collision.hpp)
  Integrator integrator = Integrator::semi_implicit_euler;  // rk4: the reference (4× the cost per sub-step)
};

// The up-axis bias of the car–car separating-axis test (obb_overlap): two cars on the road overlap far
// more vertically than along any other axis, so a vertical normal must be clearly the least to win.
inline constexpr double kCarPairUpBias = 2.0;

struct PhysicsScene {
  std::shared_ptr<const Ground> ground;
  BarrierSet barriers;  // static boxes (guardrails: guardrail_barriers(), walls) and their broad phase
  PhysicsSettings settings;
};

struct CarRef {
  RigidCar* car = nullptr;
  const CarControls* controls = nullptr;  // null: all controls at rest
};

// Sub-steps needed for `dt`: ceil(dt / max_substep), or more so that the fastest closing pair of boxes (a
// bound from the fastest car, doubled) moves at most a quarter of the thinnest half-extent per sub-step.
int substeps_for(std::span<const CarRef> cars, const PhysicsSettings& settings, bool collisions, double dt);

// Advances the cars by dt: each sub-step steps every car, then resolves car–car and car–barrier contacts.
// A car is tested only against the barriers the broad phase finds within its reach (barriers.hpp).
void step_cars(std::span<const CarRef> cars, const Ground& ground, const BarrierSet& barriers,
               const PhysicsSettings& settings, double dt);

// Registers "physics" in Phase::simulation over RigidCar + scene::Transform. Fails with duplicate_system
// when already registered, and with bad_value for a null scene or ground.
ecs::Status add_physics_system(ecs::World& world, std::shared_ptr<PhysicsScene> scene);

}  // namespace cw::physics
