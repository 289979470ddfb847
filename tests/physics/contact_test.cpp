// The automatic gearbox and the contacts at the wheel (collision.hpp), on a flat road:
//   - full throttle from rest to 150 km/h uses every gear it reaches in order, never shifts down, and
//     the engine never passes its redline by more than the limiter's band; held against a wall at full
//     throttle, with the wheels spinning, it still shifts up at the limiter;
//   - contacts never add energy: the cars' mechanical energy (physics::mechanical_energy) never rises
//     by more than what their engines did (CarState::engine_work_j), for two cars pressed together for
//     120 s, a car wedged between two others, a car pushed against a wall, a car dropped on another's
//     bonnet, and 300 random pile-ups of two to five cars; no body rises more than 0.3 m above the
//     road, and nothing is NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "clearway/physics/collision.hpp"
#include "clearway/physics/drivetrain.hpp"
#include "test_car.hpp"

namespace cw::physics {
namespace {

using test::model_of;

constexpr double kDt = 1.0 / 120.0;

// The largest height of a car's box bottom above its resting height on the plane (m): the lowest
// corner of its box, against where that corner sits when the car stands on its wheels.
double lift(const RigidCar& car, double rest_bottom) {
  const Obb b = car_box(car);
  double low = 1e9;
  for (int v = 0; v < 8; ++v) {
    glm::dvec3 p = b.centre;
    for (int k = 0; k < 3; ++k) p += ((v >> k) & 1 ? b.half[k] : -b.half[k]) * b.axes[k];
    low = std::min(low, p.y);
  }
  return low - rest_bottom;
}

struct Scene {
  std::vector<RigidCar> cars;
  std::vector<CarControls> controls;
  std::vector<Barrier> walls;
};

// The worst a run saw.
struct Seen {
  double energy_gain = -1e300;  // J: max over steps of (E − E0) − (W − W0), summed over the cars
  double lift = -1e300;         // m
  double speed = 0.0;           // m/s
  bool finite = true;
};

// The energy balance sums each step's ΔE − ΔW over the steps in which no car changed gear: at a shift
// the model couples the engine's flywheel to the wheels at the new gear's speed at once, without the
// clutch's slip, so its energy (part of mechanical_energy) jumps there by what no contact did.
Seen run(Scene& s, double seconds, const PlaneGround& ground) {
  std::vector<CarRef> refs;
  for (std::size_t i = 0; i < s.cars.size(); ++i) refs.push_back({&s.cars[i], &s.controls[i]});
  const BarrierSet barriers(s.walls);
  auto totals = [&](double& e, double& w, std::vector<int>& gears, bool& shifting) {
    e = w = 0.0;
    gears.clear();
    shifting = false;
    for (const RigidCar& c : s.cars) {
      e += mechanical_energy(c);
      w += c.state.engine_work_j;
      gears.push_back(c.state.gear);
      shifting = shifting || c.state.shift_timer > 0.0;
    }
  };
  double e_last = 0.0, w_last = 0.0, balance = 0.0;
  std::vector<int> gears_last, gears;
  bool shifting_last = false, shifting = false;
  totals(e_last, w_last, gears_last, shifting_last);
  const double rest_bottom = lift(s.cars.front(), 0.0);  // every test car starts on its wheels
  Seen seen;
  for (long k = 0; k < std::lround(seconds / kDt); ++k) {
    step_cars(refs, ground, barriers, {}, kDt);
    for (const RigidCar& c : s.cars) {
      seen.finite = seen.finite && test::finite(c);
      seen.lift = std::max(seen.lift, lift(c, rest_bottom));
      seen.speed = std::max(seen.speed, glm::length(c.state.velocity));
    }
    if (!seen.finite) break;
    double e = 0.0, w = 0.0;
    totals(e, w, gears, shifting);
    if (gears == gears_last && !shifting && !shifting_last) balance += (e - e_last) - (w - w_last);
    seen.energy_gain = std::max(seen.energy_gain, balance);
    e_last = e;
    w_last = w;
    gears_last = gears;
    shifting_last = shifting;
  }
  return seen;
}

// The bounds every contact case is held to: finite, no energy beyond the engines' work, lifted under 0.3 m.
void expect_settled(const Seen& seen, const char* what) {
  EXPECT_TRUE(seen.finite) << what;
  EXPECT_LE(seen.energy_gain, 0.0) << what << ": J beyond the engines' work";
  EXPECT_LT(seen.lift, 0.3) << what;
  std::printf("%s: energy beyond the engines' work %.1f J, lift %.3f m, speed max %.2f m/s\n", what,
              seen.energy_gain, seen.lift, seen.speed);
}

RigidCar car_at(const std::shared_ptr<const CarModel>& model, const PlaneGround& ground, glm::dvec3 at,
                double yaw) {
  RigidCar c = make_car(model);
  EXPECT_TRUE(place_on_ground(c, ground, at, yaw));
  return c;
}

TEST(Gearbox, full_throttle_from_rest_to_150_kmh_uses_every_gear_in_order) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  RigidCar car = car_at(model, ground, {0, 0, 0}, 0);
  CarControls c;
  c.throttle = 1.0;
  std::vector<int> gears{car.state.gear};
  double rpm_max = 0.0, t = 0.0;
  const double redline = model->params.engine.redline_rpm;
  ASSERT_TRUE(test::run(car, c, ground, 60.0, kDt, [&](double time) {
    t = time;
    if (car.state.gear != gears.back()) gears.push_back(car.state.gear);
    rpm_max = std::max(rpm_max, car.state.engine_rpm);
    return forward_speed(car) < 150.0 / 3.6;
  }));
  ASSERT_GE(forward_speed(car), 150.0 / 3.6) << "150 km/h within 60 s";
  // 1, 2, 3, 4: each gear once, in order (5th is above 150 km/h for this car).
  ASSERT_GE(gears.size(), 4u);
  for (std::size_t i = 0; i < gears.size(); ++i) EXPECT_EQ(gears[i], static_cast<int>(i) + 1) << "shift " << i;
  EXPECT_LE(rpm_max, redline + kLimiterBandRpm);
  std::printf("0-150 km/h in %.1f s, gears 1-%d, rpm max %.0f (redline %.0f)\n", t, gears.back(), rpm_max,
              redline);
}

TEST(Gearbox, shifts_up_by_the_engine_speed_while_the_driven_wheels_spin) {
  // Full throttle from rest on a wet, low-grip road (μ 0.3): the driven wheels spin, so the engine
  // reaches the upshift point well before the road speed would take it there, and the automatic shifts
  // up then, by the engine's speed; the shifts still go up in order, without hunting, and the engine
  // stays within the limiter's band.
  const auto model = model_of(passenger_car());
  const PlaneGround ground(glm::dvec3(0.0), glm::dvec3(0, 1, 0), 0.3);
  RigidCar car = car_at(model, ground, {0, 0, 0}, 0);
  CarControls c;
  c.throttle = 1.0;
  const GearboxParams& g = model->params.gearbox;
  std::vector<int> gears{car.state.gear};
  double road_rpm_at_first = -1.0, rpm_max = 0.0;
  ASSERT_TRUE(test::run(car, c, ground, 30.0, kDt, [&](double) {
    if (car.state.gear != gears.back()) {
      if (gears.size() == 1)
        road_rpm_at_first = forward_speed(car) / model->driven_radius * overall_ratio(g, 1) * 60.0 / 6.283185307179586;
      gears.push_back(car.state.gear);
    }
    rpm_max = std::max(rpm_max, car.state.engine_rpm);
    return true;
  }));
  ASSERT_GE(gears.size(), 2u) << "it never shifted up";
  EXPECT_LT(road_rpm_at_first, 0.9 * g.upshift_rpm) << "the first upshift came from the spinning wheels";
  for (std::size_t i = 1; i < gears.size(); ++i) EXPECT_EQ(gears[i], gears[i - 1] + 1) << "shift " << i;
  EXPECT_LE(rpm_max, model->params.engine.redline_rpm + kLimiterBandRpm);
  std::printf("on μ 0.3: first upshift at a road-speed engine speed of %.0f rpm (upshift point %.0f), gears "
              "1-%d, rpm max %.0f\n",
              road_rpm_at_first, g.upshift_rpm, gears.back(), rpm_max);
}

TEST(Contacts, two_cars_pressed_together_for_120_s_gain_no_energy_beyond_the_engine_work) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  Scene s;
  s.cars.push_back(car_at(model, ground, {0, 0, 0}, 0));
  const double length = model->params.dimensions.z;
  s.cars.push_back(car_at(model, ground, {0, 0, length - 0.01}, 0));  // 1 cm into the one ahead
  s.controls.resize(2);
  s.controls[0].throttle = 1.0;  // pushing
  s.controls[1].brake = 1.0;     // held
  s.controls[1].handbrake = 1.0;
  const Seen seen = run(s, 120.0, ground);
  expect_settled(seen, "pressed 120 s");
  EXPECT_LT(seen.speed, 5.0);
}

