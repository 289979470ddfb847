// The RK4 integrator of car.hpp (step_car_rk4): step_car's equations as an ODE, four evaluations a step.
#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "clearway/physics/car.hpp"
#include "clearway/physics/car_detail.hpp"
#include "clearway/physics/drivetrain.hpp"

namespace cw::physics {
namespace {

using detail::kMaxSlip;
using detail::kTwoPi;

constexpr int kMaxHalvings = 12;

// What stays fixed over one step (as step_car holds it over a sub-step).
struct Frozen {
  double throttle = 0, brake = 0, handbrake = 0;
  double steer0 = 0, steer_target = 0, steer_rate = 0;  // road-wheel angle: start, target, rate (rad/s)
  double h = 0;                                         // s, the whole step
  double ratio = 0;                                     // overall gear ratio
  bool in_shift = false;
  double front_wheels = 0, rear_wheels = 0;
  std::array<bool, kMaxWheels> abs_released{};
};

// The continuous state.
struct Body {
  glm::dvec3 pos{0.0}, vel{0.0}, spin{0.0};
  glm::dquat q{1, 0, 0, 0};
  std::array<double, kMaxWheels> omega{}, kappa{}, alpha{};
};

struct Rates {
  glm::dvec3 pos{0.0}, vel{0.0}, spin{0.0};
  glm::dquat q{0, 0, 0, 0};
  std::array<double, kMaxWheels> omega{}, kappa{}, alpha{};
  std::array<double, kMaxWheels> a_kappa{}, a_alpha{};  // |Vx|/σ, the slips' decay rates (1/s)
  std::array<bool, kMaxWheels> contact{};
};

Body body_of(const CarState& s, int wheels) {
  Body b;
  b.pos = s.position;
  b.vel = s.velocity;
  b.spin = s.angular_velocity;
  b.q = s.orientation;
  for (int i = 0; i < wheels; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    b.omega[iu] = s.wheels[iu].omega;
    b.kappa[iu] = s.wheels[iu].kappa;
    b.alpha[iu] = s.wheels[iu].tan_alpha;
  }
  return b;
}

// y + h k on everything but the slips (set by the caller).
Body advance(const Body& y, const Rates& k, double h, int wheels) {
  Body r = y;
  r.pos += h * k.pos;
  r.vel += h * k.vel;
  r.spin += h * k.spin;
  r.q = y.q + h * k.q;
  for (int i = 0; i < wheels; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    r.omega[iu] += h * k.omega[iu];
  }
  return r;
}

// dy/dt at `b` with the road wheels at `steer`; with `out`, also the per-wheel forces and loads, the engine
// speed and the steering torque (what step_car reports).
Rates rates(const CarModel& m, const Body& b, const Frozen& f, double steer, const Ground& ground,
            CarState* out) {
  const VehicleParams& p = m.params;
  Rates r;
  double mean_omega = 0;
  for (int i = 0; i < m.wheel_count; ++i)
    if (p.wheels[static_cast<std::size_t>(i)].driven) mean_omega += b.omega[static_cast<std::size_t>(i)];
  mean_omega /= std::max(1, m.driven_count);
  const double shaft_rpm = mean_omega * f.ratio * 60.0 / kTwoPi;
  double engine = 0, reflected = 0, engine_rpm = 0;
  if (f.ratio == 0 || f.in_shift) {
    engine_rpm = std::max(p.engine.idle_rpm, std::min(p.engine.redline_rpm, shaft_rpm));
  } else if (shaft_rpm < p.engine.idle_rpm) {
    engine_rpm = p.engine.idle_rpm;
    engine = f.throttle * engine_curve(p.engine, p.engine.idle_rpm);
  } else {
    engine_rpm = shaft_rpm;
    engine = engine_torque(p.engine, shaft_rpm, f.throttle);
    reflected = p.engine.inertia * f.ratio * f.ratio / std::max(1, m.driven_count);
  }
  const double drive = engine * f.ratio * p.gearbox.efficiency / std::max(1, m.driven_count);

  const glm::dquat q = glm::normalize(b.q);
  const glm::dmat3 R = glm::mat3_cast(q);
  const glm::dvec3 up = R[1];
  glm::dvec3 force(0.0, -p.mass * kGravity, 0.0);
  glm::dvec3 torque(0.0);
  force -= 0.5 * p.air_density * p.drag_area * glm::length(b.vel) * b.vel;
  double steering_torque = 0;

  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const WheelParams& wp = p.wheels[iu];
    const TyreParams& ty = wp.tyre;
    const SuspensionParams& su = wp.suspension;
    const double wheel_steer = wp.steered ? steer : 0.0;
    const glm::dvec3 hard = b.pos + R * (wp.position - p.centre_of_mass);
    GroundHit hit;
    const bool touched = ground.raycast(hard + up * (su.bump + detail::kRayLift), -up,
                                        detail::kRayLift + su.bump + su.droop + ty.radius, hit) &&
                         glm::dot(up, hit.normal) > detail::kUprightCos;
    double fz = 0, fx = 0, fy = 0, aligning = 0, compression = -su.droop;
    if (touched) {
      compression = su.bump + ty.radius - (hit.distance - detail::kRayLift);
      const glm::dvec3 n = hit.normal;
      const glm::dvec3 v_hard = b.vel + glm::cross(b.spin, hard - b.pos);
      const double rate = -glm::dot(v_hard, n) / std::max(glm::dot(up, n), 0.2);
      fz = std::max(0.0, detail::suspension_force(su, m.static_load[iu], compression, rate));
      const glm::dvec3 heading_body(std::sin(wheel_steer), 0.0, std::cos(wheel_steer));
      glm::dvec3 fw = R * heading_body;
      fw = glm::normalize(fw - n * glm::dot(fw, n));
      const glm::dvec3 l = glm::cross(n, fw);
      const glm::dvec3 arm = hit.point - b.pos;
      const glm::dvec3 vc = b.vel + glm::cross(b.spin, arm);
      const double vx = glm::dot(vc, fw), vy = glm::dot(vc, l);
      const double vsx = vx - b.omega[iu] * ty.radius;
      const double d = ty.mu * hit.mu * fz;
      if (d > 0) {
        // σ dκ'/dt = −Vsx − |Vx| κ' and σ dα'/dt = −Vy − |Vx| α', σ at the current slip.
        const double sx = detail::relaxation_length(ty.lon, b.kappa[iu], d, ty.carcass_lon);
        const double sy = detail::relaxation_length(ty.lat, b.alpha[iu], d, ty.carcass_lat);
        const double speed = std::abs(vx);
        r.kappa[iu] = (-vsx - speed * b.kappa[iu]) / sx;
        r.alpha[iu] = (-vy - speed * b.alpha[iu]) / sy;
        r.a_kappa[iu] = speed / sx;
        r.a_alpha[iu] = speed / sy;
        TyreForces tf =
            combined_slip(ty.lon, ty.lat, b.kappa[iu], b.alpha[iu], d, d, m.kappa_peak[iu], m.alpha_peak[iu]);
        detail::damp_and_limit(tf, speed, ty.carcass_damping, vsx, vy, d);
        fx = tf.fx;
        fy = tf.fy;
        const double sa = b.alpha[iu] / m.alpha_peak[iu];
        aligning = -ty.pneumatic_trail / (1 + sa * sa) * fy;
      }
      const glm::dvec3 wheel_force = fz * n + fx * fw + fy * l;
      force += wheel_force;
      torque += glm::cross(arm, wheel_force);
      r.contact[iu] = true;
    }
    if (wp.steered) steering_torque += aligning;

    // Wheel spin: drive against the tyre, and the friction torques (brakes, handbrake, rolling resistance),
    // which hold a stopped wheel while they can and otherwise oppose its spin.
    const double inertia = ty.inertia + (wp.driven ? reflected : 0.0);
    const double free_torque = (wp.driven ? drive : 0.0) - fx * ty.radius;
    double brake_torque = f.brake * p.brakes.max_torque *
                          (wp.front ? p.brakes.front_bias / std::max(1.0, f.front_wheels)
                                    : (1 - p.brakes.front_bias) / std::max(1.0, f.rear_wheels));
    if (f.abs_released[iu]) brake_torque = 0;
    if (wp.handbrake) brake_torque += f.handbrake * p.brakes.handbrake_torque;
    const double friction = brake_torque + ty.rolling_resistance * fz * ty.radius;
    const double w = b.omega[iu];
    if (w == 0) {
      r.omega[iu] = std::abs(free_torque) <= friction
                        ? 0.0
                        : (free_torque - std::copysign(friction, free_torque)) / inertia;
    } else {
      r.omega[iu] = (free_torque - std::copysign(friction, w)) / inertia;
    }

    if (out) {
      WheelState& ws = out->wheels[iu];
      ws.steer = wheel_steer;
      ws.compression = compression;
      ws.load = fz;
      ws.fx = fx;
      ws.fy = fy;
      ws.aligning_torque = aligning;
      ws.contact = touched;
    }
  }
  if (out) {
    out->engine_rpm = engine_rpm;
    out->steering_torque = steering_torque;
  }

