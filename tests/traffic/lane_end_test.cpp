// Lane ends, speed limits, the player's car and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "clearway/traffic/idm.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kDt = 1.0 / 120;

TEST(LaneEnd, Car_stops_before_a_dead_end) {
  // A dead end is a stopped obstacle at the lane's end minus stop_margin: IDM brings the car to rest
  // between stop_margin and stop_margin + s0 + a little before it.
  test::World w(test::straight_xodr(1000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId car = w.spawn(0, -1, 100, 30.0);
  double max_s = 0;
  for (int i = 0; i < 120 * 120; ++i) {
    w.sim->step(kDt);
    max_s = std::max(max_s, w.state(car).position.s);
  }
  EXPECT_NEAR(w.state(car).speed, 0.0, 1e-3);
  EXPECT_LT(max_s, 1000.0 - 1.0);
  EXPECT_GT(w.state(car).position.s, 1000.0 - 1.0 - 2.0 - 1.0);
}

// Through an OpenDRIVE 1.7 direct junction (tests/road/data/direct_junction.xodr): a car on road 1's
// right lane drives on into road 2 without stopping, and one on road 2's left lane into road 1; each comes
// to rest only before its far dead end.
TEST(LaneEnd, Cars_drive_through_a_direct_junction_both_ways) {
  std::ifstream in(std::string(CW_ROAD_TEST_DATA) + "/direct_junction.xodr");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  test::World w(text, test::exact_config());
  ASSERT_TRUE(w.sim);
  const int r1 = w.net.road_index("1"), r2 = w.net.road_index("2");
  const CarId east = w.spawn(r1, -1, 20, 20.0);
  const CarId west = w.spawn(r2, 1, 280, 20.0);
  double slowest_crossing = 1e9;
  for (int i = 0; i < 120 * 60; ++i) {
    w.sim->step(kDt);
    const CarState e = w.state(east);
    if (std::abs(e.position.s - (e.position.road == r1 ? 200.0 : 0.0)) < 20.0)
      slowest_crossing = std::min(slowest_crossing, e.speed);
  }
  const CarState e = w.state(east), o = w.state(west);
  EXPECT_EQ(e.position.road, r2);
  EXPECT_EQ(e.position.lane, -1);
  EXPECT_GT(e.position.s, 250.0);  // near road 2's end, 300 m
  EXPECT_GT(slowest_crossing, 15.0) << "the car braked for the junction as for a dead end";
  EXPECT_EQ(o.position.road, r1);
  EXPECT_EQ(o.position.lane, 1);
  EXPECT_LT(o.position.s, 50.0);  // near road 1's start, driven against s
  EXPECT_EQ(w.sim->count_collisions(), 0u);
}

// A released car pushed against another in a pile-up is not taken back into a collision IDM cannot undo
// (it never reverses): reclaim() refuses while its bumper is within 0.5 m of a car in its lane, and takes
// it once there is room. Found by the 30-minute soak (clearway soak), which counted such pairs.
TEST(Handover, A_released_car_touching_another_is_not_reclaimed_until_there_is_room) {
  test::World w(test::straight_xodr(1000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId a = w.spawn(0, -1, 100, 0.0);
  const CarId b = w.spawn(0, -1, 200, 0.0);
  const double len = w.state(b).length;
  ASSERT_TRUE(w.sim->release(b));
  // b's rear bumper at 100.2 m: 0.2 m in front of a's front bumper.
  ASSERT_TRUE(w.sim->set_external(b, road::LanePosition{0, 0, -1, 100.2 + len}, 0.0));
  EXPECT_FALSE(w.sim->reclaim(b));
  ASSERT_TRUE(w.sim->set_external(b, road::LanePosition{0, 0, -1, 99.0}, 0.0));  // overlapping a
  EXPECT_FALSE(w.sim->reclaim(b));
  ASSERT_TRUE(w.sim->set_external(b, road::LanePosition{0, 0, -1, 101.0 + len}, 0.0));  // 1 m of room
  EXPECT_TRUE(w.sim->reclaim(b));
  for (int i = 0; i < 120 * 10; ++i) {
    w.sim->step(kDt);
    ASSERT_EQ(w.sim->count_collisions(), 0u) << "step " << i;
  }
  EXPECT_GT(w.state(b).position.s, w.state(a).position.s);
}

// A car spawned at a given speed must be able to slow to its leader's before the jam distance with at most
// b_safe = 4 m/s²: (v − v_l)² ≤ 2 b_safe (gap − s0). 21.6 m/s behind a 4.2 m/s car 4.4 m ahead (what the
// soak caught at the network entry, behind a car changing out of the lane) needs 63 m/s² and is refused;
// 30 m/s 75 m behind a 12 m/s van needs 2.2 m/s² and is accepted.
TEST(Spawn, A_car_that_could_not_brake_in_time_for_the_car_ahead_is_refused) {
  test::World w(test::straight_xodr(1000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId slow = w.spawn(0, -1, 100, 4.2);
  const double len = w.state(slow).length;
  const Result<CarId> fast =
      w.sim->spawn(road::LanePosition{0, 0, -1, 100 - len - 4.4}, VehicleType::car, 21.6);
  EXPECT_FALSE(fast);
  EXPECT_FALSE(fast->valid());
  EXPECT_EQ(fast.code(), Errc::bad_value);
  EXPECT_EQ(fast.message(), "traffic: spawn: the car could not brake in time for the car ahead");
  const Result<CarId> behind =
      w.sim->spawn(road::LanePosition{0, 0, -1, 100 - len - 75}, VehicleType::car, 4.2 + 18);
  EXPECT_TRUE(behind) << behind.message();
}

TEST(LaneEnd, Car_on_an_ending_lane_merges_off_it_and_drives_on) {
  test::World w(test::straight_xodr(3000, 2, 800), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId car = w.spawn(0, -2, 100, 25.0);
  for (int i = 0; i < 120 * 60; ++i) w.sim->step(kDt);
  const CarState st = w.state(car);
  EXPECT_EQ(st.position.lane, -1);
  EXPECT_GT(st.position.s, 1200.0);
}

TEST(LaneEnd, Merging_car_waits_for_a_gap_in_a_queue_and_nobody_collides) {
  TrafficConfig c = test::exact_config();
  test::World w(test::straight_xodr(4000, 2, 800), c);
  ASSERT_TRUE(w.sim);
  for (int i = 0; i < 12; ++i) w.spawn(0, -1, 100 + 45.0 * i, 20.0);
  for (int i = 0; i < 6; ++i) w.spawn(0, -2, 150 + 60.0 * i, 20.0);
  for (int i = 0; i < 120 * 120; ++i) {
    w.sim->step(kDt);
    ASSERT_EQ(w.sim->count_collisions(), 0u) << "step " << i;
  }
  std::vector<CarId> ids;
  w.sim->cars(ids);
  int past = 0;
  for (const CarId id : ids) {
    const CarState st = w.state(id);
    if (st.position.s > 810.0 || st.position.section == 1) ++past;
  }
  EXPECT_EQ(past, 18);  // every car got past the lane end
}

TEST(SpeedLimit, Free_car_settles_at_the_road_speed_limit) {
  test::World w(test::straight_xodr(20000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  ASSERT_TRUE(w.sim->set_speed_limit(0, 20.0));
  EXPECT_FALSE(w.sim->set_speed_limit(0, std::nan("")));
  EXPECT_FALSE(w.sim->set_speed_limit(5, 20.0));
  const CarId car = w.spawn(0, -1, 100, 30.0);
  for (int i = 0; i < 120 * 90; ++i) w.sim->step(kDt);
  EXPECT_NEAR(w.state(car).speed, 20.0, 0.2);
}

TEST(Ego, Ai_car_stops_behind_the_stopped_player_and_keeps_its_distance) {
  test::World w(test::straight_xodr(3000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId car = w.spawn(0, -1, 100, 25.0);
  for (int i = 0; i < 120 * 60; ++i) {
    ASSERT_TRUE(w.sim->set_ego(road::LanePosition{0, 0, -1, 600.0}, 0.0));
    w.sim->step(kDt);
  }
  const double gap = 600.0 - w.sim->config().ego_length - w.state(car).position.s;
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 4.0);                // ≈ s0 = 2 m
  EXPECT_EQ(w.sim->car_count(), 1u);  // the ego is not an AI car
}

TEST(BadInput, Unknown_lanes_nan_and_overlaps_are_refused_with_a_message) {
  test::World w(test::straight_xodr(1000, 1));
  ASSERT_TRUE(w.sim);
  const Result<CarId> unknown = w.sim->spawn(road::LanePosition{0, 0, -7, 10.0}, VehicleType::car, 10.0);
  EXPECT_FALSE(unknown);
  EXPECT_EQ(unknown.code(), Errc::bad_value);
  EXPECT_NE(unknown.message().find("no driving lane"), std::string::npos) << unknown.message();
  EXPECT_FALSE(w.sim->spawn(road::LanePosition{4, 0, -1, 10.0}, VehicleType::car, 10.0));
  EXPECT_FALSE(w.sim->spawn(road::LanePosition{0, 0, -1, std::nan("")}, VehicleType::car, 10.0));
  EXPECT_FALSE(w.sim->spawn(road::LanePosition{0, 0, -1, 10.0}, VehicleType::car, std::nan("")));
  const CarId a = w.spawn(0, -1, 100, 10.0);
  const Result<CarId> overlap = w.sim->spawn(road::LanePosition{0, 0, -1, 102.0}, VehicleType::car, 10.0);
  EXPECT_FALSE(overlap);
  EXPECT_NE(overlap.message().find("overlaps"), std::string::npos) << overlap.message();
  EXPECT_TRUE(w.sim->despawn(a));
  EXPECT_FALSE(w.sim->despawn(a));  // stale id
  CarState st;
  EXPECT_FALSE(w.sim->state(a, st));
  w.sim->step(std::nan(""));  // ignored
  road::RoadNetwork empty;
  const road::LaneGraph graph(empty);
  const Result<std::unique_ptr<TrafficSim>> none = TrafficSim::create(empty, graph, TrafficConfig{});
  EXPECT_FALSE(none);
  EXPECT_EQ(*none, nullptr);
  EXPECT_NE(none.message().find("no driving lane"), std::string::npos) << none.message();
}

}  // namespace
}  // namespace cw::traffic
