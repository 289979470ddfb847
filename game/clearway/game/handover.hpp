// Hand-over of hit cars: the switch of an AI car from kinematic traffic to full physics when the player's
// car (or a car already handed over) touches it, and back to the AI once it has come to rest.
//
// A car handed over keeps its entity. It gains a physics::RigidCar at its pose and speed, physics::
// CarControls braking gently as a startled driver would, and a Released component; traffic keeps it as
// an obstacle in its lane meanwhile (traffic::TrafficSystem::release). Once it has stood still for 3 s,
// or after 20 s, and is more than a metre from the player's car, traffic drives it again from where it
// is (TrafficSystem::reclaim) and the three components go.
//
// Contacts are found through the spatial system's dynamic tree: the cars whose boxes in the tree come
// within a margin of the striking car's box, then an exact box test at their current poses.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "clearway/ecs/entity.hpp"
#include "clearway/traffic/vehicle.hpp"

namespace cw::ecs {
class World;
struct FrameTime;
}  // namespace cw::ecs
namespace cw::physics {
class Ground;
struct CarModel;
struct Obb;
}  // namespace cw::physics
namespace cw::render {
class Renderer;
}
namespace cw::spatial {
class SceneHierarchy;
}
namespace cw::traffic {
class TrafficSystem;
}

namespace cw::game {

struct Released {
  double age_s = 0.0;       // since the hand-over
  double still_s = 0.0;     // standing (below 0.3 m/s) without a break
  std::uint64_t order = 0;  // hand-overs are settled in the order they happened
};

class Handover {
 public:
  struct Setup {
    traffic::TrafficSystem* traffic = nullptr;
    const physics::Ground* ground = nullptr;
    const render::Renderer* renderer = nullptr;          // the cars' model bounds
    const spatial::SceneHierarchy* hierarchy = nullptr;  // the dynamic tree over the cars
    // The physics model of each traffic::VehicleType (car, van, truck); a null one is never handed over.
    std::shared_ptr<const physics::CarModel> models[traffic::kVehicleTypes];
  };
  explicit Handover(Setup setup) : setup_(std::move(setup)) {}

  // Simulation, after the ego's drive: an AI car the player's car (EgoDrive with a RigidCar) touches is
  // handed to physics.
  void player_contacts(ecs::World& world);
  // Simulation, after the laps: cars the released ones touch are handed over too; then each released car
  // ages, and goes back to the AI when it may.
  void settle(ecs::World& world, const ecs::FrameTime& t);

  std::uint32_t handovers() const { return handovers_; }  // since the start

 private:
  ecs::Entity ai_car_touching(ecs::World& world, const physics::Obb& box);
  void hand_to_physics(ecs::World& world, ecs::Entity e);
  void released_in_order(ecs::World& world);

  Setup setup_;
  std::uint32_t handovers_ = 0;
  std::uint64_t next_order_ = 0;
  std::vector<std::uint32_t> hits_;  // scratch: the tree's candidates
  struct InOrder {
    std::uint64_t order;
    ecs::Entity entity;
  };
  std::vector<InOrder> released_;  // scratch
};

}  // namespace cw::game
