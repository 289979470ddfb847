// Standard manoeuvres for the physics benchmark (bench.hpp) and its tests: an ISO 3888-1 double lane change
// and braking in a turn, each driven by a closed-loop driver once, then replayed open-loop with any
// integrator and step, so that runs differ only by their integration.
//
// Frame: a level plane (y = 0), the car starting at the origin heading +z; +x is the car's left.
//
// ISO 3888-1 double lane change (ISO 3888-1:2018, Fig. 1 and Table 1), w the vehicle width (m):
//   section 1 (entry lane)    15 m long, 1.1 w + 0.25 m wide, centred on x = 0
//   section 2 (lane change)   30 m
//   section 3 (side lane)     25 m long, 1.2 w + 0.25 m wide, centred on x = 3.5 m (the lane offset)
//   section 4 (lane change)   25 m
//   section 5 (exit lane)     15 m long, 1.3 w + 0.25 m wide, centred on x = 0
//   section 6 (run-out)       30 m
// The driver tracks the cone lanes' centreline (straight in the lanes, half-cosine transitions across
// sections 2 and 4; 3.5 m is taken as the offset of the centrelines) at 80 km/h: the centreline's
// curvature 0.15 s ahead times the linear model's steer gain (L + K v², K the understeer gradient), plus
// 0.01 rad/m of lateral and 0.8 rad/rad of heading error, and a proportional throttle. The entry gate lies
// 20 m ahead of the start; the run lasts 7.5 s (160 m).
//
// Braking in a turn: steady circular driving at R = 100 m, 80 km/h (left, centre at x = +100 m) for 4 s,
// then full brake with the steering wheel held (ISO 7975's procedure, no ABS on the default car) for
// 1.5 s, so the car is still moving at the end and its speed is a measure. The driver on the circle: pure
// pursuit 0.6 s ahead with the same steer gain, and the same throttle.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "clearway/physics/car.hpp"
#include "clearway/physics/physics_system.hpp"

namespace cw::physics {

enum class Manoeuvre { double_lane_change, braking_in_turn };
const char* manoeuvre_name(Manoeuvre m);  // "double_lane_change", "braking_in_turn"

struct ConeLane {
  double z0 = 0, z1 = 0;  // m along the course (+z), the lane's entry and exit cones
  double centre = 0;      // m, lateral (+x)
  double width = 0;       // m between the cone lines
};

inline constexpr double kIsoLaneOffset = 3.5;  // m
inline constexpr double kIsoEntryZ = 20.0;     // m from the start to section 1's entry gate

// The three cone lanes of ISO 3888-1 for a vehicle `width` m wide.
std::vector<ConeLane> iso3888_lanes(double vehicle_width);
// The lane centreline's lateral position x (m) at course position z (m from the start).
double iso3888_centreline(double z);
// Its slope dx/dz and curvature (1/m, positive turning left) at z.
double iso3888_slope(double z);
double iso3888_curvature(double z);

// The driver's inputs over time, recorded once and replayed by every run.
struct ControlTrack {
  double dt = 0;  // s between samples
  std::vector<double> steer, throttle;
  double brake_time = 1e300;  // s: from here on full brake, no throttle, steer held
  double duration = 0;        // s

  // Controls for the step [t, t + dt]: the track at the step's midpoint (linear between samples).
  CarControls at(double t, double step) const;
};

// The car used throughout: physics::passenger_car() as the library builds it.
std::shared_ptr<const CarModel> manoeuvre_car_model();

// The car at the manoeuvre's start: on the plane, at speed, in the automatic's gear for that speed.
RigidCar manoeuvre_start(Manoeuvre m, const std::shared_ptr<const CarModel>& model);

// Drives the manoeuvre closed-loop with `settings` at step `dt` and records the driver's inputs.
ControlTrack drive_manoeuvre(Manoeuvre m, const std::shared_ptr<const CarModel>& model,
                             const PhysicsSettings& settings, double dt);

struct ManoeuvreRun {
  std::vector<glm::dvec3> positions;  // centre of mass every 0.1 s from t = 0.1 s (exact step times)
  double final_speed = 0;             // m/s at the end
  bool finite = true;                 // false: the state turned NaN or infinite (the run stops there)
  double cone_clearance = 1e300;      // m, least distance of a body corner inside a cone lane (double
                                      // lane change only; negative: a cone was hit)
  long steps = 0;
};

// Replays `track` with `settings` at step `dt` (a divisor of 0.1 s); `cones`: measure cone_clearance.
ManoeuvreRun replay_manoeuvre(Manoeuvre m, const std::shared_ptr<const CarModel>& model,
                              const ControlTrack& track, const PhysicsSettings& settings, double dt,
                              bool cones = true);

struct TrajectoryError {
  double max_position = 0;  // m
  double rms_position = 0;  // m
  double final_speed = 0;   // m/s, absolute
  bool diverged = false;    // not finite, or shorter than the reference
};
TrajectoryError trajectory_error(const ManoeuvreRun& run, const ManoeuvreRun& reference);

}  // namespace cw::physics
