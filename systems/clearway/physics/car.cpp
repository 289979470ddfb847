#include "clearway/physics/car.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "clearway/physics/car_detail.hpp"
#include "clearway/physics/drivetrain.hpp"

namespace cw::physics {
namespace {

using detail::clean;
using detail::kMaxSlip;
using detail::kTwoPi;
using detail::relaxation_length;

// The relaxation ODE σ dx/dt = −v − |Vx| x over h with frozen coefficients, solved exactly:
// x(h) = x e^{−a h} − v (1 − e^{−a h}) / |Vx|, a = |Vx| / σ; the second term tends to −v h / σ as Vx → 0.
double relax(double x, double v, double vx_abs, double sigma, double h) {
  const double ah = vx_abs / sigma * h;
  const double gain = ah > 1e-12 ? -std::expm1(-ah) / (ah / h * sigma) : h / sigma;
  return std::clamp(x * std::exp(-ah) - v * gain, -kMaxSlip, kMaxSlip);
}

glm::dquat yaw_rotation(double yaw) {
  return glm::angleAxis(yaw, glm::dvec3(0, 1, 0));
}

}  // namespace

// Gearbox: the driver's selection, or the automatic's choice of forward gear (drivetrain.hpp,
// automatic_shift). Never during a shift, so one shift completes before the next is chosen. Counts the
// shift timer down by h.
void detail::update_gear(const CarModel& m, CarState& s, const CarControls& in, double h) {
  const VehicleParams& p = m.params;
  const double rpm_per_rad_s = 60.0 / kTwoPi;
  const int top = static_cast<int>(p.gearbox.ratios.size());
  int want = std::clamp(in.gear, -1, top);
  if (in.automatic && want > 0) {
    if (s.gear < 1) {
      want = 1;
    } else if (s.shift_timer > 0) {
      want = s.gear;
    } else {
      const double road_speed = glm::dot(s.velocity, s.orientation * glm::dvec3(0, 0, 1));
      const double road_rpm = road_speed / m.driven_radius * overall_ratio(p.gearbox, s.gear) * rpm_per_rad_s;
      ShiftInput si{s.gear, road_speed, road_rpm, s.engine_rpm, in.throttle, s.upshift_speed};
      want = automatic_shift(p.gearbox, si);
      if (want > s.gear) s.upshift_speed = road_speed;
    }
  }
  if (want != s.gear) {
    s.gear = want;
    s.shift_timer = p.gearbox.shift_time;
  }
  s.shift_timer = std::max(0.0, s.shift_timer - h);
}

namespace {

// 1/m_eff for a force along unit `n` at `r` (body frame, from the centre of mass): 1/m + Σ (r×n)_a² / I_a.
double inverse_mass_at(const CarModel& m, const glm::dvec3& r, const glm::dvec3& n) {
  const glm::dvec3 rn = glm::cross(r, n);
  return 1.0 / m.params.mass + rn.x * rn.x / m.inertia.x + rn.y * rn.y / m.inertia.y + rn.z * rn.z / m.inertia.z;
}

// Semi-implicit Euler on x'' = −(k/m) x − (c/m) x' with step h has the amplification matrix
// [[1 − ch/m, −kh/m], [h(1 − ch/m), 1 − kh²/m]]: determinant 1 − ch/m, trace 2 − ch/m − kh²/m, so it is
// stable iff (ωh)² + 2ch/m ≤ 4 with ω = √(k/m). Each spring of the car is checked on the mass it moves:
// the body's effective mass at the wheel (so a tiny inertia counts), and the wheel's own inertia for its spin
// against the tyre carcass. The accepted bound keeps a margin of 1 below the limit of 4. The nonlinear car
// is somewhat more forgiving than this linear picture: the sedan without sub-steps is predicted unstable
// from 1/185 s and measured chattering from 1/136 s (stress_test.cpp), so the check errs on the safe side.
constexpr double kStabilityBound = 3.0;

std::string stability_error(const CarModel& m, double h) {
  const VehicleParams& p = m.params;
  char buf[400];
  std::string out;
  auto check = [&](const std::string& field, const char* mode, double k, double c, double mass) {
    const double wh = std::sqrt(k / mass) * h, ch = c * h / mass;
    const double q = wh * wh + 2 * ch;
    if (!out.empty() || q <= kStabilityBound) return;
    std::snprintf(buf, sizeof buf,
                  ": %s gives omega*h = %.3g and c*h/m = %.3g at the %.4g s sub-step (omega = sqrt(k/m), "
                  "m = %.3g); the integrator is stable for (omega*h)^2 + 2*c*h/m <= 4 and Clearway accepts up "
                  "to %g, got %.3g",
                  mode, wh, ch, h, mass, kStabilityBound, q);
    out = field + buf;
  };
  const glm::dvec3 up(0, 1, 0), forward(0, 0, 1), side(1, 0, 0);
  for (std::size_t i = 0; i < p.wheels.size(); ++i) {
    const WheelParams& w = p.wheels[i];
    const std::string at = "wheels[" + std::to_string(i) + "]";
    const glm::dvec3 mount = w.position - p.centre_of_mass;
    const glm::dvec3 patch = mount - glm::dvec3(0, w.tyre.radius, 0);
    const double body_up = 1.0 / inverse_mass_at(m, mount, up);
    check(at + ".suspension.stiffness", "the spring on the body", w.suspension.stiffness, w.suspension.damping,
          body_up);
    check(at + ".suspension.bump_stop", "the bump stop on the body", w.suspension.stiffness + w.suspension.bump_stop,
          w.suspension.damping, body_up);
    check(at + ".tyre.carcass_lateral", "the lateral carcass on the body", w.tyre.carcass_lat,
          w.tyre.carcass_damping, 1.0 / inverse_mass_at(m, patch, side));
    check(at + ".tyre.carcass_longitudinal", "the longitudinal carcass on the body", w.tyre.carcass_lon,
          w.tyre.carcass_damping, 1.0 / inverse_mass_at(m, patch, forward));
    // Wheel spin: the carcass acts at the radius r, so on the spin it is a spring k r² on inertia I.
    const double r2 = w.tyre.radius * w.tyre.radius;
    check(at + ".tyre.inertia", "the wheel's spin against its carcass", w.tyre.carcass_lon * r2,
          w.tyre.carcass_damping * r2, w.tyre.inertia);
  }
  return out;
}

}  // namespace

Result<std::shared_ptr<const CarModel>> build_car_model(const VehicleParams& params) {
  if (Status st = validate(params); !st) return st;
  auto m = std::make_shared<CarModel>();
  m->params = params;
  const VehicleParams& p = m->params;
  m->wheel_count = static_cast<int>(p.wheels.size());
  // Static loads: the least-norm F with ΣF = m g and zero moment about the centre of mass in x and z,
  // F = Aᵀ (A Aᵀ)⁻¹ b (equal springs share the weight evenly on each axle).
  glm::dmat3 aat(0.0);
  for (const WheelParams& w : p.wheels) {
    const glm::dvec3 a(1.0, w.position.x - p.centre_of_mass.x, w.position.z - p.centre_of_mass.z);
    aat += glm::outerProduct(a, a);
  }
  const glm::dvec3 lambda = glm::inverse(aat) * glm::dvec3(p.mass * kGravity, 0, 0);
  for (int i = 0; i < m->wheel_count; ++i) {
    const WheelParams& w = p.wheels[static_cast<std::size_t>(i)];
    const glm::dvec3 a(1.0, w.position.x - p.centre_of_mass.x, w.position.z - p.centre_of_mass.z);
    m->static_load[static_cast<std::size_t>(i)] = glm::dot(a, lambda);
    if (!(m->static_load[static_cast<std::size_t>(i)] > 0)) {
      return Status(Errc::bad_value, "wheels[" + std::to_string(i) +
                                         "]: the centre of mass lies outside the wheels (no static load)");
    }
    m->kappa_peak[static_cast<std::size_t>(i)] = magic_formula_peak(w.tyre.lon);
    m->alpha_peak[static_cast<std::size_t>(i)] = magic_formula_peak(w.tyre.lat);
    if (w.driven) {
      ++m->driven_count;
      m->driven_radius += w.tyre.radius;
    }
  }
  m->driven_radius /= std::max(1, m->driven_count);
  const glm::dvec3 d = p.dimensions;
  m->inertia = p.inertia;
  // A solid box of the car's dimensions when no inertia is given (I_x = m (h² + l²) / 12, ...).
  if (m->inertia.x <= 0) m->inertia.x = p.mass * (d.y * d.y + d.z * d.z) / 12.0;
  if (m->inertia.y <= 0) m->inertia.y = p.mass * (d.x * d.x + d.z * d.z) / 12.0;
  if (m->inertia.z <= 0) m->inertia.z = p.mass * (d.x * d.x + d.y * d.y) / 12.0;
  m->max_reach = glm::length(glm::abs(p.box_centre - p.centre_of_mass) + 0.5 * d);
  if (m->inertia.x <= 0 || m->inertia.y <= 0 || m->inertia.z <= 0) {
    return Status(Errc::bad_value,
                  "inertia: expected each axis above 0 kg*m^2 (or 0 for a box of the dimensions)");
  }
  if (std::string error = stability_error(*m, kDefaultMaxSubstep); !error.empty()) {
    return Status(Errc::bad_value, std::move(error));
  }
  return m;
}

LinearBicycle linear_bicycle(const CarModel& m) {
  const VehicleParams& p = m.params;
  double a = 0, b = 0, cf = 0, cr = 0, nf = 0, nr = 0;
  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const WheelParams& w = p.wheels[iu];
    const double c = w.tyre.lat.B * w.tyre.lat.C * w.tyre.mu * m.static_load[iu];
    if (w.front) {
      a += w.position.z - p.centre_of_mass.z;
      cf += c;
      nf += 1;
    } else {
      b += p.centre_of_mass.z - w.position.z;
      cr += c;
      nr += 1;
    }
  }
  a /= std::max(1.0, nf);
  b /= std::max(1.0, nr);
  LinearBicycle out;
  out.wheelbase = a + b;
  out.understeer = p.mass / out.wheelbase * (b / cf - a / cr);
  return out;
}