TEST(Contacts, a_car_wedged_between_two_others_settles) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  Scene s;
  const double length = model->params.dimensions.z;
  for (int i = 0; i < 3; ++i) s.cars.push_back(car_at(model, ground, {0, 0, i * (length - 0.03)}, 0));
  s.controls.resize(3);
  s.controls[0].throttle = 0.6;  // the rear one pushes the middle one into the braked front one
  s.controls[2].brake = 1.0;
  expect_settled(run(s, 20.0, ground), "wedged between two");
}

TEST(Contacts, a_car_wedged_against_a_barrier_settles) {
  // One car sideways against a wall, another pushing it into the wall at an angle.
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  Scene s;
  s.cars.push_back(car_at(model, ground, {0, 0, 0}, 0));
  const Obb b = car_box(s.cars[0]);
  Obb wall;
  wall.centre = glm::dvec3(b.centre.x + b.half.x + 0.25 - 0.01, 1.0, 0.0);
  wall.half = glm::dvec3(0.25, 1.0, 10.0);
  s.walls.push_back({wall, false});
  s.cars.push_back(car_at(model, ground, {-3.2, 0, -0.5}, 1.2));  // heading into the first one's side
  s.controls.resize(2);
  s.controls[1].throttle = 1.0;
  expect_settled(run(s, 20.0, ground), "wedged against a wall");
}

