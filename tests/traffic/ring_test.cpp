// Ring roads: a single-lane platoon converges to the IDM equilibrium; a mixed multi-lane ring runs with
// MOBIL lane changes and never collides or produces NaN; the same seed gives the same state hash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "clearway/traffic/idm.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

constexpr double kDt = 1.0 / 120;

// n cars evenly spread over every lane of a ring of `length` m, with a speed perturbation.
std::vector<CarId> fill_ring(test::World& w, double length, int lanes, int per_lane, double speed,
                             double van_fraction, std::uint64_t seed) {
  std::vector<CarId> ids;
  std::uint64_t x = seed;
  auto rnd = [&x] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  for (int l = 1; l <= lanes; ++l) {
    for (int i = 0; i < per_lane; ++i) {
      const double at = (i + 0.5) * length / per_lane + 0.5 * l;  // along the whole ring
      const int road = at < 0.5 * length ? 0 : 1;
      const double s = road == 0 ? at : at - 0.5 * length;
      const VehicleType t = rnd() < van_fraction ? VehicleType::van : VehicleType::car;
      ids.push_back(w.spawn(road, -l, s, speed * (0.9 + 0.2 * rnd()), t));
    }
  }
  return ids;
}

TEST(Ring, Platoon_converges_to_idm_equilibrium_speed_and_gap) {
  // 40 identical cars on a 2 km single-lane ring: each gap L/N − length settles where
  // s_e(v) = (s0 + vT)/√(1 − (v/v0)^δ) equals it, every car at the equilibrium speed.
  const double length = 2000.0;
  const int n = 40;
  test::World w(make_ring_xodr(length, 1), test::exact_config());
  ASSERT_TRUE(w.sim);
  const std::vector<CarId> ids = fill_ring(w, length, 1, n, 20.0, 0.0, 3);
  const IdmParams& p = w.sim->config().car.idm;
  const double gap_e = length / n - w.sim->config().car.length;
  const double v_e = idm_equilibrium_speed(p, p.v0, gap_e);
  for (int i = 0; i < 120 * 600; ++i) w.sim->step(kDt);  // 10 minutes
  double vmin = 1e9, vmax = 0;
  for (const CarId id : ids) {
    const CarState st = w.state(id);
    vmin = std::min(vmin, st.speed);
    vmax = std::max(vmax, st.speed);
  }
  EXPECT_NEAR(vmin, v_e, 0.01 * v_e);
  EXPECT_NEAR(vmax, v_e, 0.01 * v_e);
  // Gaps from the positions along the ring (road 1 is the first half, road 2 the second).
  std::vector<double> at;
  for (const CarId id : ids) {
    const CarState st = w.state(id);
    at.push_back(st.position.s + (st.position.road == 1 ? 0.5 * length : 0.0));
  }
  std::sort(at.begin(), at.end());
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double next = i + 1 < at.size() ? at[i + 1] : at[0] + length;
    const double gap = next - at[i] - w.sim->config().car.length;
    EXPECT_NEAR(gap, gap_e, 0.01 * gap_e) << "car " << i;
  }
}

struct RunStats {
  std::size_t collisions = 0;
  bool nan = false;
  double mean_speed = 0;
  std::uint64_t changes = 0;
};

RunStats run_ring(std::uint64_t seed, double seconds, int lanes, int per_lane, std::uint64_t* hash) {
  TrafficConfig c;
  c.seed = seed;
  const double length = 3000.0;
  test::World w(make_ring_xodr(length, lanes), c);
  RunStats r;
  if (!w.sim) return r;
  fill_ring(w, length, lanes, per_lane, 22.0, 0.3, seed);
  const int steps = static_cast<int>(seconds / kDt);
  for (int i = 0; i < steps; ++i) {
    w.sim->step(kDt);
    if (i % 12 == 0) {
      r.collisions += w.sim->count_collisions();
      r.nan = r.nan || w.sim->has_nan();
    }
  }
  std::vector<CarId> ids;
  w.sim->cars(ids);
  for (const CarId id : ids) r.mean_speed += w.state(id).speed / static_cast<double>(ids.size());
  r.changes = w.sim->lane_changes();
  if (hash) *hash = w.sim->state_hash();
  return r;
}

TEST(Ring, Long_run_three_lanes_mixed_traffic_has_no_collision_and_no_nan) {
  // Reduced scale of the one-hour, 2,000-car run (the benchmark runs that): 120 cars, 10 minutes.
  // Collision: a bumper gap < 0 between two AI cars in one lane list, lane-changing cars in both lanes.
  const RunStats r = run_ring(11, 600.0, 3, 40, nullptr);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_FALSE(r.nan);
  EXPECT_GT(r.changes, 20u);  // MOBIL is at work: mixed desired speeds and vans make cars overtake
  EXPECT_GT(r.mean_speed, 10.0);
}

TEST(Ring, Same_seed_gives_same_state_hash_and_another_seed_a_different_one) {
  std::uint64_t a = 0, b = 0, c = 0;
  run_ring(5, 30.0, 3, 40, &a);
  run_ring(5, 30.0, 3, 40, &b);
  run_ring(6, 30.0, 3, 40, &c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace cw::traffic
