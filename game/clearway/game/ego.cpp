#include "clearway/game/ego.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/physics/ground.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/visibility/culler.hpp"

namespace cw::game {

bool lane_pose(const road::RoadNetwork& net, const road::LanePosition& p, double height, glm::dvec3& pos,
               glm::quat& rot, bool camera_rotation) {
  constexpr double kPi = std::numbers::pi;
  if (p.road < 0 || static_cast<std::size_t>(p.road) >= net.roads.size()) return false;
  const road::Road& r = net.roads[static_cast<std::size_t>(p.road)];
  double ti = 0, to = 0;
  if (!road::lane_edges(r, static_cast<std::size_t>(p.section), p.lane, p.s, ti, to)) return false;
  const road::Pose q = road::pose_at(r, p.s, 0.5 * (ti + to));
  pos = road::to_engine(q.position) + glm::dvec3(0.0, height, 0.0);
  // Inertial heading h (from +x towards +y) points the engine direction (cos h, 0, −sin h). A model's
  // front (+z) turns onto it about +y by h + π/2; a camera's view (−z) by h − π/2.
  double yaw = q.heading + (p.lane > 0 ? kPi : 0.0);
  const double pitch = p.lane > 0 ? -q.pitch : q.pitch;
  yaw += camera_rotation ? -0.5 * kPi : 0.5 * kPi;
  const glm::quat turn = glm::angleAxis(static_cast<float>(yaw), glm::vec3(0, 1, 0));
  // Climbing tilts the front up: about the local x axis, −pitch for a model (+z front), +pitch for a
  // camera (−z view).
  const float tilt = static_cast<float>(camera_rotation ? pitch : -pitch);
  rot = turn * glm::angleAxis(tilt, glm::vec3(1, 0, 0));
  return true;
}

bool place_on_lane(ecs::World& world, ecs::Entity e, const road::RoadNetwork& net,
                   const road::LanePosition& p) {
  glm::dvec3 pos;
  glm::quat rot;
  if (!lane_pose(net, p, 0.0, pos, rot, false)) return false;
  scene::Transform& t = world.get<scene::Transform>(e);
  t.position = pos;
  t.rotation = rot;
  return true;
}

road::LanePosition front_bumper(const EgoRoad& road, road::LanePosition p) {
  const double len = road.net->roads[static_cast<std::size_t>(p.road)].length;
  const double half = road.traffic ? 0.5 * road.traffic->sim().config().ego_length : 0.0;
  // Right lanes (id < 0) run with increasing s.
  p.s = std::clamp(p.s + (p.lane < 0 ? half : -half), 0.0, len);
  return p;
}

bool driving_lane_at(const EgoRoad& road, const glm::dvec3& p, road::LanePosition& out) {
  road::LanePosition at;
  if (!road.locator || !road::locate_lane(*road.locator, *road.net, p, 0.5, at)) return false;
  const road::Lane* lane =
      road.net->roads[static_cast<std::size_t>(at.road)].sections[static_cast<std::size_t>(at.section)].lane(
          at.lane);
  if (!lane || lane->type != road::LaneType::driving) return false;
  out = at;
  return true;
}

void leader_in_lane(const EgoRoad& road, const road::LanePosition& at, double& gap, double& speed) {
  if (!road.traffic) return;
  const traffic::TrafficSim& sim = road.traffic->sim();
  sim.nearest_ahead(at, 0.5 * sim.config().ego_length, gap, speed);  // our centre to our front bumper
}

void reset_to_lane(ecs::World& world, ecs::Entity e, const EgoRoad& road, const road::LanePosition& lane) {
  glm::dvec3 pos;
  glm::quat rot;
  if (!road.ground || !lane_pose(*road.net, lane, 0.0, pos, rot, false)) return;
  physics::RigidCar& car = world.get<physics::RigidCar>(e);
  const double yaw = scene::heading_of(rot);
  const double speed = std::clamp(physics::forward_speed(car), 0.0, 10.0);
  if (physics::place_on_ground(car, *road.ground, pos + glm::dvec3(0, 0.3, 0), yaw)) {
    physics::set_speed(car, speed);
    car.state.steer_angle = 0.0;  // straight ahead, whatever the wheel was doing
  }
  world.get<scene::Transform>(e) = physics::car_transform(car);
}

void ego_autopilot(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t) {
  world.view<EgoDrive>().each([&](ecs::Entity e, EgoDrive& d) {
    if (road.traffic && !d.ghost) {
      // Car following with IDM towards the set speed, so the autopilot never drives into the car ahead
      // in its lane; the set speed is the desired speed v0.
      const traffic::IdmParams& idm = road.traffic->sim().config().car.idm;
      double gap = 1e9, leader_speed = d.set_speed;
      leader_in_lane(road, d.lane, gap, leader_speed);
      const double a = gap < 500.0 ? traffic::idm_acceleration(idm, d.set_speed, d.speed, std::max(gap, 0.1),
                                                               d.speed - leader_speed)
                                   : traffic::idm_acceleration(idm, d.set_speed, d.speed, 1e9, 0.0);
      d.speed = std::max(0.0, d.speed + a * t.dt);
    } else if (road.leader_ahead && !d.ghost) {
      // The same car following, with the leader from the other source and the embedded car's IDM.
      const traffic::IdmParams idm = traffic::default_params(traffic::VehicleType::car).idm;
      double gap = 500.0, leader_speed = d.set_speed;
      const bool ahead = road.leader_ahead(world.get<scene::Transform>(e), gap, leader_speed);
      const double a = ahead ? traffic::idm_acceleration(idm, d.set_speed, d.speed, std::max(gap, 0.1),
                                                         d.speed - leader_speed)
                             : traffic::idm_acceleration(idm, d.set_speed, d.speed, 1e9, 0.0);
      d.speed = std::max(0.0, d.speed + a * t.dt);
    }
    const road::WalkResult w = road::walk(*road.net, *road.graph, d.lane, d.speed * t.dt, 0);
    d.lane = w.position;
    d.distance += w.travelled;
    place_on_lane(world, e, *road.net, d.lane);
  });
}

void player_controls(ecs::World& world) {
  world.view<EgoDrive, physics::CarControls, physics::RigidCar>().each(
      [](EgoDrive& d, physics::CarControls& c, const physics::RigidCar& car) {
        // Input steer +1 is right, physics steer +1 is left.
        PlayerControls& in = d.controls;
        c.steer = -std::clamp(in.steer, -1.0, 1.0);
        c.throttle = std::clamp(in.throttle, 0.0, 1.0);
        c.brake = std::clamp(in.brake, 0.0, 1.0);
        c.handbrake = std::clamp(in.handbrake, 0.0, 1.0);
        c.automatic = true;
        const double v = physics::forward_speed(car);
        // Automatic gearbox: "down" at a standstill selects reverse, "up" selects drive again.
        if (in.gear_down && std::abs(v) < 1.0) c.gear = -1;
        if (in.gear_up && c.gear < 1) c.gear = 1;
        in.gear_up = in.gear_down = false;  // edges act once
      });
}

void ego_follow(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t) {
  world.view<EgoDrive, physics::RigidCar>().each([&](EgoDrive& d, const physics::RigidCar& car) {
    road::LanePosition at;
    d.on_lane = driving_lane_at(road, physics::model_origin(car), at);
    if (!d.on_lane) return;
    d.lane = at;
    d.speed = std::abs(physics::forward_speed(car));
    d.distance += d.speed * t.dt;  // over one fixed step
  });
}

void ego_to_traffic(ecs::World& world, const EgoRoad& road) {
  if (!road.traffic) return;
  world.view<EgoDrive>().each([&](ecs::Entity e, const EgoDrive& d) {
    if (d.on_lane) {
      road.traffic->set_ego(front_bumper(road, d.lane), d.speed);  // false: it cleared the ego, as documented
    } else if (const physics::RigidCar* car = world.try_get<physics::RigidCar>(e)) {
      road.traffic->set_centre(physics::model_origin(*car));  // spawning still follows the car
    }
  });
}

void ego_reset(ecs::World& world, const EgoRoad& road) {
  world.view<EgoDrive, physics::RigidCar>().each([&](ecs::Entity e, EgoDrive& d, physics::RigidCar&) {
    if (!d.controls.reset) return;
    d.controls.reset = false;
    reset_to_lane(world, e, road, d.lane);
    ++d.resets;
  });
}

void track_ego_motion(ecs::World& world, visibility::Culler& culler) {
  constexpr double kPi = std::numbers::pi;
  world.view<EgoDrive, scene::Transform>().each([&](EgoDrive& d, const scene::Transform& t) {
    const double heading = scene::heading_of(t.rotation);
    double yaw_rate = 0.0;
    if (d.have_heading) {
      double turn = heading - d.heading;
      while (turn > kPi) turn -= 2.0 * kPi;
      while (turn < -kPi) turn += 2.0 * kPi;
      yaw_rate = turn * 60.0;
    }
    d.heading = heading;
    d.have_heading = true;
    culler.set_motion(visibility::EgoMotion{d.speed, yaw_rate});
  });
}

}  // namespace cw::game