RigidCar make_car(std::shared_ptr<const CarModel> model, const glm::dvec3& origin, double yaw) {
  RigidCar car;
  car.model = std::move(model);
  car.state.orientation = yaw_rotation(yaw);
  car.state.position = origin + car.state.orientation * car.model->params.centre_of_mass;
  car.state.gear = car.model->params.gearbox.automatic ? 1 : 0;
  car.state.engine_rpm = car.model->params.engine.idle_rpm;
  for (int i = 0; i < car.model->wheel_count; ++i)
    car.state.wheels[static_cast<std::size_t>(i)].load = car.model->static_load[static_cast<std::size_t>(i)];
  return car;
}

bool place_on_ground(RigidCar& car, const Ground& ground, const glm::dvec3& origin, double yaw) {
  GroundHit hit;
  if (!ground.raycast(origin + glm::dvec3(0, 50, 0), glm::dvec3(0, -1, 0), 150.0, hit)) return false;
  const glm::dquat turn = yaw_rotation(yaw);
  // The shortest rotation taking +y onto the surface normal, after the heading.
  const glm::dvec3 n = hit.normal;
  const glm::dvec3 axis = glm::cross(glm::dvec3(0, 1, 0), n);
  const double s = glm::length(axis);
  const glm::dquat tilt = s > 1e-12 ? glm::angleAxis(std::atan2(s, n.y), axis / s) : glm::dquat(1, 0, 0, 0);
  CarState& st = car.state;
  st.orientation = glm::normalize(tilt * turn);
  st.position = hit.point + st.orientation * car.model->params.centre_of_mass;
  st.velocity = st.angular_velocity = glm::dvec3(0.0);
  for (int i = 0; i < car.model->wheel_count; ++i) {
    WheelState& w = st.wheels[static_cast<std::size_t>(i)];
    w = WheelState{};
    w.load = car.model->static_load[static_cast<std::size_t>(i)];
    w.contact = true;
  }
  return true;
}

