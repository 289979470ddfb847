// Components of the physics system: a simulated car, its driver's controls, and its model (params plus
// what is derived from them once). Plain structs; the system in physics_system.hpp moves them.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <memory>

#include "clearway/ecs/state_hash.hpp"
#include "clearway/physics/vehicle_params.hpp"

namespace cw::physics {

inline constexpr double kGravity = 9.81;  // m/s², along −y

// What a driver (keyboard, wheel, AI) sets each frame. Values outside their range are clamped; NaN or
// infinite values are rejected (read as 0, and counted in CarState::rejected_controls).
struct CarControls {
  double throttle = 0;   // [0, 1]
  double brake = 0;      // [0, 1]
  double steer = 0;      // [−1, 1], positive turns left; full lock at ±1
  double handbrake = 0;  // [0, 1]
  int gear = 1;          // −1 reverse, 0 neutral, 1..n forward (with `automatic`, any 1..n means drive)
  bool automatic = true;
};

// Params plus quantities derived from them once (static loads, tyre peaks, inverse inertia).
struct CarModel {
  VehicleParams params;
  std::array<double, kMaxWheels> static_load{};  // N per wheel at rest on level ground
  std::array<double, kMaxWheels> kappa_peak{};   // slip ratio of the longitudinal force peak
  std::array<double, kMaxWheels> alpha_peak{};   // tan α of the lateral force peak
  glm::dvec3 inertia{0.0};                       // kg·m², principal, body axes
  int wheel_count = 0;
  int driven_count = 0;
  double driven_radius = 0;  // m, mean tyre radius of the driven wheels
  double max_reach = 0;      // m, farthest box corner from the centre of mass (broad phase)
};

struct WheelState {
  double omega = 0;            // rad/s, positive rolls forward
  double spin_angle = 0;       // rad in [0, 2π): rotate the wheel node by this about its axle
  double steer = 0;            // rad, positive left: rotate the wheel node by this about the body's +y
  double kappa = 0;            // transient slip ratio κ' (Pacejka 2006 §7.2)
  double tan_alpha = 0;        // transient lateral slip tan α'
  double compression = 0;      // m above the static position (positive compressed)
  double load = 0;             // N, normal load Fz
  double fx = 0, fy = 0;       // N, tyre forces along the wheel heading and to its left
  double aligning_torque = 0;  // N·m about the contact normal, −trail · Fy
  bool contact = false;
  bool abs_released = false;
};

struct CarState {
  glm::dvec3 position{0.0};            // m, world, the centre of mass (double: precise far from the origin)
  glm::dquat orientation{1, 0, 0, 0};  // body → world
  glm::dvec3 velocity{0.0};            // m/s, world
  glm::dvec3 angular_velocity{0.0};    // rad/s, world
  std::array<WheelState, kMaxWheels> wheels{};
  double steer_angle = 0;  // rad, the road wheels' angle after the rate limit
  int gear = 0;
  double shift_timer = 0;  // s left in a shift
  double upshift_speed = 0;  // m/s, road speed at the automatic's latest upshift (drivetrain.hpp)
  double engine_rpm = 0;
  double steering_torque = 0;  // N·m, sum of the steered wheels' aligning torques (force feedback)
  double engine_work_j = 0;    // J the engine has delivered to the driven wheels so far (the positive
                               // part of τ Δθ), for energy budgets; kept by step_car, the default
                               // integrator
  std::uint32_t rejected_controls = 0;
};

// A simulated car: the shared model and its own state. Create with make_car().
struct RigidCar {
  std::shared_ptr<const CarModel> model;
  CarState state;
};

// True when every number of the car's motion is finite: its pose and velocities, and each wheel's spin,
// transient slips, load, forces and compression (what turns NaN first when an integration blows up).
inline bool state_is_finite(const CarState& s) {
  bool ok = std::isfinite(glm::dot(s.position, s.position)) && std::isfinite(glm::dot(s.velocity, s.velocity)) &&
            std::isfinite(glm::dot(s.angular_velocity, s.angular_velocity)) &&
            std::isfinite(s.orientation.w + s.orientation.x + s.orientation.y + s.orientation.z);
  for (const WheelState& w : s.wheels)
    ok = ok && std::isfinite(w.omega + w.kappa + w.tan_alpha + w.load + w.fx + w.fy + w.compression);
  return ok;
}

// The state hash of a car (ecs/state_hash.hpp): what a divergence between two runs reaches first, the
// body's motion, each wheel's spin and transient slips, the gear and the engine speed, beside the pose.
inline void hash_append(ecs::StateHasher& h, const RigidCar& c) {
  const CarState& s = c.state;
  for (int a = 0; a < 3; ++a) {
    h.value(s.position[a]);
    h.value(s.velocity[a]);
    h.value(s.angular_velocity[a]);
  }
  for (int a = 0; a < 4; ++a) h.value(s.orientation[a]);
  const int wheels = c.model ? c.model->wheel_count : kMaxWheels;
  for (int i = 0; i < wheels; ++i) {
    const WheelState& w = s.wheels[static_cast<std::size_t>(i)];
    h.value(w.omega);
    h.value(w.kappa);
    h.value(w.tan_alpha);
    h.value(w.compression);
  }
  h.value(s.gear);
  h.value(s.engine_rpm);
  h.value(s.shift_timer);
}

}  // namespace cw::physics
