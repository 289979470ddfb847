// The benchmark's manoeuvres (physics/manoeuvres.hpp) run briefly: the RK4 reference converges, the
// lane-change driver keeps the car inside the ISO 3888-1 cone lanes, and the default setting stays close
// to the reference on both manoeuvres.
#include <gtest/gtest.h>

#include "clearway/physics/manoeuvres.hpp"

namespace cw::physics {
namespace {

PhysicsSettings rk4() {
  PhysicsSettings s;
  s.integrator = Integrator::rk4;
  return s;
}

TEST(Manoeuvres, IsoLaneGeometry) {
  const std::vector<ConeLane> lanes = iso3888_lanes(1.8);
  ASSERT_EQ(lanes.size(), 3u);
  EXPECT_DOUBLE_EQ(lanes[0].z1 - lanes[0].z0, 15.0);
  EXPECT_DOUBLE_EQ(lanes[1].z0 - lanes[0].z1, 30.0);
  EXPECT_DOUBLE_EQ(lanes[1].z1 - lanes[1].z0, 25.0);
  EXPECT_DOUBLE_EQ(lanes[2].z0 - lanes[1].z1, 25.0);
  EXPECT_DOUBLE_EQ(lanes[2].z1 - lanes[2].z0, 15.0);
  EXPECT_NEAR(lanes[0].width, 2.23, 1e-12);
  EXPECT_NEAR(lanes[1].width, 2.41, 1e-12);
  EXPECT_NEAR(lanes[2].width, 2.59, 1e-12);
  EXPECT_DOUBLE_EQ(iso3888_centreline(lanes[1].z0 + 1), kIsoLaneOffset);
  EXPECT_DOUBLE_EQ(iso3888_centreline(lanes[2].z0 + 1), 0.0);
}

// The double lane change at 80 km/h: the closed-loop driver (RK4 at 1/4000 s) passes every cone lane with
// each body corner inside, the replay at 1/4000 s and at 1/1000 s agree within 1 cm, and the default
// (Euler, 1/120 s, 4 sub-steps) within 15 cm of RK4 at 1/4000 s.
TEST(Manoeuvres, DoubleLaneChange) {
  const auto model = manoeuvre_car_model();
  ASSERT_TRUE(model);
  const Manoeuvre m = Manoeuvre::double_lane_change;
  const ControlTrack track = drive_manoeuvre(m, model, rk4(), 1.0 / 4000);
  const ManoeuvreRun fine = replay_manoeuvre(m, model, track, rk4(), 1.0 / 4000);
  const ManoeuvreRun coarse = replay_manoeuvre(m, model, track, rk4(), 1.0 / 1000);
  const ManoeuvreRun game = replay_manoeuvre(m, model, track, PhysicsSettings{}, 1.0 / 120);
  ASSERT_TRUE(fine.finite);
  EXPECT_EQ(fine.positions.size(), 75u);
  EXPECT_GT(fine.cone_clearance, 0.0) << "a body corner left the ISO 3888-1 lanes";
  EXPECT_GT(coarse.cone_clearance, 0.0);
  EXPECT_NEAR(fine.final_speed, 80 / 3.6, 1.0);
  EXPECT_GT(fine.positions.back().z, kIsoEntryZ + 140);  // through the whole course
  const TrajectoryError e = trajectory_error(coarse, fine);
  EXPECT_FALSE(e.diverged);
  EXPECT_LT(e.max_position, 0.01);
  const TrajectoryError g = trajectory_error(game, fine);
  EXPECT_FALSE(g.diverged);
  EXPECT_LT(g.max_position, 0.15);  // measured 0.095 m: near the grip limit, the lane change is sensitive
  EXPECT_LT(g.final_speed, 0.05);
}

// Braking in a turn: RK4 at 1/1000 s within 1 cm of 1/4000 s although the wheels lock; the car slows.
TEST(Manoeuvres, BrakingInTurn) {
  const auto model = manoeuvre_car_model();
  const Manoeuvre m = Manoeuvre::braking_in_turn;
  const ControlTrack track = drive_manoeuvre(m, model, rk4(), 1.0 / 4000);
  const ManoeuvreRun fine = replay_manoeuvre(m, model, track, rk4(), 1.0 / 4000);
  const ManoeuvreRun coarse = replay_manoeuvre(m, model, track, rk4(), 1.0 / 1000);
  ASSERT_TRUE(fine.finite);
  EXPECT_LT(fine.final_speed, 0.7 * 80 / 3.6);
  EXPECT_GT(fine.final_speed, 5.0);
  const TrajectoryError e = trajectory_error(coarse, fine);
  EXPECT_FALSE(e.diverged);
  EXPECT_LT(e.max_position, 0.01);
  EXPECT_LT(e.final_speed, 0.02);
}

// A step too long for the tyre's carcass mode diverges and is reported so, not hidden.
TEST(Manoeuvres, DivergenceIsReported) {
  const auto model = manoeuvre_car_model();
  const Manoeuvre m = Manoeuvre::double_lane_change;
  const ControlTrack track = drive_manoeuvre(m, model, PhysicsSettings{}, 1.0 / 120);
  PhysicsSettings one_substep;
  one_substep.max_substep = 1.0 / 30;
  const ManoeuvreRun ref = replay_manoeuvre(m, model, track, PhysicsSettings{}, 1.0 / 120);
  const ManoeuvreRun bad = replay_manoeuvre(m, model, track, one_substep, 1.0 / 30);
  const TrajectoryError e = trajectory_error(bad, ref);
  EXPECT_TRUE(e.diverged || e.max_position > 1.0);
}

}  // namespace
}  // namespace cw::physics
