// The traffic system in a World: spawning keeps the scene's density around a moving player on the
// shipped highway, hooks see every spawned and despawned entity, transforms follow the road, the same
// seed gives the same Transform hash, and a released car stays an obstacle until it is reclaimed.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/road/lane_graph.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kDt = 1.0 / 120;

struct Drive {
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  ecs::World world;
  std::unique_ptr<TrafficSystem> traffic;
  int spawned = 0, despawned = 0;
  int refills = 0, refills_near = 0, refills_in_band = 0;  // spawns after the first fill, by distance
  bool filled = false;
  road::LanePosition ego{0, 0, -2, 200.0};
  double ego_speed = 100.0 / 3.6;

  explicit Drive(std::uint64_t seed, const char* file = "highway.xodr", double density = 25.0, int lane = -2,
                 double van_fraction = 0.3, double truck_fraction = 0.0)
      : ego{0, 0, lane, 200.0} {
    std::string path = CW_ROAD_ASSETS;
    path.append("/").append(file);
    if (const Status st = road::load_xodr(path, net); !st) {
      ADD_FAILURE() << st.message();
      return;
    }
    graph = std::make_unique<road::LaneGraph>(net);
    TrafficConfig c;
    c.seed = seed;
    DensityOptions d;
    d.cars_per_km_per_lane = density;
    d.van_fraction = van_fraction;
    d.truck_fraction = truck_fraction;
    d.radius = 2000.0;
    d.seed = seed;
    Result<std::unique_ptr<TrafficSystem>> made = TrafficSystem::create(net, *graph, c, d, world);
    if (!made) {
      ADD_FAILURE() << made.message();
      return;
    }
    traffic = std::move(*made);
    traffic->on_spawn([this](ecs::World& w, ecs::Entity e, VehicleType) {
      EXPECT_TRUE(w.has<scene::Transform>(e));
      ++spawned;
      if (!filled) return;
      const double r = traffic->spawner().options().radius;
      const double dist = glm::length(w.get<scene::Transform>(e).position - traffic->centre());
      ++refills;
      refills_near += dist < traffic->spawner().options().inner_spawn * r - 20.0 ? 1 : 0;
      refills_in_band += dist >= traffic->spawner().options().spawn_band * r - 20.0 ? 1 : 0;
    });
    traffic->on_despawn([this](ecs::World&, ecs::Entity) { ++despawned; });
    (void)add_traffic_system(world, *traffic);
  }
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
      ego = road::walk(net, *graph, ego, ego_speed * kDt).position;
      traffic->set_ego(ego, ego_speed);
      world.run_frame(kDt);
      filled = filled || spawned > 0;  // the first fill is done (the fixed step may not run at once)
    }
  }
};

// Drives for `seconds` and checks every 10 s that the AI cars within the radius are the scene's density
// × the length of driving lanes within it (straight-line 3-D radius: lanes behind hills and bends count)
// within 10%, with no AI–AI collision.
void expect_density_kept(Drive& d, double density, double seconds) {
  ASSERT_TRUE(d.traffic);
  for (int k = 1; k <= static_cast<int>(seconds / 10.0); ++k) {
    d.run(10.0);
    const glm::dvec3 c = d.traffic->centre();
    const double target = density * d.traffic->spawner().lane_length_within(c) / 1000.0;
    const double have = static_cast<double>(d.traffic->spawner().cars_within(d.traffic->sim(), c));
    EXPECT_NEAR(have, target, 0.1 * target) << "after " << k * 10 << " s";
    EXPECT_EQ(d.traffic->sim().count_collisions(), 0u) << "after " << k * 10 << " s";
  }
  EXPECT_GT(d.despawned, 0);  // the oncoming lanes and the cars left behind were recycled
  EXPECT_EQ(static_cast<std::size_t>(d.spawned - d.despawned), d.traffic->sim().car_count());
  EXPECT_EQ(d.world.count<TrafficCar>(), d.traffic->sim().car_count());
  EXPECT_FALSE(d.traffic->sim().has_nan());
  // Refills appear far from the player: never nearer than radius × inner_spawn, mostly in the outer band.
  EXPECT_GT(d.refills, 0);
  EXPECT_EQ(d.refills_near, 0);
  EXPECT_GT(d.refills_in_band, d.refills / 2);
}

// The ahead/behind regions do not hold the density by themselves: at 25 cars/km/lane IDM traffic is
// near capacity, and where it flows out of the radius into empty road it discharges to ~13–16 cars/km/lane.
// Counts and targets are per corridor (lanes joined by links and same-direction neighbours), and refills
// go into the widest safe gaps of the outer band, else beyond radius × inner_spawn, at the speed of the
// traffic around them.
TEST(TrafficSystem, Spawning_keeps_density_within_ten_percent_around_a_moving_player) {
  Drive d(3);
  expect_density_kept(d, 25.0, 120.0);
}

