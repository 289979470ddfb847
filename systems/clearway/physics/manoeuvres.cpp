#include "clearway/physics/manoeuvres.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "clearway/physics/collision.hpp"
#include "clearway/physics/drivetrain.hpp"
#include "clearway/platform/assert.hpp"

namespace cw::physics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpeed = 80.0 / 3.6;         // m/s, both manoeuvres
constexpr double kCircleRadius = 100.0;       // m
constexpr double kBrakeTime = 4.0;            // s into the braking-in-turn run
constexpr double kPreview = 0.6;              // s of pure-pursuit preview
constexpr double kSample = 0.1;               // s between recorded positions
constexpr double kFeedforwardPreview = 0.15;  // s: curvature feedforward ahead (tyre lag), lane change
constexpr double kLateralGain = 0.01;         // rad of road-wheel angle per m of lateral error
constexpr double kHeadingGain = 0.8;          // rad per rad of heading error

// Section boundaries along z (m from the start).
constexpr double kZ1 = kIsoEntryZ, kZ2 = kZ1 + 15, kZ3 = kZ2 + 30, kZ4 = kZ3 + 25, kZ5 = kZ4 + 25,
                 kZ6 = kZ5 + 15;

double duration_of(Manoeuvre m) {
  return m == Manoeuvre::double_lane_change ? 7.5 : kBrakeTime + 1.5;
}

// The point on the manoeuvre's path `preview` m ahead of the car.
glm::dvec3 preview_point(Manoeuvre m, const glm::dvec3& pos, double preview) {
  if (m == Manoeuvre::double_lane_change) {
    const double z = pos.z + preview;
    return {iso3888_centreline(z), 0.0, z};
  }
  const glm::dvec3 c(kCircleRadius, 0, 0);
  const double theta = std::atan2(pos.z - c.z, -(pos.x - c.x)) + preview / kCircleRadius;
  return c + kCircleRadius * glm::dvec3(-std::cos(theta), 0.0, std::sin(theta));
}

double interpolate(const std::vector<double>& v, double u) {
  if (v.empty()) return 0.0;
  if (u <= 0) return v.front();
  const auto i = static_cast<std::size_t>(u);
  if (i + 1 >= v.size()) return v.back();
  const double f = u - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

double cone_clearance(const RigidCar& car, const std::vector<ConeLane>& lanes) {
  const Obb box = car_box(car);
  double least = 1e300;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p = box.centre + box.axes[0] * ((c & 1) ? box.half.x : -box.half.x) +
                         box.axes[1] * ((c & 2) ? box.half.y : -box.half.y) +
                         box.axes[2] * ((c & 4) ? box.half.z : -box.half.z);
    for (const ConeLane& l : lanes)
      if (p.z >= l.z0 && p.z <= l.z1) least = std::min(least, 0.5 * l.width - std::abs(p.x - l.centre));
  }
  return least;
}

}  // namespace

const char* manoeuvre_name(Manoeuvre m) {
  return m == Manoeuvre::double_lane_change ? "double_lane_change" : "braking_in_turn";
}

std::vector<ConeLane> iso3888_lanes(double w) {
  return {{kZ1, kZ2, 0.0, 1.1 * w + 0.25},
          {kZ3, kZ4, kIsoLaneOffset, 1.2 * w + 0.25},
          {kZ5, kZ6, 0.0, 1.3 * w + 0.25}};
}

double iso3888_centreline(double z) {
  auto ramp = [](double u) { return 0.5 * (1 - std::cos(kPi * std::clamp(u, 0.0, 1.0))); };
  if (z < kZ2) return 0.0;
  if (z < kZ3) return kIsoLaneOffset * ramp((z - kZ2) / (kZ3 - kZ2));
  if (z < kZ4) return kIsoLaneOffset;
  if (z < kZ5) return kIsoLaneOffset * (1 - ramp((z - kZ4) / (kZ5 - kZ4)));
  return 0.0;
}

double iso3888_slope(double z) {
  if (z >= kZ2 && z < kZ3)
    return kIsoLaneOffset * 0.5 * kPi / (kZ3 - kZ2) * std::sin(kPi * (z - kZ2) / (kZ3 - kZ2));
  if (z >= kZ4 && z < kZ5)
    return -kIsoLaneOffset * 0.5 * kPi / (kZ5 - kZ4) * std::sin(kPi * (z - kZ4) / (kZ5 - kZ4));
  return 0.0;
}

double iso3888_curvature(double z) {
  double x2 = 0;
  if (z >= kZ2 && z < kZ3) {
    const double k = kPi / (kZ3 - kZ2);
    x2 = kIsoLaneOffset * 0.5 * k * k * std::cos(k * (z - kZ2));
  } else if (z >= kZ4 && z < kZ5) {
    const double k = kPi / (kZ5 - kZ4);
    x2 = -kIsoLaneOffset * 0.5 * k * k * std::cos(k * (z - kZ4));
  }
  const double x1 = iso3888_slope(z);
  return x2 / std::pow(1 + x1 * x1, 1.5);
}

CarControls ControlTrack::at(double t, double step) const {
  CarControls c;
  const double mid = t + 0.5 * step;
  if (mid >= brake_time) {
    c.brake = 1;
    c.steer = interpolate(steer, brake_time / dt - 0.5);
    return c;
  }
  const double u = mid / dt - 0.5;  // sample k holds the controls of [k dt, (k + 1) dt]
  c.steer = interpolate(steer, u);
  c.throttle = interpolate(throttle, u);
  return c;
}

