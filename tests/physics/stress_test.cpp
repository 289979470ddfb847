// Numerical stress: step sizes from 1/1000 to 1/30 s, 400 km/h, a 2 s frame hitch through the ECS
// fixed-step driver, 100 km from the origin, stiff springs, a drop and landing, NaN controls. A state that
// turns NaN or infinite fails the test at that step (test_car.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "clearway/ecs/world.hpp"
#include "test_car.hpp"

namespace cw::physics {
namespace {
using test::model_of;
using test::run;

// A manoeuvre that exercises everything: full throttle from rest, a slalom, then full braking.
CarControls manoeuvre(double t) {
  CarControls c;
  c.throttle = t < 6 ? 1.0 : 0.0;
  c.brake = t >= 8 ? 1.0 : 0.0;
  c.steer = t > 2 ? 0.3 * std::sin(2.0 * (t - 2)) : 0.0;
  return c;
}

TEST(Stress, every_step_from_1_over_1000_to_1_over_30_s_is_stable_and_agrees) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  glm::dvec3 reference(0.0);
  for (const double dt : {1.0 / 1000, 1.0 / 480, 1.0 / 240, 1.0 / 120, 1.0 / 60, 1.0 / 30}) {
    RigidCar car = make_car(model);
    ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
    CarControls c = manoeuvre(0);
    ASSERT_TRUE(run(car, c, ground, 12.0, dt, [&](double t) {
      c = manoeuvre(t);
      return true;
    })) << dt;
    const glm::dvec3 end = model_origin(car);
    if (dt == 1.0 / 1000) reference = end;
    std::printf("dt 1/%.0f s: end (%.3f, %.3f, %.3f), %.3f m from the 1/1000 s run\n", 1 / dt, end.x, end.y,
                end.z, glm::length(end - reference));
    EXPECT_GT(end.z, 50.0) << dt;                        // it drove
    EXPECT_LT(glm::length(end - reference), 2.0) << dt;  // and the same way (12 s, ~100 m of slalom)
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(car.state.wheels[static_cast<std::size_t>(i)].contact) << dt;
  }
}

TEST(Stress, at_400_kmh_the_car_stays_on_the_road_and_brakes_to_a_stop) {
  VehicleParams p = passenger_car();
  p.brakes.abs = true;
  const auto model = model_of(p);
  const PlaneGround ground;
  for (const double dt : {1.0 / 120, 1.0 / 30}) {
    RigidCar car = make_car(model);
    ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
    set_speed(car, 400 / 3.6);
    CarControls c;
    c.gear = 5;
    c.throttle = 1;
    double max_height = 0, min_load = 1e9;
    ASSERT_TRUE(run(car, c, ground, 20.0, dt, [&](double t) {
      c.steer = t < 5 ? 0.01 * std::sin(3 * t) : 0.0;
      c.throttle = t < 5 ? 1.0 : 0.0;
      c.brake = t >= 5 ? 1.0 : 0.0;
      max_height = std::max(max_height, model_origin(car).y);
      if (t < 5) min_load = std::min(min_load, car.state.wheels[0].load + car.state.wheels[1].load);
      return true;
    })) << dt;
    EXPECT_LT(max_height, 0.05) << dt;  // never airborne
    EXPECT_GT(min_load, 1000.0) << dt;
    EXPECT_LT(glm::length(car.state.velocity), 0.05) << dt;  // stopped within 15 s from 400 km/h
  }
}

TEST(Stress, a_2_s_frame_hitch_runs_the_capped_steps_and_nothing_jumps) {
  ecs::World world;
  auto scene = std::make_shared<PhysicsScene>();
  scene->ground = std::make_shared<PlaneGround>();
  ASSERT_TRUE(add_physics_system(world, scene));
  const auto model = model_of(passenger_car());
  const ecs::Entity e = world.create();
  RigidCar car = make_car(model);
  ASSERT_TRUE(place_on_ground(car, *scene->ground, {0, 0, 0}, 0));
  set_speed(car, 30);
  world.add<RigidCar>(e, car);
  world.add<scene::Transform>(e);
  CarControls c;
  c.throttle = 0.5;
  world.add<CarControls>(e, c);
  for (int f = 0; f < 60; ++f) world.run_frame(1.0 / 60);
  const glm::dvec3 before = world.get<scene::Transform>(e).position;
  const std::uint64_t steps = world.schedule().fixed_step().steps();
  world.run_frame(2.0);
  const std::uint64_t ran = world.schedule().fixed_step().steps() - steps;
  EXPECT_EQ(ran, ecs::FixedStep::kDefaultMaxSteps);
  const glm::dvec3 after = world.get<scene::Transform>(e).position;
  // 8 steps of 1/120 s at ~30 m/s: about 2 m, not 60 m.
  EXPECT_NEAR(glm::length(after - before), 30.0 * ran / 120.0, 0.5);
  for (int f = 0; f < 60; ++f) world.run_frame(1.0 / 60);
  EXPECT_TRUE(test::finite(world.get<RigidCar>(e)));
}

TEST(Stress, a_car_100_km_from_the_origin_follows_the_same_trajectory_within_1_mm_over_10_s) {
  const auto model = model_of(passenger_car());
  const glm::dvec3 far(100e3, 0.0, -100e3 / std::sqrt(2.0));  // > 100 km in the plane: 122 km
  glm::dvec3 path[2][11];
  for (int run_i = 0; run_i < 2; ++run_i) {
    const glm::dvec3 base = run_i == 0 ? glm::dvec3(0.0) : far;
    const PlaneGround ground(base + glm::dvec3(0, 120.0 * run_i, 0));
    RigidCar car = make_car(model);
    ASSERT_TRUE(place_on_ground(car, ground, base + glm::dvec3(0, 120.0 * run_i, 0), 0.3));
    CarControls c = manoeuvre(0);
    int sample = 0;
    path[run_i][sample++] = model_origin(car) - base;
    ASSERT_TRUE(run(car, c, ground, 10.0, 1.0 / 120, [&](double t) {
      c = manoeuvre(t);
      if (std::abs(t - std::round(t)) < 1e-6) path[run_i][sample++] = model_origin(car) - base;
      return true;
    }));
  }
  double worst = 0;
  for (int i = 0; i <= 10; ++i)
    worst = std::max(worst, glm::length(path[1][i] - glm::dvec3(0, 120, 0) - path[0][i]));
  std::printf("far from the origin: worst difference %.3e m over 10 s (%.1f m driven)\n", worst,
              glm::length(path[0][10] - path[0][0]));
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(glm::length(path[0][10] - path[0][0]), 50.0);
}

TEST(Stress, stiff_suspension_and_a_1_m_drop_land_and_settle) {
  VehicleParams p = passenger_car();
  for (WheelParams& w : p.wheels) {
    w.suspension.stiffness = 250000;  // a race car's springs, 7x the default
    w.suspension.damping = 12000;
  }
  const auto model = model_of(p);
  for (const double dt : {1.0 / 1000, 1.0 / 120, 1.0 / 30}) {
    const PlaneGround ground;
    RigidCar car = make_car(model);
    ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
    const double rest_y = car.state.position.y;
    car.state.position.y += 1.0;  // every wheel in the air
    set_speed(car, 20);
    CarControls c;
    c.gear = 0;
    bool airborne = false, landed = false;
    ASSERT_TRUE(run(car, c, ground, 6.0, dt, [&](double) {
      bool any = false;
      for (int i = 0; i < 4; ++i) any = any || car.state.wheels[static_cast<std::size_t>(i)].contact;
      airborne = airborne || !any;
      landed = landed || (airborne && any);
      return true;
    })) << dt;
    EXPECT_TRUE(airborne && landed) << dt;
    EXPECT_NEAR(car.state.position.y, rest_y, 0.01) << dt;  // settled back at the static ride height
    EXPECT_LT(std::abs(car.state.angular_velocity.x) + std::abs(car.state.angular_velocity.z), 0.01) << dt;
  }
}

TEST(Stress, nan_and_out_of_range_controls_are_rejected_and_never_reach_the_state) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  RigidCar car = make_car(model);
  ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
  CarControls c;
  c.throttle = std::nan("");
  c.steer = INFINITY;
  c.brake = 7;  // clamped to 1
  c.gear = 99;  // clamped to top
  ASSERT_TRUE(run(car, c, ground, 2.0, 1.0 / 120, [](double) { return true; }));
  EXPECT_GT(car.state.rejected_controls, 0u);
  EXPECT_LT(glm::length(car.state.velocity), 0.01);
}

