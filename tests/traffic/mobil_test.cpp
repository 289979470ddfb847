// MOBIL (Kesting, Treiber & Helbing 2007): a faster car behind a slower one changes lane when the target
// lane is free, and waits while the change would make the new follower brake harder than b_safe. The
// lateral move is a quintic smoothstep and never jumps.
#include <gtest/gtest.h>

#include <cmath>

#include "clearway/traffic/mobil.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kDt = 1.0 / 120;

TEST(Mobil, Criterion_weighs_own_gain_against_followers_loss_with_keep_right_bias) {
  // Δ = ã_c − a_c + p·[(ã_n − a_n) + (ã_o − a_o)]; left needs Δ > Δa_th + Δa_bias, right Δ ≥ Δa_th − Δa_bias.
  MobilParams p;  // p = 0.2, b_safe = 4, Δa_th = 0.2, Δa_bias = 0.2
  MobilInput in;
  in.self_now = -1.0;
  in.self_after = 0.5;
  in.new_follower_now = 0.2;
  in.new_follower_after = -0.8;
  EXPECT_NEAR(mobil_incentive(p, in), 1.5 + 0.2 * -1.0, 1e-12);
  EXPECT_TRUE(mobil_should_change(p, in, Side::left));
  in.self_after = -0.5;  // Δ = 0.3: enough to the right, not to the left
  EXPECT_FALSE(mobil_should_change(p, in, Side::left));
  EXPECT_TRUE(mobil_should_change(p, in, Side::right));
  in.self_after = 3.0;
  in.new_follower_after = -4.5;  // the new follower would brake harder than b_safe
  EXPECT_FALSE(mobil_safe(p, in));
  EXPECT_FALSE(mobil_should_change(p, in, Side::left));
}

TEST(Mobil, Fast_car_behind_slow_van_changes_to_the_free_lane_and_passes) {
  TrafficConfig c = test::exact_config();
  c.van.idm.v0 = 15.0;
  // An egoistic van: with politeness it would itself move left to let the car by (its old follower's
  // gain counts in MOBIL), which is the other way of being passed.
  c.van.mobil.politeness = 0.0;
  test::World w(test::straight_xodr(5000, 2), c);
  ASSERT_TRUE(w.sim);
  const CarId van = w.spawn(0, -2, 500, 15.0, VehicleType::van);
  const CarId car = w.spawn(0, -2, 400, 30.0);
  bool changed = false;
  for (int i = 0; i < 120 * 30; ++i) {
    w.sim->step(kDt);
    const CarState st = w.state(car);
    if (st.changing_from == -2) changed = true;
  }
  EXPECT_TRUE(changed);
  EXPECT_GT(w.state(car).position.s, w.state(van).position.s + 50.0);  // it passed the van
  EXPECT_EQ(w.sim->count_collisions(), 0u);
}

TEST(Mobil, No_change_while_a_fast_car_approaches_in_the_target_lane) {
  TrafficConfig c = test::exact_config();
  c.van.idm.v0 = 15.0;
  c.default_speed_limit = 45.0;
  c.car.idm.v0 = 40.0;
  c.van.mobil.politeness = 0.0;
  test::World w(test::straight_xodr(8000, 2), c);
  ASSERT_TRUE(w.sim);
  w.spawn(0, -2, 470, 15.0, VehicleType::van);
  const CarId car = w.spawn(0, -2, 420, 20.0);
  // In the target lane, 45 m behind and 20 m/s faster: a change now would make it brake at
  // s*²/s² ≫ b_safe = 4 m/s².
  const CarId fast = w.spawn(0, -1, 370, 40.0);
  int first_change = -1;
  int passed = -1;
  for (int i = 0; i < 120 * 30 && first_change < 0; ++i) {
    w.sim->step(kDt);
    if (passed < 0 && w.state(fast).position.s - w.state(fast).length > w.state(car).position.s) passed = i;
    if (w.state(car).changing_from == -2) first_change = i;
  }
  ASSERT_GE(passed, 0);
  EXPECT_GT(first_change, passed);  // it waited for the fast car, then changed
  EXPECT_EQ(w.sim->count_collisions(), 0u);
}

TEST(Mobil, Lane_change_moves_laterally_without_jumps_and_occupies_both_lanes) {
  // Lateral offset 3.5·(1 − smoothstep5(t/T)): the largest step at 120 Hz is 1.875·3.5/3/120 ≈ 1.8 cm.
  TrafficConfig c = test::exact_config();
  c.van.idm.v0 = 12.0;
  c.van.mobil.politeness = 0.0;
  test::World w(test::straight_xodr(5000, 2), c);
  ASSERT_TRUE(w.sim);
  w.spawn(0, -2, 500, 12.0, VehicleType::van);
  const CarId car = w.spawn(0, -2, 420, 30.0);
  const int left = w.graph->node(0, 0, -1), right = w.graph->node(0, 0, -2);
  CarPose prev;
  ASSERT_TRUE(w.sim->pose(car, prev));
  double max_step = 0, total = 0;
  bool both = false;
  for (int i = 0; i < 120 * 20; ++i) {
    w.sim->step(kDt);
    CarPose now;
    ASSERT_TRUE(w.sim->pose(car, now));
    // The road runs along inertial +x, so engine z = −y is the lateral direction.
    const double dz = std::abs(now.position.z - prev.position.z);
    max_step = std::max(max_step, dz);
    total += dz;
    if (w.state(car).changing_from == -2 && w.sim->cars_on_lane(left) == 1 && w.sim->cars_on_lane(right) == 2)
      both = true;
    prev = now;
  }
  EXPECT_TRUE(both);
  EXPECT_LT(max_step, 0.02);
  EXPECT_NEAR(total, 3.5, 0.05);  // one lane to the left, and it stays there (keep-right waits)
  EXPECT_EQ(w.state(car).position.lane, -1);
}

}  // namespace
}  // namespace cw::traffic