  r.pos = b.vel;
  r.vel = force / p.mass;
  const glm::dmat3 inertia_world =
      R * glm::dmat3(m.inertia.x, 0, 0, 0, m.inertia.y, 0, 0, 0, m.inertia.z) * glm::transpose(R);
  r.spin = glm::inverse(inertia_world) * (torque - glm::cross(b.spin, inertia_world * b.spin));
  const glm::dquat wq(0.0, b.spin.x, b.spin.y, b.spin.z);
  r.q = 0.5 * (wq * b.q);
  return r;
}

// φ₁(z) = (eᶻ − 1)/z, φ₂(z) = (eᶻ − 1 − z)/z², φ₃(z) = (eᶻ − 1 − z − z²/2)/z³; by their series near 0,
// where the closed forms cancel.
void phi(double z, double& p1, double& p2, double& p3) {
  if (std::abs(z) < 0.25) {
    p1 = p2 = p3 = 0;
    double term = 1;  // z^j / j!, and φ_k(z) = Σ_j z^j / (j + k)!
    for (int j = 0; j < 12; ++j) {
      p1 += term / (j + 1);
      p2 += term / ((j + 1) * (j + 2));
      p3 += term / ((j + 1) * (j + 2) * (j + 3));
      term *= z / (j + 1);
    }
    return;
  }
  const double em1 = std::expm1(z);
  p1 = em1 / z;
  p2 = (em1 - z) / (z * z);
  p3 = (em1 - z - 0.5 * z * z) / (z * z * z);
}

// The exponential-integrator weights of one slip state with decay rate a₀ over h (ETDRK4, Cox & Matthews
// 2002, in the φ-function form of Kassam & Trefethen 2005).
struct Weights {
  double e = 1, e2 = 1, half = 0, f1 = 0, f2 = 0, f3 = 0;
};
Weights weights(double a0, double h) {
  Weights w;
  const double z = -a0 * h;
  double p1 = 0, p2 = 0, p3 = 0, q1 = 0, q2 = 0, q3 = 0;
  phi(z, p1, p2, p3);
  phi(0.5 * z, q1, q2, q3);
  w.e = std::exp(z);
  w.e2 = std::exp(0.5 * z);
  w.half = 0.5 * h * q1;
  w.f1 = h * (p1 - 3 * p2 + 4 * p3);
  w.f2 = h * (2 * p2 - 4 * p3);
  w.f3 = h * (4 * p3 - p2);
  return w;
}

// One RK4 step over the fraction [u0, u0 + du] of the outer step, h seconds; halves itself while the
// slips' decay rates change by more than 1/h within the step.
void integrate(const CarModel& m, Body& y, const Frozen& f, const Ground& ground, double u0, double du,
               double h, int depth, CarState* out) {
  const int n = m.wheel_count;
  // The rate-limited road-wheel angle: a ramp at the steering rate until it meets the target.
  auto steer_at = [&](double u) {
    const double reach = f.steer_rate * u * f.h;
    return f.steer0 + std::clamp(f.steer_target - f.steer0, -reach, reach);
  };
  const Rates k1 = rates(m, y, f, steer_at(u0), ground, out);
  std::array<Weights, kMaxWheels> wk{}, wa{};
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    wk[iu] = weights(k1.a_kappa[iu], h);
    wa[iu] = weights(k1.a_alpha[iu], h);
  }
  // N = dκ/dt + a₀ κ: what is left once the exponential takes the linear decay −a₀ κ.
  auto remainder = [&](const Rates& k, const Body& b, std::array<double, kMaxWheels>& nk,
                       std::array<double, kMaxWheels>& na) {
    double mismatch = 0;
    for (int i = 0; i < n; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      nk[iu] = k.kappa[iu] + k1.a_kappa[iu] * b.kappa[iu];
      na[iu] = k.alpha[iu] + k1.a_alpha[iu] * b.alpha[iu];
      mismatch = std::max({mismatch, std::abs(k.a_kappa[iu] - k1.a_kappa[iu]) * h,
                           std::abs(k.a_alpha[iu] - k1.a_alpha[iu]) * h});
    }
    return mismatch;
  };
  std::array<double, kMaxWheels> n1k{}, n1a{}, n2k{}, n2a{}, n3k{}, n3a{}, n4k{}, n4a{};
  remainder(k1, y, n1k, n1a);

