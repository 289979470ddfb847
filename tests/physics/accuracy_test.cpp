// Accuracy against closed forms. Each test names its formula; the tolerances are the goals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "test_car.hpp"

namespace cw::physics {
namespace {
using test::model_of;
using test::run;

constexpr double kDt = 1.0 / 120.0;

VehicleParams no_losses() {
  VehicleParams p = passenger_car();
  p.drag_area = 0;
  for (WheelParams& w : p.wheels) w.tyre.rolling_resistance = 0;
  return p;
}

// Braking, locked wheels (no ABS): every tyre slides at κ = −1, where the magic formula gives
// μ_lock = μ sin(C atan(B − E (B − atan B))); with drag and rolling resistance off the car stops in
// d = v0² / (2 μ_lock g) (constant deceleration μ_lock g, whatever the load transfer, since D ∝ Fz).
TEST(Accuracy, locked_wheel_braking_from_100_kmh_stops_within_2_percent_of_v2_over_2_mu_g) {
  VehicleParams p = no_losses();
  p.brakes.max_torque = 12000;  // enough to lock every wheel at once
  p.brakes.abs = false;
  const auto model = model_of(p);
  RigidCar car = make_car(model);
  const PlaneGround ground;
  ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
  const double v0 = 100 / 3.6;
  set_speed(car, v0);
  const double z0 = car.state.position.z;
  CarControls c;
  c.gear = 0;
  c.brake = 1;
  double stop_z = 0, stop_t = -1;
  ASSERT_TRUE(run(car, c, ground, 20.0, kDt, [&](double t) {
    if (forward_speed(car) <= 1e-3) {
      stop_z = car.state.position.z;
      stop_t = t;
      return false;
    }
    return true;
  }));
  ASSERT_GT(stop_t, 0) << "never stopped";
  const MagicFormula& mf = p.wheels[0].tyre.lon;
  const double mu_lock =
      p.wheels[0].tyre.mu * std::sin(mf.C * std::atan(mf.B - mf.E * (mf.B - std::atan(mf.B))));
  const double expected = v0 * v0 / (2 * mu_lock * kGravity);
  const double err = (stop_z - z0 - expected) / expected;
  std::printf("braking: %.3f m in %.2f s, v0^2/(2 mu g) = %.3f m (mu_lock %.4f), error %+.3f%%\n",
              stop_z - z0, stop_t, expected, mu_lock, 100 * err);
  EXPECT_LT(std::abs(err), 0.02);
  // And it stays stopped: the tyres hold it as springs once the wheels no longer slide.
  const double z_stop = car.state.position.z;
  ASSERT_TRUE(run(car, c, ground, 3.0, kDt, [](double) { return true; }));
  EXPECT_LT(std::abs(car.state.position.z - z_stop), 0.05);
}

// Coast-down with drag and rolling resistance only (neutral): m_eff dv/dt = −(Crr m g + ½ ρ CdA v²), with
// m_eff = m + Σ I_wheel / r² (the wheels spin down with the car). With A = Crr m g / m_eff and
// B = ½ ρ CdA / m_eff the closed form is v(t) = √(A/B) tan(atan(v0 √(B/A)) − √(AB) t).
TEST(Accuracy, coast_down_follows_the_drag_and_rolling_resistance_closed_form_within_1_percent_for_60_s) {
  const VehicleParams p = passenger_car();
  const auto model = model_of(p);
  RigidCar car = make_car(model);
  const PlaneGround ground;
  ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
  const double v0 = 30.0;
  set_speed(car, v0);
  double wheel_inertia = 0;
  for (const WheelParams& w : p.wheels) wheel_inertia += w.tyre.inertia / (w.tyre.radius * w.tyre.radius);
  const double m_eff = p.mass + wheel_inertia;
  const double A = p.wheels[0].tyre.rolling_resistance * p.mass * kGravity / m_eff;
  const double B = 0.5 * p.air_density * p.drag_area / m_eff;
  CarControls c;
  c.gear = 0;
  double worst = 0;
  ASSERT_TRUE(run(car, c, ground, 60.0, kDt, [&](double t) {
    const double ref = std::sqrt(A / B) * std::tan(std::atan(v0 * std::sqrt(B / A)) - std::sqrt(A * B) * t);
    worst = std::max(worst, std::abs(glm::length(car.state.velocity) - ref) / ref);
    return true;
  }));
  std::printf("coast-down: worst relative speed error over 60 s %.4f%% (v(60) = %.3f m/s)\n", 100 * worst,
              glm::length(car.state.velocity));
  EXPECT_LT(worst, 0.01);
}

// Steady circle against the linear bicycle model (Rajamani 2012, §3.2; Gillespie 1992, ch. 6):
// δ = L/R + K a_y and r = V δ / (L + K V²), with a_y = V²/R and the understeer gradient
// K = (m/L)(b/C_f − a/C_r), a and b the centre of mass's distances to the front and rear axles and C_f, C_r
// the axles' cornering stiffnesses B C μ Fz summed over their tyres (Fz static): physics::linear_bicycle,
// the model's parameters from the vehicle's, which the car's dynamics never use. The shipped sedan's
// axles give K = 0 exactly, where any lateral stiffness would pass: its tyres are alike and their slip
// stiffness is proportional to the load, so b/C_f = a/C_r wherever the centre of mass is. The other cases
// give the rear tyres three times the front's slip stiffness (understeer, K > 0) and the front three times
// the rear's (oversteer, K < 0), each with K a_y at least 15 % of the steer.
// a_y = 2 m/s² keeps the tyres' slip angles near 0.01 rad, in their linear range.
TEST(Accuracy, steady_circle_matches_the_linear_bicycle_model_within_3_percent) {
  struct Case {
    const char* name;
    double front_b, rear_b;  // lateral magic-formula B (the slip stiffness is B C D)
    double com_forward;      // m
  };
  const Case cases[] = {{"shipped", 0, 0, 0.0}, {"understeer", 8.0, 24.0, 0.0}, {"oversteer", 24.0, 8.0, 0.0}};
  for (const Case& k : cases) {
    VehicleParams p = no_losses();
    for (std::size_t i = 0; i < p.wheels.size(); ++i) {
      const double b = i < 2 ? k.front_b : k.rear_b;
      if (b > 0) p.wheels[i].tyre.lat.B = b;
    }
    p.centre_of_mass.z += k.com_forward;
    const auto model = model_of(p);
    ASSERT_TRUE(model) << k.name;
    const LinearBicycle bike = linear_bicycle(*model);
    const double L = bike.wheelbase, K = bike.understeer;
    for (const double R : {50.0, 100.0}) {
      const double ay = 2.0, V = std::sqrt(ay * R);
      const double delta = L / R + K * ay;
      if (std::string(k.name) != "shipped") {
        EXPECT_GT(std::abs(K * ay), 0.15 * L / R) << k.name;
      }
      RigidCar car = make_car(model);
      const PlaneGround ground;
      ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
      set_speed(car, V);
      CarControls c;
      c.gear = 0;
      c.steer = delta / p.steering.max_wheel_angle;
      double yaw_rate = 0, speed = 0;
      ASSERT_TRUE(run(car, c, ground, 15.0, kDt, [&](double) {
        yaw_rate = car.state.angular_velocity.y;
        speed = glm::length(car.state.velocity);
        return true;
      }));
      const double r_model = speed * delta / (L + K * speed * speed);
      const double radius = speed / yaw_rate;
      const double delta_model = L / radius + K * speed * speed / radius;
      std::printf(
          "circle %s R=%.0f m: K %.5f rad/(m/s^2), V %.3f m/s, yaw rate %.5f vs %.5f rad/s (%+.3f%%), radius "
          "%.2f m, steer %.5f vs %.5f rad (%+.3f%%)\n",
          k.name, R, K, speed, yaw_rate, r_model, 100 * (yaw_rate / r_model - 1), radius, delta, delta_model,
          100 * (delta / delta_model - 1));
      EXPECT_LT(std::abs(yaw_rate / r_model - 1), 0.03) << k.name << " R=" << R;
      EXPECT_LT(std::abs(delta / delta_model - 1), 0.03) << k.name << " R=" << R;
      EXPECT_GT(radius, 0.9 * R) << k.name;
      EXPECT_LT(radius, 1.1 * R) << k.name;
    }
  }
}

// Energy on a frictionless 10% incline: the car slides down with only gravity and the suspension's normal
// forces; E = ½ m v² + ½ ωᵀIω + ½ Σ I_w ω_w² + m g y + spring energy stays constant. The error is measured
// against the energy converted, |E(t) − E(0)| / (E_kin(t) − E_kin(0)), at every step after the first 5 s.
TEST(Accuracy, frictionless_incline_conserves_energy_within_half_a_percent_over_60_s) {
  const VehicleParams p = no_losses();
  const auto model = model_of(p);
  RigidCar car = make_car(model);
  const PlaneGround ground = PlaneGround::incline(0.1, 0.0);
  ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
  const double e0 = mechanical_energy(car);
  CarControls c;
  c.gear = 0;
  double worst = 0;
  ASSERT_TRUE(run(car, c, ground, 60.0, kDt, [&](double t) {
    const double kinetic = 0.5 * p.mass * glm::dot(car.state.velocity, car.state.velocity);
    if (t >= 5) worst = std::max(worst, std::abs(mechanical_energy(car) - e0) / kinetic);
    return true;
  }));
  std::printf("frictionless incline: worst |dE| / converted energy %.5f%%, slid %.1f m\n", 100 * worst,
              -car.state.position.z);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(car.state.position.z, -1000);  // it did slide (about g sin θ t² / 2 = 1757 m)
}

// Parked on a 10% slope with the handbrake on: after 5 s of settling, the model origin moves less than
// 1 cm over 10 minutes, and within any 1 s window by less than 1 mm (rest jitter).
TEST(Accuracy, parked_on_a_10_percent_slope_with_the_handbrake_drifts_under_1_cm_in_10_minutes) {
  const auto model = model_of(passenger_car());
  for (const double yaw : {0.0, std::numbers::pi, 0.5 * std::numbers::pi}) {  // facing uphill, downhill, across
    RigidCar car = make_car(model);
    const PlaneGround ground = PlaneGround::incline(0.1);
    ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, yaw));
    CarControls c;
    c.gear = 0;
    c.handbrake = 1;
    ASSERT_TRUE(run(car, c, ground, 5.0, kDt, [](double) { return true; }));
    const glm::dvec3 start = model_origin(car);
    double drift = 0, jitter = 0;
    glm::dvec3 lo = start, hi = start;
    long k = 0;
    ASSERT_TRUE(run(car, c, ground, 600.0, kDt, [&](double) {
      const glm::dvec3 o = model_origin(car);
      drift = std::max(drift, glm::length(o - start));
      lo = glm::min(lo, o);
      hi = glm::max(hi, o);
      if (++k % 120 == 0) {
        jitter = std::max(jitter, glm::length(hi - lo));
        lo = hi = o;
      }
      return true;
    }));
    std::printf("parked (yaw %.2f): drift %.3e m over 10 min, jitter %.3e m\n", yaw, drift, jitter);
    EXPECT_LT(drift, 0.01) << yaw;
    EXPECT_LT(jitter, 0.001) << yaw;
  }
}

}  // namespace
}  // namespace cw::physics