TEST(TrafficSystem, Spawning_keeps_density_within_ten_percent_at_130_kmh) {
  Drive d(4);
  d.ego_speed = 130.0 / 3.6;
  expect_density_kept(d, 25.0, 120.0);
}

// The hills road winds and climbs: the straight-line 3-D radius takes in stretches of lane that are out of
// sight behind crests and bends, and those keep the scene's density (15 cars/km/lane, 2 lanes) too.
TEST(TrafficSystem, Spawning_keeps_density_within_ten_percent_behind_hills) {
  Drive d(5, "hills.xodr", 15.0, -1);
  expect_density_kept(d, 15.0, 120.0);
}

// The game's traffic slider. Raised, the density is reached within 10% (the tolerance of the tests
// above) over the whole radius 40 s later: the spawner fills the band. Lowered, the surplus beyond
// radius × inner_spawn goes at once, so that far ring is within 10% of the new density after 40 s, while
// cars nearer the player are left to drive out (despawning them would pop in view): the count over the
// whole radius then lies between the new target and the old one.
TEST(TrafficSystem, A_density_changed_mid_drive_is_reached_in_both_directions) {
  Drive d(6, "highway.xodr", 10.0);
  ASSERT_TRUE(d.traffic);
  d.run(20.0);
  d.traffic->set_density(20.0);
  d.run(40.0);
  const Spawner& sp = d.traffic->spawner();
  glm::dvec3 c = d.traffic->centre();
  double target = 20.0 * sp.lane_length_within(c) / 1000.0;
  const double before = static_cast<double>(sp.cars_within(d.traffic->sim(), c));
  EXPECT_NEAR(before, target, 0.1 * target) << "40 s after the density was raised to 20";

  d.traffic->set_density(6.0);
  d.run(40.0);
  c = d.traffic->centre();
  // Cars per lane length in the ring between radius × inner_spawn and the radius: the difference of two
  // discs of the spawner's own counts.
  DensityOptions o = sp.options();
  const double inner = o.inner_spawn * o.radius;
  const double ring_length = sp.lane_length_within(c) - sp.lane_length_within_radius(c, inner);
  const double ring_cars = static_cast<double>(sp.cars_within(d.traffic->sim(), c)) -
                           static_cast<double>(sp.cars_within_radius(d.traffic->sim(), c, inner));
  target = 6.0 * ring_length / 1000.0;
  EXPECT_NEAR(ring_cars, target, 0.1 * target) << "the far ring, 40 s after the density was lowered to 6";
  const double all = static_cast<double>(sp.cars_within(d.traffic->sim(), c));
  EXPECT_LT(all, 20.0 * sp.lane_length_within(c) / 1000.0);
  EXPECT_GT(all, 6.0 * sp.lane_length_within(c) / 1000.0 * 0.9);
  EXPECT_EQ(d.traffic->sim().count_collisions(), 0u);
  EXPECT_FALSE(d.traffic->sim().has_nan());
}

// The vehicle mix: with 20% vans and 12% trucks (the highway scene's), the shares of spawned vehicles
// match within 4 percentage points (about 500 spawns in 40 s: binomial standard deviations of 1.5–1.8
// points),
// trucks keep their own length, and the density and the no-collision rule hold as for cars and vans.
TEST(TrafficSystem, Trucks_and_vans_spawn_in_the_scene_mix_and_keep_the_density) {
  Drive d(8, "highway.xodr", 25.0, -2, 0.2, 0.12);
  ASSERT_TRUE(d.traffic);
  int counts[kVehicleTypes] = {};
  d.traffic->on_spawn([&](ecs::World&, ecs::Entity, VehicleType t) { ++counts[static_cast<int>(t)]; });
  d.run(40.0);
  const double total = counts[0] + counts[1] + counts[2];
  ASSERT_GT(total, 400.0);
  EXPECT_NEAR(counts[1] / total, 0.20, 0.04);
  EXPECT_NEAR(counts[2] / total, 0.12, 0.04);
  const glm::dvec3 c = d.traffic->centre();
  const double target = 25.0 * d.traffic->spawner().lane_length_within(c) / 1000.0;
  const double have = static_cast<double>(d.traffic->spawner().cars_within(d.traffic->sim(), c));
  EXPECT_NEAR(have, target, 0.1 * target);
  EXPECT_EQ(d.traffic->sim().count_collisions(), 0u);
  EXPECT_FALSE(d.traffic->sim().has_nan());
  EXPECT_DOUBLE_EQ(d.traffic->sim().config().params(VehicleType::truck).length, 9.5);
  EXPECT_STREQ(to_string(VehicleType::truck), "truck");
}