  // Stages: classic RK4 on the body and the wheel spins; ETDRK4 (the same stages with the exponential
  // weights, classic RK4 as a₀ → 0) on the slips.
  Body y2 = advance(y, k1, 0.5 * h, n);
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    y2.kappa[iu] = wk[iu].e2 * y.kappa[iu] + wk[iu].half * n1k[iu];
    y2.alpha[iu] = wa[iu].e2 * y.alpha[iu] + wa[iu].half * n1a[iu];
  }
  const Rates k2 = rates(m, y2, f, steer_at(u0 + 0.5 * du), ground, nullptr);
  double mismatch = remainder(k2, y2, n2k, n2a);

  Body y3 = advance(y, k2, 0.5 * h, n);
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    y3.kappa[iu] = wk[iu].e2 * y.kappa[iu] + wk[iu].half * n2k[iu];
    y3.alpha[iu] = wa[iu].e2 * y.alpha[iu] + wa[iu].half * n2a[iu];
  }
  const Rates k3 = rates(m, y3, f, steer_at(u0 + 0.5 * du), ground, nullptr);
  mismatch = std::max(mismatch, remainder(k3, y3, n3k, n3a));

  Body y4 = advance(y, k3, h, n);
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    y4.kappa[iu] = wk[iu].e2 * y2.kappa[iu] + wk[iu].half * (2 * n3k[iu] - n1k[iu]);
    y4.alpha[iu] = wa[iu].e2 * y2.alpha[iu] + wa[iu].half * (2 * n3a[iu] - n1a[iu]);
  }
  const Rates k4 = rates(m, y4, f, steer_at(u0 + du), ground, nullptr);
  mismatch = std::max(mismatch, remainder(k4, y4, n4k, n4a));

  if (mismatch > 1.0 && depth < kMaxHalvings) {
    integrate(m, y, f, ground, u0, 0.5 * du, 0.5 * h, depth + 1, out);
    integrate(m, y, f, ground, u0 + 0.5 * du, 0.5 * du, 0.5 * h, depth + 1, nullptr);
    return;
  }

  const double h6 = h / 6.0;
  Body r = y;
  r.pos += h6 * (k1.pos + 2.0 * k2.pos + 2.0 * k3.pos + k4.pos);
  r.vel += h6 * (k1.vel + 2.0 * k2.vel + 2.0 * k3.vel + k4.vel);
  r.spin += h6 * (k1.spin + 2.0 * k2.spin + 2.0 * k3.spin + k4.spin);
  r.q = glm::normalize(y.q + h6 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q));
  for (int i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const double w0 = y.omega[iu];
    double w = w0 + h6 * (k1.omega[iu] + 2.0 * k2.omega[iu] + 2.0 * k3.omega[iu] + k4.omega[iu]);
    if (w0 != 0 && w * w0 < 0) w = 0;  // friction stopped the wheel; it cannot reverse it
    if (w0 == 0 && k1.omega[iu] == 0 && k4.omega[iu] == 0) w = 0;  // held by friction all step
    r.omega[iu] = w;
    r.kappa[iu] =
        wk[iu].e * y.kappa[iu] + wk[iu].f1 * n1k[iu] + wk[iu].f2 * (n2k[iu] + n3k[iu]) + wk[iu].f3 * n4k[iu];
    r.alpha[iu] =
        wa[iu].e * y.alpha[iu] + wa[iu].f1 * n1a[iu] + wa[iu].f2 * (n2a[iu] + n3a[iu]) + wa[iu].f3 * n4a[iu];
    if (!k1.contact[iu] && !k4.contact[iu]) r.kappa[iu] = r.alpha[iu] = 0;  // airborne: no deflection
    r.kappa[iu] = std::clamp(r.kappa[iu], -kMaxSlip, kMaxSlip);
    r.alpha[iu] = std::clamp(r.alpha[iu], -kMaxSlip, kMaxSlip);
  }
  y = r;
}

}  // namespace

