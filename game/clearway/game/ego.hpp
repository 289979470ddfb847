// The ego car's drive: an EgoDrive component on the car the camera rides in, and the systems that move it.
//
// On autopilot (no player vehicle) the car is kinematic: ego_autopilot walks it along its lane at an IDM
// speed (Treiber et al. 2000) behind the nearest car ahead, which it finds through traffic's lane index
// (traffic::TrafficSim::nearest_ahead). With a player vehicle the car is a physics::RigidCar:
// player_controls turns the player's controls into the car's before physics, and ego_follow reads back
// which lane physics left it in. Either way ego_to_traffic then tells traffic where the car is, so the
// AI cars follow it and yield to it, and ego_reset puts the car back on its lane when the player asks.
#pragma once

#include <cstdint>
#include <functional>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "clearway/ecs/entity.hpp"
#include "clearway/road/lane_graph.hpp"

namespace cw::ecs {
class World;
struct FrameTime;
}  // namespace cw::ecs
namespace cw::physics {
class Ground;
}
namespace cw::road {
class RoadLocator;
}
namespace cw::scene {
struct Transform;
}
namespace cw::traffic {
class TrafficSystem;
}
namespace cw::visibility {
class Culler;
}

namespace cw::game {

// The player's controls for a step (from input::DriverInput): steer −1 left .. +1 right, pedals 0..1.
struct PlayerControls {
  double steer = 0, throttle = 0, brake = 0, handbrake = 0;
  bool gear_up = false, gear_down = false, reset = false;
};

struct EgoDrive {
  // The car's centre (its model origin) on its lane. In player mode: the driving lane under it after the
  // latest step, or the last one it was on.
  road::LanePosition lane;
  bool on_lane = true;       // player mode: a driving lane was under the car after the latest step
  double speed = 0.0;        // m/s along the lane (player mode: the car's forward speed, unsigned)
  double set_speed = 0.0;    // m/s, the autopilot's desired speed (IDM's v0)
  double distance = 0.0;     // m driven since the start
  bool ghost = false;        // the autopilot holds set_speed and drives through other cars
  PlayerControls controls;   // player mode: the controls for the next steps; edges act once
  std::uint32_t resets = 0;  // player mode: reset requests served
  double heading = 0.0;      // rad, of the car at the last frame, for its yaw rate (track_ego_motion)
  bool have_heading = false;
};

// What the ego systems read: the road and, when the scene has them, traffic and the physical surface.
struct EgoRoad {
  const road::RoadNetwork* net = nullptr;
  const road::LaneGraph* graph = nullptr;
  traffic::TrafficSystem* traffic = nullptr;   // null: the scene has no traffic
  const road::RoadLocator* locator = nullptr;  // player mode
  const physics::Ground* ground = nullptr;     // player mode
  // The nearest car ahead of the ego's pose from another traffic source (SUMO), when `traffic` is null:
  // gap (m, bumper to bumper) and speed (m/s), false when none is within `gap`.
  std::function<bool(const scene::Transform& ego, double& gap, double& speed)> leader_ahead;
};

// World pose of a lane position, facing the direction of travel (right lanes run with s), `height` m
// above the lane centre. camera_rotation: a camera's rotation (view along −z) instead of a model's (front
// +z). False when the position is not on a lane of the network.
bool lane_pose(const road::RoadNetwork& net, const road::LanePosition& p, double height, glm::dvec3& pos,
               glm::quat& rot, bool camera_rotation);
// Sets the entity's scene::Transform to the model pose at `p`; false (unchanged) off the lanes.
bool place_on_lane(ecs::World& world, ecs::Entity e, const road::RoadNetwork& net,
                   const road::LanePosition& p);

// Traffic positions a car by its front bumper; EgoDrive::lane is the centre, half the ego's length behind.
road::LanePosition front_bumper(const EgoRoad& road, road::LanePosition p);
// The driving lane under a world point (within 0.5 m of the lanes); false off them or without a locator.
bool driving_lane_at(const EgoRoad& road, const glm::dvec3& p, road::LanePosition& out);
// The nearest traffic car ahead of a car centred at `at` in its lane: bumper-to-bumper gap (m) and speed
// (m/s), both left as they are when there is none (or no traffic).
void leader_in_lane(const EgoRoad& road, const road::LanePosition& at, double& gap, double& speed);
// Puts a physics car (RigidCar) back at rest-ish on the centre of `lane`, facing the direction of travel,
// at its forward speed clamped to 0..10 m/s, wheels straight.
void reset_to_lane(ecs::World& world, ecs::Entity car, const EgoRoad& road, const road::LanePosition& lane);

// The systems, each over every entity with an EgoDrive (there is one).
// Simulation, autopilot mode: IDM towards set_speed behind the leader, then the walk along the lane.
void ego_autopilot(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t);
// Simulation, player mode, before physics: the controls onto the car's physics::CarControls.
void player_controls(ecs::World& world);
// Simulation, player mode, after physics: the lane, speed and distance from where physics left the car.
void ego_follow(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t);
// Simulation: traffic learns where the ego is (its lane, or in player mode off the lanes its position).
void ego_to_traffic(ecs::World& world, const EgoRoad& road);
// Simulation, player mode: a reset request puts the car back on its lane (counted in EgoDrive::resets).
void ego_reset(ecs::World& world, const EgoRoad& road);
// Late update, after the camera rig: the ego car's speed, and its yaw rate from the heading change over
// one 60 Hz frame, for the adaptive culler (visibility::Culler::set_motion).
void track_ego_motion(ecs::World& world, visibility::Culler& culler);

}  // namespace cw::game
