// The traffic's per-car state in ECS component arrays (car_state.hpp): every car's lane position, speed,
// lane change, vehicle and route are components of its own entity, grouped; the simulation reads and writes
// them there, keeps each slot on its entity's row through spawns and despawns, and leaves the World's
// other entities alone.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/traffic/car_state.hpp"
#include "clearway/road/xodr.hpp"
#include "traffic/churn.hpp"
#include "traffic/traffic_fixture.hpp"

namespace cw::traffic {
namespace {

struct Junk {
  int value = 0;
};

// A 3-lane, 4 km straight road with its graph, and a simulation whose cars live in `world`.
struct Road {
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  Road() {
    const Status st = road::parse_xodr(test::straight_xodr(4000.0, 3), "test.xodr", net);
    EXPECT_TRUE(st) << st.message();
    graph = std::make_unique<road::LaneGraph>(net);
  }
  std::unique_ptr<TrafficSim> sim(ecs::World* world,
                                  const TrafficConfig& config = test::exact_config()) const {
    Result<std::unique_ptr<TrafficSim>> s =
        world ? TrafficSim::create(net, *graph, config, *world) : TrafficSim::create(net, *graph, config);
    EXPECT_TRUE(s) << s.message();
    return std::move(*s);
  }
};

// Every live car's components hold what state() reports, and its Route names its slot.
void expect_components_match(const TrafficSim& sim) {
  std::vector<CarId> ids;
  sim.cars(ids);
  ecs::World& w = sim.world();
  for (const CarId id : ids) {
    const ecs::Entity e = sim.entity(id);
    ASSERT_TRUE(w.alive(e));
    CarState st;
    ASSERT_TRUE(sim.state(id, st));
    const LanePlace& at = w.get<LanePlace>(e);
    EXPECT_EQ(w.get<Route>(e).slot, id.index);
    EXPECT_EQ(w.get<Driver>(e).type, static_cast<std::uint8_t>(st.type));
    EXPECT_EQ(w.get<Driver>(e).length, st.length);
    EXPECT_EQ(w.get<LaneSpeed>(e).v, st.speed);
    EXPECT_EQ(w.get<LaneSpeed>(e).acc, st.acceleration);
    EXPECT_EQ(w.get<LaneChange>(e).lat, st.lateral);
    ASSERT_GE(at.lane, 0);
    const double u = w.get<LaneOffset>(e).u;
    EXPECT_EQ(sim.position_of(at.lane, u).s, st.position.s);
    EXPECT_EQ(sim.position_of(at.lane, u).lane, st.position.lane);
  }
}

TEST(CarState, every_car_is_an_entity_whose_grouped_components_are_its_state) {
  Road road;
  ecs::World world;
  for (int i = 0; i < 5; ++i) world.add<Junk>(world.create(), Junk{i});  // the World's other entities
  auto sim = road.sim(&world, TrafficConfig{});  // drivers' desired speeds vary: some change lanes
  ASSERT_TRUE(sim);
  int spawned = 0;
  for (int k = 0; k < 60; ++k)
    for (int lane = -1; lane >= -3; --lane)
      spawned += sim->spawn({0, 0, lane, 100.0 + 60.0 * k},
                            (k - lane) % 3 ? VehicleType::car : VehicleType::truck, 20.0)
                     ->valid();
  ASSERT_EQ(spawned, 180);
  for (int i = 0; i < 120 * 20; ++i) sim->step(1.0 / 120.0);
  EXPECT_GT(sim->lane_changes(), 0u);  // lateral state is exercised, not only zeros
  EXPECT_EQ(world.count<Driver>(), sim->car_count());
  EXPECT_TRUE((world.view<LanePlace, LaneOffset, LaneSpeed, LaneChange, Driver, Route>().grouped()));
  expect_components_match(*sim);
  EXPECT_EQ(world.count<Junk>(), 5u);
}

TEST(CarState, the_simulation_reads_the_components_themselves) {
  // Positive control that there is no second copy: a car whose LaneSpeed is set to 0 in the World is
  // a standing car to the simulation (state() says so, and it moves no further in one step than IDM's
  // acceleration from rest allows).
  Road road;
  ecs::World world;
  auto sim = road.sim(&world);
  const Result<CarId> spawned = sim->spawn({0, 0, -1, 500.0}, VehicleType::car, 30.0);
  ASSERT_TRUE(spawned) << spawned.message();
  const CarId id = *spawned;
  world.get<LaneSpeed>(sim->entity(id)).v = 0.0;
  CarState st;
  ASSERT_TRUE(sim->state(id, st));
  EXPECT_EQ(st.speed, 0.0);
  const double s0 = st.position.s;
  sim->step(0.1);
  ASSERT_TRUE(sim->state(id, st));
  const double a_max = sim->config().car.idm.a;
  EXPECT_LE(st.position.s - s0, 0.5 * a_max * 0.1 * 0.1 + 1e-12);  // from rest: x = a t² / 2 at most
}

TEST(CarState, slots_keep_their_rows_through_random_spawns_and_despawns) {
  // Reference: the same calls on a simulation with a World of its own. The World's layout (other
  // entities, created and destroyed in between; rows that move when a car's entity goes) must not
  // change a single bit of the traffic.
  Road road;
  ecs::World world;
  auto sim = road.sim(&world);
  auto ref = road.sim(nullptr);
  ASSERT_TRUE(sim && ref);
  std::mt19937_64 rng(7);
  std::vector<ecs::Entity> junk;
  std::vector<CarId> ids, ref_ids;
  for (int round = 0; round < 300; ++round) {
    const int spawns = static_cast<int>(rng() % 6);
    for (int k = 0; k < spawns; ++k) {
      const road::LanePosition at{0, 0, -1 - static_cast<int>(rng() % 3),
                                  50.0 + static_cast<double>(rng() % 3800)};
      const double speed = static_cast<double>(rng() % 30);
      const CarId a = *sim->spawn(at, VehicleType::car, speed);
      const CarId b = *ref->spawn(at, VehicleType::car, speed);
      ASSERT_EQ(a, b);
      if (a.valid()) {
        ids.push_back(a);
        ref_ids.push_back(b);
      }
      if (rng() % 2) junk.push_back(world.create());
    }
    const int despawns = static_cast<int>(rng() % 4);
    for (int k = 0; k < despawns && !ids.empty(); ++k) {
      const std::size_t i = rng() % ids.size();
      const ecs::Entity e = sim->entity(ids[i]);
      ASSERT_TRUE(sim->despawn(ids[i]));
      ASSERT_TRUE(ref->despawn(ref_ids[i]));
      EXPECT_FALSE(world.alive(e));
      ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(i));
      ref_ids.erase(ref_ids.begin() + static_cast<std::ptrdiff_t>(i));
      if (!junk.empty() && rng() % 2) {
        EXPECT_TRUE(world.destroy(junk.back()));
        junk.pop_back();
      }
    }
    const int steps = static_cast<int>(rng() % 5);
    for (int k = 0; k < steps; ++k) {
      sim->step(1.0 / 120.0);
      ref->step(1.0 / 120.0);
    }
    ASSERT_EQ(sim->state_hash(), ref->state_hash()) << "round " << round;
    ASSERT_EQ(world.count<Driver>(), sim->car_count());
  }
  EXPECT_GT(ids.size(), 50u);
  expect_components_match(*sim);
  // The reference is sensitive: one more car in one of them changes the hash.
  const Result<CarId> one_more = ref->spawn({0, 0, -2, 3990.0}, VehicleType::car, 0.0);
  ASSERT_TRUE(one_more) << one_more.message();
  EXPECT_NE(sim->state_hash(), ref->state_hash());
}

// The churn's hashes on the shipped town and highway with seeds 1 to 3, as the simulation gave them
// before its cars' state moved into the World (commit 8842bc4, where each car's state was the
// simulation's own arrays, indexed by slot): the same churn program (churn.hpp) built against that
// commit's cw_traffic. Spawns that read despawned cars' last values through stale list entries are the
// delicate part; tidying the lists before each spawn instead changes all six.
TEST(CarState, a_churn_of_spawns_and_despawns_hashes_as_before_the_move_into_the_world) {
  struct Case {
    const char* road;
    std::uint64_t seed, hash;
  };
  const Case cases[] = {
      {"town.xodr", 1, 0x194909dfb113bc29ull},    {"town.xodr", 2, 0x7c4bcdcd1b35e927ull},
      {"town.xodr", 3, 0xbf8a9fe927c86276ull},    {"highway.xodr", 1, 0x6df3d11620b72475ull},
      {"highway.xodr", 2, 0xd42255b2a37b9504ull}, {"highway.xodr", 3, 0xfc2df7730d754035ull},
  };
  for (const Case& k : cases) {
    road::RoadNetwork net;
    const Status loaded = road::load_xodr(std::string(CW_ROAD_ASSETS) + "/" + k.road, net);
    ASSERT_TRUE(loaded) << loaded.message();
    const road::LaneGraph graph(net);
    // In a World of its own, and in one with other entities made and destroyed beforehand.
    const Result<std::unique_ptr<TrafficSim>> own = TrafficSim::create(net, graph, TrafficConfig{});
    ASSERT_TRUE(own) << own.message();
    EXPECT_EQ(test::churn_hash(**own, k.seed, 400), k.hash) << k.road << " seed " << k.seed;
    ecs::World world;
    for (int i = 0; i < 7; ++i) world.add<Junk>(world.create(), Junk{i});
    ASSERT_TRUE(world.destroy(world.create()));
    const Result<std::unique_ptr<TrafficSim>> shared = TrafficSim::create(net, graph, TrafficConfig{}, world);
    ASSERT_TRUE(shared) << shared.message();
    EXPECT_EQ(test::churn_hash(**shared, k.seed, 400), k.hash)
        << k.road << " seed " << k.seed << ", shared World";
    EXPECT_GT((*shared)->car_count(), 20u);
  }
}

TEST(CarState, a_despawned_cars_entity_is_shown_to_the_hook_then_destroyed) {
  Road road;
  ecs::World world;
  auto sim = road.sim(&world);
  const Result<CarId> spawned = sim->spawn({0, 0, -2, 300.0}, VehicleType::van, 20.0);
  ASSERT_TRUE(spawned) << spawned.message();
  const CarId id = *spawned;
  const ecs::Entity e = sim->entity(id);
  int calls = 0;
  sim->on_destroy([&](ecs::Entity gone) {
    ++calls;
    EXPECT_EQ(gone, e);
    EXPECT_TRUE(world.has<Driver>(gone));  // still whole when the hook runs
  });
  EXPECT_TRUE(sim->despawn(id));
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(world.alive(e));
  EXPECT_TRUE(sim->entity(id).is_null());
}

TEST(CarState, a_refused_spawn_leaves_the_world_untouched) {
  Road road;
  ecs::World world;
  auto sim = road.sim(&world);
  const Result<CarId> first = sim->spawn({0, 0, -1, 300.0}, VehicleType::car, 20.0);
  ASSERT_TRUE(first) << first.message();
  const std::uint32_t alive = world.alive_count();
  const Result<CarId> overlapping = sim->spawn({0, 0, -1, 301.0}, VehicleType::car, 20.0);
  EXPECT_FALSE(overlapping);
  EXPECT_FALSE(overlapping->valid());
  EXPECT_NE(overlapping.message().find("overlaps"), std::string::npos) << overlapping.message();
  EXPECT_EQ(world.alive_count(), alive);
  // The next entity is the one the World would have given anyway: no id was spent.
  const ecs::Entity probe = world.create();
  EXPECT_EQ(probe.generation(), 0u);
}

TEST(CarState, one_simulation_per_world) {
  Road road;
  ecs::World world;
  auto first = road.sim(&world);
  const Result<CarId> car = first->spawn({0, 0, -1, 300.0}, VehicleType::car, 20.0);
  ASSERT_TRUE(car) << car.message();
  const Result<std::unique_ptr<TrafficSim>> second =
      TrafficSim::create(road.net, *road.graph, TrafficConfig{}, world);
  EXPECT_FALSE(second);
  EXPECT_EQ(*second, nullptr);
  EXPECT_EQ(second.code(), Errc::bad_value);
  EXPECT_NE(second.message().find("one per World"), std::string::npos) << second.message();
}

TEST(CarState, the_egos_state_rides_on_the_entity_given_for_it) {
  Road road;
  ecs::World world;
  auto sim = road.sim(&world);
  const ecs::Entity player = world.create();
  world.add<Junk>(player, Junk{42});
  ASSERT_TRUE(sim->set_ego_entity(player));
  ASSERT_TRUE(sim->set_ego({0, 0, -2, 700.0}, 30.0));
  ASSERT_TRUE(world.has<LanePlace>(player));
  EXPECT_EQ(world.get<LaneOffset>(player).u, 700.0);
  EXPECT_EQ(world.get<LaneSpeed>(player).v, 30.0);
  EXPECT_EQ(world.get<Junk>(player).value, 42);
  EXPECT_EQ(sim->car_count(), 0u);                    // the ego is no AI car
  EXPECT_FALSE(sim->set_ego_entity(world.create()));  // too late: the ego has its entity
  EXPECT_TRUE(sim->set_ego_entity(player));           // naming the same one again is no change
  // AI cars behind it see it: a car spawned 20 m behind at speed brakes.
  const Result<CarId> spawned = sim->spawn({0, 0, -2, 680.0}, VehicleType::car, 30.0);
  ASSERT_TRUE(spawned) << spawned.message();
  const CarId id = *spawned;
  ASSERT_TRUE(sim->set_ego({0, 0, -2, 700.0}, 0.0));
  sim->step(1.0 / 120.0);
  CarState st;
  ASSERT_TRUE(sim->state(id, st));
  EXPECT_LT(st.acceleration, -1.0);
}

}  // namespace
}  // namespace cw::traffic
