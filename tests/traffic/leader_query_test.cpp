// TrafficSim::nearest_ahead (the lane-index search an outside driver uses to find its leader) against
// a reference that looks at every car: on the shipped highway and town networks, with lane changes,
// junctions, section changes and released cars moved by hand, every probe gives exactly the reference's
// gap and speed.
#include <gtest/gtest.h>

#include <random>

#include "clearway/road/lane_graph.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kDt = 1.0 / 120;

// The reference: every car's state, the same rule as nearest_ahead's header states.
bool reference_ahead(const TrafficSim& sim, const road::LanePosition& at, double half, double& gap,
                     double& speed, bool& by_leaving) {
  std::vector<CarId> ids;
  sim.cars(ids);
  bool found = false;
  for (const CarId id : ids) {
    CarState c;
    if (!sim.state(id, c) || c.position.road != at.road ||
        (c.position.lane != at.lane && c.changing_from != at.lane))
      continue;
    const double ahead = at.lane < 0 ? c.position.s - at.s : at.s - c.position.s;
    const double g = ahead - c.length - half;
    if (ahead > half && g < gap) {
      gap = g;
      speed = c.speed;
      found = true;
      by_leaving = c.position.lane != at.lane;
    }
  }
  return found;
}

// `lane_changes`: the network has lanes side by side (the town has one lane each way).
void check_against_reference(const char* file, std::uint32_t seed, bool lane_changes) {
  road::RoadNetwork net;
  const Status loaded = road::load_xodr(std::string(CW_ROAD_ASSETS) + "/" + file, net);
  ASSERT_TRUE(loaded) << loaded.message();
  const road::LaneGraph graph(net);
  TrafficConfig config;
  config.seed = seed;
  DensityOptions density;
  density.cars_per_km_per_lane = 30.0;
  density.van_fraction = 0.3;
  density.radius = 1500.0;
  density.seed = seed;
  ecs::World world;
  Result<std::unique_ptr<TrafficSystem>> made = TrafficSystem::create(net, graph, config, density, world);
  ASSERT_TRUE(made) << made.message();
  std::unique_ptr<TrafficSystem> traffic = std::move(*made);
  ASSERT_TRUE(add_traffic_system(world, *traffic));
  std::mt19937 rng(seed);
  // The player drives the first driving lane found, so the spawner keeps traffic around it.
  road::LanePosition ego{-1, 0, 0, 0};
  for (int r = 0; r < static_cast<int>(net.roads.size()) && ego.road < 0; ++r)
    for (const road::Lane& l : net.roads[static_cast<std::size_t>(r)].sections[0].right)
      if (l.type == road::LaneType::driving && net.roads[static_cast<std::size_t>(r)].junction < 0) {
        ego = {r, 0, l.id, 50.0};
        break;
      }
  ASSERT_GE(ego.road, 0);
  std::size_t probes = 0, found = 0, by_leaving = 0, released = 0;
  std::vector<CarId> ids;
  for (int step = 0; step < 120 * 40; ++step) {
    ego = road::walk(net, graph, ego, 25.0 * kDt).position;
    ASSERT_TRUE(traffic->sim().set_ego(ego, 25.0));
    world.run_frame(kDt);
    // Now and then a car is handed out and moved by hand (as physics would), or handed back: its old lane
    // list keeps a stale entry until the next step.
    traffic->sim().cars(ids);
    if (step % 97 == 0 && !ids.empty()) {
      const CarId id = ids[rng() % ids.size()];
      CarState st;
      ASSERT_TRUE(traffic->sim().state(id, st));
      if (!st.external) {
        ASSERT_TRUE(traffic->sim().release(id));
        road::LanePosition moved = st.position;
        moved.s += 3.0;
        (void)traffic->sim().set_external(id, moved, 0.5 * st.speed);  // false off the lane's end: allowed
        ++released;
      } else {
        (void)traffic->sim().reclaim(id);  // refused while it overlaps: allowed
      }
    }
    if (step % 7 != 0) continue;
    // Probes: behind every car in its own lane, and at random places on every road's lanes.
    std::vector<road::LanePosition> at;
    for (const CarId id : ids) {
      CarState st;
      if (traffic->sim().state(id, st) && st.position.road >= 0) {
        road::LanePosition p = st.position;
        p.s += p.lane < 0 ? -6.0 : 6.0;
        at.push_back(p);
        if (st.changing_from != 0) at.push_back({p.road, p.section, st.changing_from, p.s});
      }
    }
    for (int k = 0; k < 20; ++k) {
      const int r = static_cast<int>(rng() % net.roads.size());
      const road::Road& road = net.roads[static_cast<std::size_t>(r)];
      const std::vector<road::Lane>& side = rng() % 2 ? road.sections[0].right : road.sections[0].left;
      if (side.empty()) continue;
      at.push_back({r, 0, side[rng() % side.size()].id,
                    std::uniform_real_distribution<double>(0.0, road.length)(rng)});
    }
    for (const road::LanePosition& p : at) {
      const double half = 2.3;
      double gap = 1e9, speed = -1.0, ref_gap = 1e9, ref_speed = -1.0;
      bool leaving = false;
      const bool ref = reference_ahead(traffic->sim(), p, half, ref_gap, ref_speed, leaving);
      const bool got = traffic->sim().nearest_ahead(p, half, gap, speed);
      ASSERT_EQ(got, ref) << file << " step " << step << " road " << p.road << " lane " << p.lane << " s "
                          << p.s;
      ASSERT_EQ(gap, ref_gap) << file << " step " << step;  // exact: the same doubles, the same formula
      ASSERT_EQ(speed, ref_speed) << file << " step " << step;
      ++probes;
      found += ref ? 1 : 0;
      by_leaving += ref && leaving ? 1 : 0;
    }
  }
  // The drive exercised what the index has to get right.
  EXPECT_GT(probes, 10000u) << file;
  EXPECT_GT(found, probes / 4) << file;
  EXPECT_GT(released, 10u) << file;
  if (!lane_changes) return;
  EXPECT_GT(by_leaving, 0u) << file << ": no leader was a car leaving the lane in a lane change";
  EXPECT_GT(traffic->sim().lane_changes(), 20u) << file;
}

