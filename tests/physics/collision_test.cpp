// Collisions: the separating-axis test, impulses that conserve momentum, and no tunnelling at a closing
// speed of 250 km/h, head-on, side-on and into a barrier, at 1/120 and 1/30 s steps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <glm/gtc/quaternion.hpp>

#include "clearway/physics/collision.hpp"
#include "test_car.hpp"

namespace cw::physics {
namespace {
using test::model_of;

TEST(Collision, sat_separates_apart_boxes_and_finds_the_least_penetration_axis) {
  Obb a, b;
  a.half = b.half = glm::dvec3(1.0);
  b.centre = glm::dvec3(2.5, 0, 0);
  Contact c;
  EXPECT_FALSE(obb_overlap(a, b, c));
  b.centre = glm::dvec3(1.8, 0.5, 0);
  ASSERT_TRUE(obb_overlap(a, b, c));
  EXPECT_NEAR(c.normal.x, 1.0, 1e-12);
  EXPECT_NEAR(c.depth, 0.2, 1e-12);
  // Rotated 45° about y: a corner pokes into a; separated only along an edge-edge or b-face axis.
  b.axes = glm::mat3_cast(glm::angleAxis(0.78539816339744831, glm::dvec3(0, 1, 0)));
  b.centre = glm::dvec3(2.5, 0, 0);  // corner at 2.5 − √2 = 1.086 > 1: apart
  EXPECT_FALSE(obb_overlap(a, b, c));
  b.centre = glm::dvec3(2.3, 0, 0);  // corner at 0.886: 0.114 deep
  ASSERT_TRUE(obb_overlap(a, b, c));
  EXPECT_NEAR(c.depth, 0.1142, 1e-3);
}

TEST(Collision, an_impact_conserves_linear_momentum) {
  const auto model = model_of(passenger_car());
  RigidCar a = make_car(model, {0, 1, 0}), b = make_car(model, {0.3, 1, 4.4});
  a.state.velocity = glm::dvec3(0, 0, 20);
  Contact c;
  ASSERT_TRUE(obb_overlap(car_box(a), car_box(b), c));
  const glm::dvec3 before = a.state.velocity + b.state.velocity;
  EXPECT_TRUE(resolve_contact(a, &b, c, ContactSettings{}, 1.0 / 480.0));
  const glm::dvec3 after = a.state.velocity + b.state.velocity;
  EXPECT_LT(glm::length(after - before), 1e-9);
  EXPECT_GT(b.state.velocity.z, 5.0);
}

struct Pair {
  RigidCar a, b;
};

// Runs two cars (or one and a wall) for `seconds`; the cars' controls are at rest.
void run_cars(std::vector<RigidCar*> cars, const std::vector<Obb>& walls, double dt, double seconds) {
  const PlaneGround ground;
  std::vector<CarRef> refs;
  for (RigidCar* c : cars) refs.push_back({c, nullptr});
  std::vector<Barrier> boxes;
  for (const Obb& w : walls) boxes.push_back({w, false});
  const BarrierSet barriers(std::move(boxes));
  for (long k = 0; k < std::lround(seconds / dt); ++k) {
    step_cars(refs, ground, barriers, {}, dt);
    for (RigidCar* c : cars) ASSERT_TRUE(test::finite(*c));
  }
}

TEST(Collision, cars_closing_at_250_kmh_do_not_pass_through_each_other) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  for (const double dt : {1.0 / 120, 1.0 / 30}) {
    // Head-on, each at 125 km/h.
    RigidCar a = make_car(model), b = make_car(model);
    ASSERT_TRUE(place_on_ground(a, ground, {0, 0, 0}, 0));
    ASSERT_TRUE(place_on_ground(b, ground, {0.4, 0, 30}, std::numbers::pi));
    set_speed(a, 125 / 3.6);
    set_speed(b, 125 / 3.6);
    run_cars({&a, &b}, {}, dt, 2.0);
    EXPECT_LT(a.state.position.z, b.state.position.z) << dt;
    Contact c;
    EXPECT_LT(a.state.velocity.z, 20.0) << dt;  // they met
    EXPECT_FALSE(obb_overlap(car_box(a), car_box(b), c) && c.depth > 0.1) << dt;

    // Side impact: a at 250 km/h into the flank of a parked car.
    RigidCar s = make_car(model), t = make_car(model);
    ASSERT_TRUE(place_on_ground(s, ground, {0, 0, 0}, 0));
    ASSERT_TRUE(place_on_ground(t, ground, {0, 0, 40}, 1.5707963267949));
    set_speed(s, 250 / 3.6);
    run_cars({&s, &t}, {}, dt, 1.5);
    EXPECT_LT(s.state.position.z, t.state.position.z) << dt;
    EXPECT_GT(t.state.velocity.z, 5.0) << dt;  // the parked car was hit
  }
}

TEST(Collision, a_car_at_250_kmh_stops_at_a_barrier) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  Obb wall;
  wall.centre = glm::dvec3(0, 1, 50);
  wall.half = glm::dvec3(10, 1, 0.1);  // a 20 cm thick wall
  for (const double dt : {1.0 / 120, 1.0 / 30}) {
    RigidCar car = make_car(model);
    ASSERT_TRUE(place_on_ground(car, ground, {0, 0, 0}, 0));
    set_speed(car, 250 / 3.6);
    run_cars({&car}, {wall}, dt, 2.0);
    EXPECT_LT(car.state.position.z + 0.5 * model->params.dimensions.z, 50.0) << dt;
    EXPECT_LT(car.state.velocity.z, 20.0) << dt;
  }
}

}  // namespace
}  // namespace cw::physics
