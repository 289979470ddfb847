// IDM (Treiber, Hennecke & Helbing 2000): the equilibrium gap s_e(v) = (s0 + vT)/√(1 − (v/v0)^δ) and a
// follower that settles onto it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clearway/traffic/idm.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

TEST(Idm, Equilibrium_gap_matches_design_example) {
  // DESIGN.md §9: v0 = 120 km/h, T = 1.8 s, s0 = 2 m, δ = 4, v = 25 m/s → s_e = 56.85 m.
  IdmParams p{120.0 / 3.6, 1.8, 2.0, 1.0, 2.0, 4.0};
  EXPECT_NEAR(idm_equilibrium_gap(p, p.v0, 25.0), 56.85, 0.005);
  // At s_e with Δv = 0 the acceleration a·[1 − (v/v0)^δ − (s*/s)²] is zero.
  EXPECT_NEAR(idm_acceleration(p, p.v0, 25.0, idm_equilibrium_gap(p, p.v0, 25.0), 0.0), 0.0, 1e-12);
  EXPECT_NEAR(idm_equilibrium_speed(p, p.v0, 56.85), 25.0, 1e-3);
}

TEST(Idm, Free_road_acceleration_is_a_times_one_minus_speed_ratio_to_the_delta) {
  IdmParams p;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(idm_acceleration(p, 30.0, 0.0, inf, 0.0), p.a);
  EXPECT_NEAR(idm_acceleration(p, 30.0, 15.0, inf, 0.0), p.a * (1.0 - 0.0625), 1e-12);
  EXPECT_LT(idm_acceleration(p, 30.0, 36.0, inf, 0.0), 0.0);  // above v0 it brakes
  EXPECT_DOUBLE_EQ(idm_acceleration(p, 30.0, 20.0, 0.0, 0.0), -kIdmMaxBraking);
}

// The approach term of s* = s0 + max(0, vT + vΔv/(2√(ab))) (Treiber, Hennecke & Helbing 2000, eq. 2), by
// hand with the defaults (T = 1.5 s, s0 = 2 m, a = 1, b = 2 m/s², δ = 4), v0 = 30 m/s, v = 20 m/s, 40 m gap:
//   closing at Δv = 5 m/s: s* = 2 + 30 + 100/(2√2) = 67.355339 m,
//     a = 1 − (2/3)⁴ − (67.355339/40)² = 1 − 0.197531 − 2.835463 = −2.032994 m/s²;
//   opening at Δv = −5 m/s: vT + vΔv/(2√2) = 30 − 35.355 < 0, so s* = s0 = 2 m,
//     a = 1 − 0.197531 − (2/40)² = 0.799969 m/s².
TEST(Idm, Approach_term_matches_the_hand_computed_acceleration) {
  IdmParams p;
  EXPECT_NEAR(idm_acceleration(p, 30.0, 20.0, 40.0, 5.0), -2.032994, 1e-6);
  EXPECT_NEAR(idm_acceleration(p, 30.0, 20.0, 40.0, -5.0), 0.799969, 1e-6);
  // Without the approach term the closing case would read 1 − 0.197531 − (32/40)² = 0.162469.
  EXPECT_LT(idm_acceleration(p, 30.0, 20.0, 40.0, 5.0), idm_acceleration(p, 30.0, 20.0, 40.0, 0.0) - 2.0);
}

TEST(Idm, Validate_refuses_nan_and_non_positive_parameters) {
  IdmParams p;
  EXPECT_TRUE(validate(p));
  p.T = std::nan("");
  const Status nan_t = validate(p);
  EXPECT_FALSE(nan_t);
  EXPECT_EQ(nan_t.code(), Errc::bad_value);
  EXPECT_NE(nan_t.message().find("T"), std::string::npos);
  p = IdmParams{};
  p.b = 0.0;
  EXPECT_FALSE(validate(p));
  TrafficConfig c;
  c.van.idm.a = -1.0;
  road::RoadNetwork net;
  const road::LaneGraph graph(net);
  const Result<std::unique_ptr<TrafficSim>> sim = TrafficSim::create(net, graph, c);
  EXPECT_FALSE(sim);
  EXPECT_EQ(sim.code(), Errc::bad_value);
  EXPECT_NE(sim.message().find("van"), std::string::npos) << sim.message();
}

TEST(Idm, Follower_behind_steady_leader_settles_at_equilibrium_gap) {
  // A leader held at 25 m/s (v0 = 25/0.9 so that it never accelerates past it? No: a truck-like leader at
  // its own v0) and a car follower with v0 = 120 km/h, T = 1.8 s: the gap converges to s_e(25 m/s).
  TrafficConfig c = test::exact_config();
  c.car.idm.T = 1.8;
  c.van.idm.v0 = 25.0;  // the leader's desired speed: it cruises at 25 m/s
  c.default_speed_limit = 200.0 / 3.6;
  test::World w(test::straight_xodr(20000, 1), c);
  ASSERT_TRUE(w.sim);
  const CarId leader = w.spawn(0, -1, 400, 25.0, VehicleType::van);
  const CarId follower = w.spawn(0, -1, 300, 25.0, VehicleType::car);
  for (int i = 0; i < 120 * 200; ++i) w.sim->step(1.0 / 120);  // 200 s
  const CarState l = w.state(leader), f = w.state(follower);
  const double gap = l.position.s - l.length - f.position.s;
  const double se = idm_equilibrium_gap(c.car.idm, c.car.idm.v0, 25.0);  // 56.85 m
  EXPECT_NEAR(se, 56.85, 0.01);
  EXPECT_NEAR(l.speed, 25.0, 0.01);
  EXPECT_NEAR(f.speed, 25.0, 0.25);  // within 1%
  EXPECT_NEAR(gap, se, 0.01 * se);
}

}  // namespace
}  // namespace cw::traffic