TEST(NearestAhead, Matches_a_search_over_every_car_on_the_highway) {
  check_against_reference("highway.xodr", 7, true);
}

TEST(NearestAhead, Matches_a_search_over_every_car_in_town_through_junctions) {
  check_against_reference("town.xodr", 11, false);
}

TEST(NearestAhead, Unknown_road_finds_nothing_and_leaves_the_outputs) {
  test::World w(test::straight_xodr(1000.0, 2));
  ASSERT_TRUE(w.sim);
  const CarId id = w.spawn(0, -1, 300.0, 20.0);
  double gap = 1e9, speed = 5.0;
  EXPECT_FALSE(w.sim->nearest_ahead({7, 0, -1, 100.0}, 2.0, gap, speed));
  EXPECT_FALSE(w.sim->nearest_ahead({-1, 0, -1, 100.0}, 2.0, gap, speed));
  EXPECT_EQ(gap, 1e9);
  EXPECT_EQ(speed, 5.0);
  // On its own lane 100 m behind its front bumper: the gap is 300 − 100 − its length − 2 m.
  const CarState st = w.state(id);
  EXPECT_TRUE(w.sim->nearest_ahead({0, 0, -1, 100.0}, 2.0, gap, speed));
  EXPECT_DOUBLE_EQ(gap, 300.0 - 100.0 - st.length - 2.0);
  EXPECT_EQ(speed, 20.0);
  // The other lane has nobody.
  gap = 1e9;
  EXPECT_FALSE(w.sim->nearest_ahead({0, 0, -2, 100.0}, 2.0, gap, speed));
}

}  // namespace
}  // namespace cw::traffic