std::shared_ptr<const CarModel> manoeuvre_car_model() {
  Result<std::shared_ptr<const CarModel>> model = build_car_model(passenger_car());
  CW_ASSERT(model, model.message().c_str());  // the shipped car is valid
  return std::move(*model);
}

RigidCar manoeuvre_start(Manoeuvre m, const std::shared_ptr<const CarModel>& model) {
  RigidCar car = make_car(model);
  const PlaneGround ground;
  place_on_ground(car, ground, glm::dvec3(0.0), 0.0);
  set_speed(car, kSpeed);  // in the automatic's gear for the speed
  if (m == Manoeuvre::braking_in_turn) {
    const LinearBicycle bike = linear_bicycle(*model);
    const double L = bike.wheelbase, K = bike.understeer;
    car.state.steer_angle = (L + K * kSpeed * kSpeed) / kCircleRadius;
    car.state.angular_velocity = glm::dvec3(0, kSpeed / kCircleRadius, 0);
  }
  return car;
}

ControlTrack drive_manoeuvre(Manoeuvre m, const std::shared_ptr<const CarModel>& model,
                             const PhysicsSettings& settings, double dt) {
  ControlTrack track;
  track.dt = dt;
  track.duration = duration_of(m);
  if (m == Manoeuvre::braking_in_turn) track.brake_time = kBrakeTime;
  RigidCar car = manoeuvre_start(m, model);
  const PlaneGround ground;
  const LinearBicycle bike = linear_bicycle(*model);
  const double L = bike.wheelbase, K = bike.understeer;
  const double lock = model->params.steering.max_wheel_angle;
  const long steps = std::lround(track.duration / dt);
  CarControls c;
  const CarRef ref{&car, &c};
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const CarState& s = car.state;
    const double v = std::max(1.0, forward_speed(car));
    const glm::dvec3 fwd = s.orientation * glm::dvec3(0, 0, 1), left = s.orientation * glm::dvec3(1, 0, 0);
    double delta = 0;  // road-wheel angle (rad)
    if (m == Manoeuvre::double_lane_change) {
      // Feedforward of the centreline's curvature a little ahead, feedback on lateral and heading error.
      const double zf = s.position.z + kFeedforwardPreview * v;
      const double ff = (L + K * v * v) * iso3888_curvature(zf);
      const double e_y = iso3888_centreline(s.position.z) - s.position.x;
      const double e_psi = std::atan(iso3888_slope(s.position.z)) - std::atan2(fwd.x, fwd.z);
      delta = ff + kLateralGain * e_y + kHeadingGain * e_psi;
    } else {
      const glm::dvec3 d = preview_point(m, s.position, std::max(5.0, kPreview * v)) - s.position;
      const double xf = glm::dot(d, fwd), yl = glm::dot(d, left);
      delta = 2 * yl / std::max(1e-6, xf * xf + yl * yl) * (L + K * v * v);
    }
    c = CarControls{};
    c.steer = std::clamp(delta / lock, -1.0, 1.0);
    c.throttle = std::clamp(0.25 + 0.8 * (kSpeed - v), 0.0, 1.0);
    track.steer.push_back(c.steer);
    track.throttle.push_back(c.throttle);
    if (t + 0.5 * dt >= track.brake_time) c = track.at(t, dt);
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, settings, dt);
  }
  return track;
}

ManoeuvreRun replay_manoeuvre(Manoeuvre m, const std::shared_ptr<const CarModel>& model,
                              const ControlTrack& track, const PhysicsSettings& settings, double dt,
                              bool check_cones) {
  ManoeuvreRun run;
  RigidCar car = manoeuvre_start(m, model);
  const PlaneGround ground;
  const long per_sample = std::max(1L, std::lround(kSample / dt));
  const long steps = std::lround(track.duration / dt);
  const bool cones = check_cones && m == Manoeuvre::double_lane_change;
  const std::vector<ConeLane> lanes = iso3888_lanes(model->params.dimensions.x);
  run.positions.reserve(static_cast<std::size_t>(steps / per_sample + 1));
  CarControls c;
  const CarRef ref{&car, &c};
  for (long k = 0; k < steps; ++k) {
    c = track.at(static_cast<double>(k) * dt, dt);
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, settings, dt);
    run.steps = k + 1;
    const glm::dvec3& p = car.state.position;
    if (!std::isfinite(p.x + p.y + p.z) || !std::isfinite(glm::dot(car.state.velocity, car.state.velocity))) {
      run.finite = false;
      break;
    }
    if (cones) run.cone_clearance = std::min(run.cone_clearance, cone_clearance(car, lanes));
    if ((k + 1) % per_sample == 0) run.positions.push_back(p);
  }
  run.final_speed = glm::length(car.state.velocity);
  return run;
}

TrajectoryError trajectory_error(const ManoeuvreRun& run, const ManoeuvreRun& reference) {
  TrajectoryError e;
  if (!run.finite || run.positions.size() < reference.positions.size()) {
    e.diverged = true;
    return e;
  }
  double sum = 0;
  for (std::size_t i = 0; i < reference.positions.size(); ++i) {
    const double d = glm::length(run.positions[i] - reference.positions[i]);
    e.max_position = std::max(e.max_position, d);
    sum += d * d;
  }
  e.rms_position =
      reference.positions.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(reference.positions.size()));
  e.final_speed = std::abs(run.final_speed - reference.final_speed);
  if (!std::isfinite(e.max_position) || e.max_position > 100) e.diverged = true;
  return e;
}

}  // namespace cw::physics