void set_speed(RigidCar& car, double speed) {
  CarState& st = car.state;
  st.velocity = st.orientation * glm::dvec3(0, 0, speed);
  for (int i = 0; i < car.model->wheel_count; ++i)
    st.wheels[static_cast<std::size_t>(i)].omega =
        speed / car.model->params.wheels[static_cast<std::size_t>(i)].tyre.radius;
  // The automatic's gear for the speed: the lowest whose engine speed is below the upshift point, as
  // it would have shifted up to accelerating from rest; the engine turns with the wheels.
  const GearboxParams& g = car.model->params.gearbox;
  const EngineParams& e = car.model->params.engine;
  if (!g.automatic || st.gear < 1 || !(speed >= 0)) return;
  const double wheel_rpm = speed / car.model->driven_radius * 60.0 / kTwoPi;
  const int top = static_cast<int>(g.ratios.size());
  int gear = top;
  for (int k = 1; k <= top; ++k) {
    if (wheel_rpm * overall_ratio(g, k) <= g.upshift_rpm) {
      gear = k;
      break;
    }
  }
  st.gear = gear;
  st.shift_timer = 0;
  st.engine_rpm = std::clamp(wheel_rpm * overall_ratio(g, gear), e.idle_rpm, e.redline_rpm);
}

void step_car(RigidCar& car, const CarControls& in, const Ground& ground, double h) {
  const CarModel& m = *car.model;
  const VehicleParams& p = m.params;
  CarState& s = car.state;

  const double throttle = clean(in.throttle, 0, 1, s.rejected_controls);
  const double brake = clean(in.brake, 0, 1, s.rejected_controls);
  const double steer = clean(in.steer, -1, 1, s.rejected_controls);
  const double handbrake = clean(in.handbrake, 0, 1, s.rejected_controls);

  // Steering: the road wheels follow steer · full lock at a limited rate.
  const double target = steer * p.steering.max_wheel_angle;
  s.steer_angle += std::clamp(target - s.steer_angle, -p.steering.rate * h, p.steering.rate * h);

  // Mean spin of the driven wheels: with the clutch engaged the engine turns at G times it.
  double mean_omega = 0;
  for (int i = 0; i < m.wheel_count; ++i)
    if (p.wheels[static_cast<std::size_t>(i)].driven)
      mean_omega += s.wheels[static_cast<std::size_t>(i)].omega;
  mean_omega /= std::max(1, m.driven_count);
  const double rpm_per_rad_s = 60.0 / kTwoPi;

  detail::update_gear(m, s, in, h);

  // Engine and clutch (drivetrain.hpp): the engine follows the driven wheels above idle.
  const double ratio = overall_ratio(p.gearbox, s.gear);
  const double shaft_rpm = mean_omega * ratio * rpm_per_rad_s;  // negative: the engine would turn backwards
  double engine = 0;                                            // N·m at the crankshaft
  double reflected = 0;                                         // kg·m² of engine inertia per driven wheel
  if (ratio == 0 || s.shift_timer > 0) {
    s.engine_rpm = std::max(p.engine.idle_rpm, std::min(p.engine.redline_rpm, shaft_rpm));
  } else if (shaft_rpm < p.engine.idle_rpm) {
    s.engine_rpm = p.engine.idle_rpm;  // clutch slipping: a launch
    engine = throttle * engine_curve(p.engine, p.engine.idle_rpm);
  } else {
    s.engine_rpm = shaft_rpm;
    engine = engine_torque(p.engine, shaft_rpm, throttle);
    reflected = p.engine.inertia * ratio * ratio / std::max(1, m.driven_count);
  }
  const double drive = engine * ratio * p.gearbox.efficiency / std::max(1, m.driven_count);

  const glm::dmat3 R = glm::mat3_cast(s.orientation);
  const glm::dvec3 up = R[1];
  glm::dvec3 force(0.0, -p.mass * kGravity, 0.0);
  glm::dvec3 torque(0.0);
  // Aerodynamic drag at the centre of mass: −½ ρ Cd A |v| v.
  force -= 0.5 * p.air_density * p.drag_area * glm::length(s.velocity) * s.velocity;

  s.steering_torque = 0;
  double front_wheels = 0, rear_wheels = 0;
  for (int i = 0; i < m.wheel_count; ++i)
    (p.wheels[static_cast<std::size_t>(i)].front ? front_wheels : rear_wheels) += 1;

  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const WheelParams& wp = p.wheels[iu];
    const TyreParams& ty = wp.tyre;
    const SuspensionParams& su = wp.suspension;
    WheelState& w = s.wheels[iu];
    w.steer = wp.steered ? s.steer_angle : 0.0;

    const glm::dvec3 hard = s.position + R * (wp.position - p.centre_of_mass);
    const double reach = detail::kRayLift + su.bump + su.droop + ty.radius;
    GroundHit hit;
    const bool touched = ground.raycast(hard + up * (su.bump + detail::kRayLift), -up, reach, hit) &&
                         glm::dot(up, hit.normal) > detail::kUprightCos;
    double fz = 0;
    glm::dvec3 wheel_force(0.0);
    w.fx = w.fy = w.aligning_torque = 0;
    if (touched) {
      w.compression = su.bump + ty.radius - (hit.distance - detail::kRayLift);
      const glm::dvec3 n = hit.normal;
      const glm::dvec3 v_hard = s.velocity + glm::cross(s.angular_velocity, hard - s.position);
      const double rate = -glm::dot(v_hard, n) / std::max(glm::dot(up, n), 0.2);
      fz = std::max(0.0, detail::suspension_force(su, m.static_load[iu], w.compression, rate));

      // Wheel heading projected on the ground, and the contact point's velocity in that frame.
      const glm::dvec3 heading_body(std::sin(w.steer), 0.0, std::cos(w.steer));
      glm::dvec3 f = R * heading_body;
      f = glm::normalize(f - n * glm::dot(f, n));
      const glm::dvec3 l = glm::cross(n, f);
      const glm::dvec3 arm = hit.point - s.position;
      const glm::dvec3 vc = s.velocity + glm::cross(s.angular_velocity, arm);
      const double vx = glm::dot(vc, f), vy = glm::dot(vc, l);
      const double vsx = vx - w.omega * ty.radius;
      const double d = ty.mu * hit.mu * fz;
      if (d > 0) {
        const double sx = relaxation_length(ty.lon, w.kappa, d, ty.carcass_lon);
        const double sy = relaxation_length(ty.lat, w.tan_alpha, d, ty.carcass_lat);
        w.kappa = relax(w.kappa, vsx, std::abs(vx), sx, h);
        w.tan_alpha = relax(w.tan_alpha, vy, std::abs(vx), sy, h);
        TyreForces tf =
            combined_slip(ty.lon, ty.lat, w.kappa, w.tan_alpha, d, d, m.kappa_peak[iu], m.alpha_peak[iu]);
        // Carcass damping where the relaxation gives none (low speed), faded out between 1 and 3 m/s.
        const double speed = std::abs(vx);
        detail::damp_and_limit(tf, speed, ty.carcass_damping, vsx, vy, d);
        w.fx = tf.fx;
        w.fy = tf.fy;
        // Pneumatic trail shrinks as the tyre slides (Pacejka 2006, §4.3.2, simplified).
        const double sa = w.tan_alpha / m.alpha_peak[iu];
        w.aligning_torque = -ty.pneumatic_trail / (1 + sa * sa) * w.fy;
      } else {
        w.kappa = w.tan_alpha = 0;  // frictionless: the tyre carries no deflection
      }
      wheel_force = fz * n + w.fx * f + w.fy * l;
      force += wheel_force;
      torque += glm::cross(arm, wheel_force);
      w.contact = true;
    } else {
      w.compression = -su.droop;
      w.kappa = w.tan_alpha = 0;
      w.contact = false;
    }
    w.load = fz;
    if (wp.steered) s.steering_torque += w.aligning_torque;

    // Wheel spin: drive torque against the tyre's reaction, then the friction torques (brakes, handbrake,
    // rolling resistance Crr Fz r), which stop the wheel but cannot turn it backwards.
    const double inertia = ty.inertia + (wp.driven ? reflected : 0.0);
    const double free_omega = w.omega + h * ((wp.driven ? drive : 0.0) - w.fx * ty.radius) / inertia;
    double brake_torque = brake * p.brakes.max_torque *
                          (wp.front ? p.brakes.front_bias / std::max(1.0, front_wheels)
                                    : (1 - p.brakes.front_bias) / std::max(1.0, rear_wheels));
    if (p.brakes.abs && brake > 0 && std::abs(w.omega * ty.radius) > 1.0) {
      if (w.kappa < -p.brakes.abs_slip) w.abs_released = true;
      if (w.kappa > -0.5 * p.brakes.abs_slip) w.abs_released = false;
      if (w.abs_released) brake_torque = 0;
    } else {
      w.abs_released = false;
    }
    if (wp.handbrake) brake_torque += handbrake * p.brakes.handbrake_torque;
    const double friction = brake_torque + ty.rolling_resistance * fz * ty.radius;
    const double stop = h * friction / inertia;
    w.omega = std::abs(free_omega) <= stop ? 0.0 : free_omega - std::copysign(stop, free_omega);
    // The energy the engine delivers over the sub-step: τ Δθ with the angle the step advances (ω after),
    // when positive. A drive torque against the wheel's turning (engine braking, a slipping clutch)
    // takes energy out as heat, which the engine does not give back.
    if (wp.driven) s.engine_work_j += std::max(0.0, h * drive * w.omega);
    w.spin_angle = std::fmod(w.spin_angle + w.omega * h, kTwoPi);
    if (w.spin_angle < 0) w.spin_angle += kTwoPi;
  }

  // Semi-implicit Euler: velocities from the forces at the start of the sub-step, then positions from the
  // new velocities.
  s.velocity += h / p.mass * force;
  const glm::dmat3 inertia_world =
      R * glm::dmat3(m.inertia.x, 0, 0, 0, m.inertia.y, 0, 0, 0, m.inertia.z) * glm::transpose(R);
  const glm::dvec3 spin = s.angular_velocity;
  s.angular_velocity += h * (glm::inverse(inertia_world) * (torque - glm::cross(spin, inertia_world * spin)));
  s.position += h * s.velocity;
  const glm::dquat wq(0.0, s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z);
  s.orientation = glm::normalize(s.orientation + (0.5 * h) * (wq * s.orientation));
}

