// TrafficSim::step on several threads: the IDM accelerations and the integration are split over the
// workers once there are kStepCarsPerThread cars per thread, the MOBIL decisions once there are
// kDecisionsPerThread per thread, and the result must be the same bits as on one thread. The one-thread step
// is itself held to the implementation from before its state moved into the ECS (car_state_test.cpp, the
// churn's hashes), so this is the chain back to that reference.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <memory>
#include <vector>

#include "churn.hpp"
#include "clearway/platform/workers.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/traffic/ring.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kRing = 60000.0;  // m: two roads of 30 km, 3 lanes each

// About 10,000 cars at 18 m on a 3-lane ring, every fourth a slow van, so that cars pull out to pass
// (two-list cars and finished lane changes) and pass from one road of the ring onto the other.
std::unique_ptr<test::World> crowded_ring() {
  TrafficConfig config;
  config.seed = 3;
  config.van.idm.v0 = 18.0;
  auto w = std::make_unique<test::World>(make_ring_xodr(kRing, 3), config);
  if (!w->sim) return w;
  int k = 0;
  for (int lane = 1; lane <= 3; ++lane)
    for (double s = 4.0 + 6.0 * lane; s < 0.5 * kRing - 10.0; s += 18.0, ++k)
      for (int road = 0; road < 2; ++road)
        w->spawn(road, -lane, s, 20.0, (k + road) % 4 == 0 ? VehicleType::van : VehicleType::car);
  return w;
}

struct Churned {
  std::unique_ptr<test::World> w;
  std::uint64_t hash = 0;
};

Churned churned(platform::Workers* workers) {
  Churned r{crowded_ring()};
  if (r.w->sim) r.hash = test::churn_hash(*r.w->sim, 11, 500, workers);
  return r;
}

TEST(StepThreads, a_churned_ring_of_10000_cars_steps_to_the_same_bits_on_1_2_3_and_5_threads) {
  const Churned one = churned(nullptr);
  ASSERT_TRUE(one.w->sim);
  const TrafficSim& ref = *one.w->sim;
  ASSERT_GE(ref.car_count(), 4 * kStepCarsPerThread) << "cars for up to four threads";
  EXPECT_GT(ref.lane_changes(), 100u) << "lane changes: cars in two lists, changes that end";
  std::vector<CarId> ids;
  ref.cars(ids);
  std::size_t changing = 0, on_second_road = 0;
  for (const CarId id : ids) {
    CarState st;
    ASSERT_TRUE(ref.state(id, st));
    changing += st.changing_from != 0 ? 1 : 0;
    on_second_road += st.position.road == 1 ? 1 : 0;
  }
  EXPECT_GT(changing, 10u);
  EXPECT_GT(on_second_road, 1000u);

  for (const unsigned threads : {2u, 3u, 5u}) {
    platform::Workers workers(threads);
    ASSERT_GT(workers.threads_for(ref.car_count(), kStepCarsPerThread), 1u) << "the step is shared out";
    const Churned split = churned(&workers);
    ASSERT_TRUE(split.w->sim);
    EXPECT_EQ(split.hash, one.hash) << threads << " threads";
    // Every car's whole state, the accelerations (which the hash leaves out) included.
    std::vector<CarId> split_ids;
    split.w->sim->cars(split_ids);
    ASSERT_EQ(split_ids.size(), ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      CarState a, b;
      ASSERT_EQ(split_ids[i].index, ids[i].index);
      ASSERT_TRUE(ref.state(ids[i], a) && split.w->sim->state(split_ids[i], b));
      ASSERT_EQ(std::memcmp(&a.acceleration, &b.acceleration, sizeof(double)), 0)
          << threads << " threads, car " << i;
      ASSERT_EQ(a.position.s, b.position.s) << threads << " threads, car " << i;
      ASSERT_EQ(a.lateral, b.lateral) << threads << " threads, car " << i;
    }
    EXPECT_EQ(split.w->sim->lane_changes(), ref.lane_changes());
  }
}

// Every car decides every step (mobil_interval = dt) on the shipped highway with slow vans, so that lane
// changes are taken beside one another in the same step, near lane ends and merges: decisions that read a
// list another change inserted into near the car, an acceleration another lowered, or lists past their
// own lane's are made again, and the rest stand. Positive controls, tried by hand: standing every
// decision whose searches went past their lists, or where the target's index is not taken again after an
// insertion, or ignoring both nearby insertions and lowered accelerations, breaks the hashes.
TEST(StepThreads, mobil_decisions_of_every_car_every_step_are_the_same_bits_on_several_threads) {
  road::RoadNetwork net;
  const Status loaded = road::load_xodr(std::string(CW_ROAD_ASSETS) + "/highway.xodr", net);
  ASSERT_TRUE(loaded) << loaded.message();
  const road::LaneGraph graph(net);
  TrafficConfig config;
  config.mobil_interval = 1.0 / 120.0;
  config.van.idm.v0 = 12.0;
  auto churn = [&](platform::Workers* workers, std::uint64_t& hash) {
    Result<std::unique_ptr<TrafficSim>> sim = TrafficSim::create(net, graph, config);
    EXPECT_TRUE(sim) << sim.message();
    if (sim) hash = test::churn_hash(**sim, 5, 800, workers);
    return std::move(*sim);
  };
  std::uint64_t one_hash = 0;
  const auto one = churn(nullptr, one_hash);
  ASSERT_TRUE(one);
  ASSERT_GE(one->car_count(), 3 * kDecisionsPerThread) << "decisions for three threads";
  EXPECT_GT(one->lane_changes(), 1000u);
  for (const unsigned threads : {2u, 3u}) {
    platform::Workers workers(threads);
    std::uint64_t hash = 0;
    const auto split = churn(&workers, hash);
    ASSERT_TRUE(split);
    EXPECT_EQ(hash, one_hash) << threads << " threads";
    EXPECT_EQ(split->lane_changes(), one->lane_changes()) << threads << " threads";
  }
}

}  // namespace
}  // namespace cw::traffic