TEST(Stress, invalid_params_are_refused_with_the_field_named) {
  VehicleParams p = passenger_car();
  p.mass = 0;
  auto m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_EQ(m.code(), Errc::bad_value);
  EXPECT_NE(m.message().find("mass"), std::string::npos) << m.message();
  p = passenger_car();
  p.wheels[2].tyre.radius = std::nan("");
  m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_NE(m.message().find("wheels[2].tyre.radius"), std::string::npos) << m.message();
  p = passenger_car();
  p.centre_of_mass.z = 5;  // in front of the front axle
  m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_EQ(m.code(), Errc::bad_value);
  EXPECT_NE(m.message().find("centre of mass"), std::string::npos) << m.message();
}

// The check of build_car_model (car.cpp): semi-implicit Euler is stable for (ωh)² + 2ch/m ≤ 4 on each
// spring, with m the mass it moves. A tiny inertia makes the body's mass at the wheel tiny; a 1 kg car on
// 1e8 N/m springs has ω = 20,000 rad/s. Both passed the old range checks and are refused by name now.
TEST(Stress, springs_too_stiff_for_the_sub_step_are_refused_naming_the_stable_range) {
  VehicleParams p = passenger_car();
  p.inertia = glm::dvec3(1e-6);
  auto m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_EQ(m.code(), Errc::bad_value);
  EXPECT_NE(m.message().find("wheels[0].suspension.stiffness: the spring on the body gives omega*h = "),
            std::string::npos)
      << m.message();
  EXPECT_NE(m.message().find("(omega*h)^2 + 2*c*h/m <= 4 and Clearway accepts up to 3"), std::string::npos)
      << m.message();
  p = passenger_car();
  p.mass = 1;
  p.inertia = glm::dvec3(0.0);  // a box of the dimensions
  for (WheelParams& w : p.wheels) w.suspension.stiffness = 1e8;
  m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_EQ(m.message().rfind("wheels[0].suspension.stiffness", 0), 0u) << m.message();
  p = passenger_car();
  p.wheels[3].tyre.inertia = 0.05;  // a wheel of 50 g·m² on the sedan's carcass
  m = build_car_model(p);
  EXPECT_FALSE(m);
  EXPECT_EQ(m.message().rfind("wheels[3].tyre.inertia: the wheel's spin against its carcass", 0), 0u)
      << m.message();
  // What is shipped and the race-car springs of the test above pass.
  p = passenger_car();
  m = build_car_model(p);
  EXPECT_TRUE(m) << m.message();
  for (WheelParams& w : p.wheels) {
    w.suspension.stiffness = 250000;
    w.suspension.damping = 12000;
  }
  m = build_car_model(p);
  EXPECT_TRUE(m) << m.message();
}