glm::dvec3 model_origin(const RigidCar& car) {
  return car.state.position - car.state.orientation * car.model->params.centre_of_mass;
}

scene::Transform car_transform(const RigidCar& car) {
  scene::Transform t;
  t.position = model_origin(car);
  t.rotation = glm::quat(car.state.orientation);
  return t;
}

double forward_speed(const RigidCar& car) {
  return glm::dot(car.state.velocity, car.state.orientation * glm::dvec3(0, 0, 1));
}

double mechanical_energy(const RigidCar& car) {
  const CarModel& m = *car.model;
  const CarState& s = car.state;
  const glm::dvec3 wb = glm::conjugate(s.orientation) * s.angular_velocity;  // body-frame spin
  double e = 0.5 * m.params.mass * glm::dot(s.velocity, s.velocity) + 0.5 * glm::dot(wb, m.inertia * wb) +
             m.params.mass * kGravity * s.position.y;
  // The engine's flywheel: coupled, it is the reflected inertia I_e G² / n on each driven wheel, whose
  // spin energy it adds; the wheels give it back as they slow.
  const double engine_omega = s.engine_rpm * kTwoPi / 60.0;
  e += 0.5 * m.params.engine.inertia * engine_omega * engine_omega;
  for (int i = 0; i < m.wheel_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const WheelParams& wp = m.params.wheels[iu];
    const WheelState& w = s.wheels[iu];
    e += 0.5 * wp.tyre.inertia * w.omega * w.omega;
    if (w.contact) {
      // Spring energy measured from its static state: ∫(F_static + k c) dc, and the bump stop's.
      e += m.static_load[iu] * w.compression + 0.5 * wp.suspension.stiffness * w.compression * w.compression +
           detail::bump_stop_energy(wp.suspension, w.compression);
    }
  }
  return e;
}

}  // namespace cw::physics