TEST(TrafficSystem, Transforms_lie_on_the_road_and_hash_the_same_for_the_same_seed) {
  Drive a(9), b(9), c(10);
  ASSERT_TRUE(a.traffic && b.traffic && c.traffic);
  a.run(5.0);
  b.run(5.0);
  c.run(5.0);
  EXPECT_EQ(a.world.state_hash<scene::Transform>(), b.world.state_hash<scene::Transform>());
  EXPECT_NE(a.world.state_hash<scene::Transform>(), c.world.state_hash<scene::Transform>());
  EXPECT_EQ(a.traffic->sim().state_hash(), b.traffic->sim().state_hash());
  // The highway is flat and straight along +x: every car is on its lanes (|engine z| ≤ 3 lanes + median)
  // at the road's elevation.
  int n = 0;
  a.world.view<scene::Transform, TrafficCar>().each([&](scene::Transform& t, TrafficCar&) {
    EXPECT_LT(std::abs(t.position.z), 3 * 3.5 + 2.0);
    EXPECT_NEAR(t.position.y, 0.0, 1e-6);
    ++n;
  });
  EXPECT_GT(n, 100);
}

// With thousands of cars the system writes the poses on several threads: the Transforms are the same
// bits as on one thread, and each is its car's pose from the simulation. A 30 km ring inside the
// spawning radius holds about 2,250 cars at 25 per km and lane.
TEST(TrafficSystem, Transforms_are_the_same_bits_on_one_thread_and_on_several) {
  struct RingDrive {
    road::RoadNetwork net;
    std::unique_ptr<road::LaneGraph> graph;
    ecs::World world;
    std::unique_ptr<TrafficSystem> traffic;
    explicit RingDrive(unsigned threads) {
      const Status st = road::parse_xodr(make_ring_xodr(30000.0, 3), "ring.xodr", net);
      EXPECT_TRUE(st) << st.message();
      graph = std::make_unique<road::LaneGraph>(net);
      DensityOptions d;
      d.radius = 20000.0;
      Result<std::unique_ptr<TrafficSystem>> made =
          TrafficSystem::create(net, *graph, TrafficConfig{}, d, world);
      EXPECT_TRUE(made) << made.message();
      traffic = std::move(*made);
      traffic->pose_threads = threads;
      EXPECT_TRUE(add_traffic_system(world, *traffic));
    }
    void run(double seconds) {
      for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
        traffic->set_ego(road::LanePosition{0, 0, -2, 100.0 + 30.0 * i * kDt}, 30.0);
        world.run_frame(kDt);
      }
    }
  };
  RingDrive one(1), three(3);
  ASSERT_TRUE(one.traffic && three.traffic);
  one.run(3.0);
  three.run(3.0);
  ASSERT_GE(three.traffic->sim().car_count(), 2 * kPosesPerThread) << "enough cars for two threads";
  EXPECT_EQ(one.world.state_hash<scene::Transform>(), three.world.state_hash<scene::Transform>());
  EXPECT_EQ(one.traffic->sim().state_hash(), three.traffic->sim().state_hash());
  std::size_t checked = 0;
  three.world.view<TrafficCar, scene::Transform>().each([&](const TrafficCar& tc, const scene::Transform& t) {
    CarPose p;
    ASSERT_TRUE(three.traffic->sim().pose(tc.id, p));
    EXPECT_EQ(t.position, p.position);
    EXPECT_EQ(t.rotation, p.rotation);
    ++checked;
  });
  EXPECT_EQ(checked, three.traffic->sim().car_count());
}

TEST(TrafficSystem, Released_car_is_an_obstacle_where_physics_puts_it_until_reclaimed) {
  test::World w(test::straight_xodr(3000, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const CarId lead = w.spawn(0, -1, 600, 20.0);
  const CarId follow = w.spawn(0, -1, 500, 20.0);
  ASSERT_TRUE(w.sim->release(lead));
  // Physics says it stopped at s = 700 (it had an accident).
  ASSERT_TRUE(w.sim->set_external(lead, road::LanePosition{0, 0, -1, 700.0}, 0.0));
  for (int i = 0; i < 120 * 60; ++i) w.sim->step(kDt);
  const CarState f = w.state(follow);
  const double gap = 700.0 - 4.6 - f.position.s;
  EXPECT_NEAR(f.speed, 0.0, 0.05);
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 5.0);
  EXPECT_EQ(w.state(lead).position.s, 700.0);  // the AI did not move it
  ASSERT_TRUE(w.sim->reclaim(lead));
  for (int i = 0; i < 120 * 30; ++i) w.sim->step(kDt);
  EXPECT_GT(w.state(lead).position.s, 900.0);
  EXPECT_GT(w.state(follow).position.s, 800.0);
  EXPECT_EQ(w.sim->count_collisions(), 0u);
}

}  // namespace
}  // namespace cw::traffic