// The real stability limit, with no sub-steps (max_substep = the step), measured: the sedan at rest with
// one wheel's spin disturbed by 0.1 rad/s. Its stiffest mode is that spin against the tyre carcass
// (k r²/I = 42,700 s⁻²). Up to a 1/157 s step the disturbance stays below 0.2 rad/s; from 1/136 s on the
// wheels chatter at over 5 rad/s, a limit cycle that tyre saturation bounds (it never turns NaN). The
// linear bound the model check uses, (ωh)² + 2ch/m ≤ 4 with the carcass damping, puts the limit at
// 1/185 s: conservative by about 25 %. This is why the physics sub-steps at 1/480 s.
TEST(Stress, without_sub_steps_the_car_is_stable_up_to_1_over_157_s_and_chatters_from_1_over_136_s) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  auto peak_spin = [&](double dt) {
    RigidCar car = make_car(model);
    EXPECT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
    car.state.wheels[0].omega = 0.1;  // a small disturbance of the stiffest mode
    PhysicsSettings settings;
    settings.max_substep = dt;
    CarControls c;
    c.brake = 0;
    CarRef ref{&car, &c};
    double peak = 0;
    for (int k = 0; k < static_cast<int>(2.0 / dt); ++k) {
      step_cars(std::span<const CarRef>(&ref, 1), ground, {}, settings, dt);
      if (!test::finite(car)) return std::numeric_limits<double>::infinity();
      for (int i = 0; i < 4; ++i) peak = std::max(peak, std::abs(car.state.wheels[static_cast<std::size_t>(i)].omega));
    }
    return peak;
  };
  for (const double hz : {480.0, 240.0, 185.0, 157.0}) EXPECT_LT(peak_spin(1.0 / hz), 0.2) << "dt = 1/" << hz;
  for (const double hz : {136.0, 120.0, 60.0, 30.0}) {
    const double peak = peak_spin(1.0 / hz);
    EXPECT_GT(peak, 5.0) << "dt = 1/" << hz;
    EXPECT_LT(peak, 100.0) << "dt = 1/" << hz << ": bounded by the tyres";
  }
}

}  // namespace
}  // namespace cw::physics