const char* integrator_name(Integrator i) {
  return i == Integrator::rk4 ? "rk4" : "euler";
}

void step_car_rk4(RigidCar& car, const CarControls& in, const Ground& ground, double h) {
  const CarModel& m = *car.model;
  const VehicleParams& p = m.params;
  CarState& s = car.state;
  Frozen f;
  f.throttle = detail::clean(in.throttle, 0, 1, s.rejected_controls);
  f.brake = detail::clean(in.brake, 0, 1, s.rejected_controls);
  const double steer = detail::clean(in.steer, -1, 1, s.rejected_controls);
  f.handbrake = detail::clean(in.handbrake, 0, 1, s.rejected_controls);
  const double target = steer * p.steering.max_wheel_angle;
  f.steer0 = s.steer_angle;
  f.steer_target = target;
  f.steer_rate = p.steering.rate;
  f.h = h;
  s.steer_angle += std::clamp(target - s.steer_angle, -p.steering.rate * h, p.steering.rate * h);

  detail::update_gear(m, s, in, h);
  f.ratio = overall_ratio(p.gearbox, s.gear);
  f.in_shift = s.shift_timer > 0;

  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const WheelParams& wp = p.wheels[iu];
    (wp.front ? f.front_wheels : f.rear_wheels) += 1;
    WheelState& w = s.wheels[iu];
    if (p.brakes.abs && f.brake > 0 && std::abs(w.omega * wp.tyre.radius) > 1.0) {
      if (w.kappa < -p.brakes.abs_slip) w.abs_released = true;
      if (w.kappa > -0.5 * p.brakes.abs_slip) w.abs_released = false;
    } else {
      w.abs_released = false;
    }
    f.abs_released[iu] = w.abs_released;
  }

  Body y = body_of(s, m.wheel_count);
  integrate(m, y, f, ground, 0.0, 1.0, h, 0, &s);
  s.position = y.pos;
  s.velocity = y.vel;
  s.angular_velocity = y.spin;
  s.orientation = y.q;
  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    WheelState& w = s.wheels[iu];
    w.omega = y.omega[iu];
    w.kappa = y.kappa[iu];
    w.tan_alpha = y.alpha[iu];
    w.spin_angle = std::fmod(w.spin_angle + w.omega * h, kTwoPi);
    if (w.spin_angle < 0) w.spin_angle += kTwoPi;
  }
}

}  // namespace cw::physics