TEST(Contacts, a_car_dropped_on_anothers_bonnet_settles) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  Scene s;
  s.cars.push_back(car_at(model, ground, {0, 0, 0}, 0));
  const Obb lower = car_box(s.cars[0]);
  // The second car 5 cm above the first one's roof line, half over its front.
  RigidCar upper = car_at(model, ground, {0, 0, 2.5}, 0);
  const double up = 2.0 * lower.half.y + 0.05;
  upper.state.position.y += up;
  s.cars.push_back(upper);
  s.controls.resize(2);
  const Seen seen = run(s, 20.0, ground);
  EXPECT_TRUE(seen.finite);
  EXPECT_LE(seen.energy_gain, 0.0);
  // It starts a box's height up; it may only come down.
  EXPECT_LT(seen.lift, up + 0.3);
  const double end = lift(s.cars[1], lift(s.cars[0], 0.0));
  std::printf("on the bonnet: energy beyond the engines' work %.1f J, lift max %.3f m (start %.3f), end %.3f m\n",
              seen.energy_gain, seen.lift, up, end);
}

TEST(Contacts, three_hundred_random_pileups_gain_no_energy) {
  const auto model = model_of(passenger_car());
  const PlaneGround ground;
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_gain = -1e300, worst_lift = -1e300;
  int bad = 0;
  for (int seed = 0; seed < 300; ++seed) {
    // Two to five cars around the origin, apart, heading anywhere, rolling at up to 15 m/s towards the
    // middle, some at full throttle: they meet within the 4 s.
    Scene s;
    const int n = 2 + seed % 4;
    for (int i = 0; i < n; ++i) {
      for (int attempt = 0; attempt < 50; ++attempt) {
        const double a = 6.283185307179586 * unit(rng), r = 4.0 + 6.0 * unit(rng);
        const glm::dvec3 at(r * std::cos(a), 0.0, r * std::sin(a));
        RigidCar c = car_at(model, ground, at, 6.283185307179586 * unit(rng));
        bool apart = true;
        Contact contact;
        for (const RigidCar& o : s.cars) apart = apart && !obb_overlap(grown(car_box(c), 0.2), car_box(o), contact);
        if (!apart) continue;
        set_speed(c, 15.0 * unit(rng));
        // Turned towards the middle, so the cars meet.
        c.state.velocity = -glm::normalize(at) * glm::length(c.state.velocity);
        s.cars.push_back(c);
        CarControls ctl;
        ctl.throttle = unit(rng) < 0.3 ? 1.0 : 0.0;
        ctl.steer = 2.0 * unit(rng) - 1.0;
        s.controls.push_back(ctl);
        break;
      }
    }
    const Seen seen = run(s, 4.0, ground);
    worst_gain = std::max(worst_gain, seen.energy_gain);
    worst_lift = std::max(worst_lift, seen.lift);
    const bool ok = seen.finite && seen.energy_gain <= 0.0 && seen.lift < 0.3;
    if (!ok && bad++ < 5)
      ADD_FAILURE() << "seed " << seed << " (" << s.cars.size() << " cars): finite " << seen.finite
                    << ", energy beyond the engines' work " << seen.energy_gain << " J, lift " << seen.lift << " m";
  }
  EXPECT_EQ(bad, 0);
  std::printf("300 pile-ups: largest energy beyond the engines' work %.1f J, lift %.3f m\n", worst_gain,
              worst_lift);
}

}  // namespace
}  // namespace cw::physics
