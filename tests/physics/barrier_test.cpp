// Guardrail barriers and their broad phase (barriers.hpp, guardrails.hpp): the boxes cover the drawn
// rails; the grid reports exactly what a brute-force test of every box reports, over random poses; and a
// car thrown at a rail of a real road network stays on the road side without gaining energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <random>

#include "clearway/physics/guardrails.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/surface.hpp"
#include "clearway/road/xodr.hpp"
#include "test_car.hpp"

namespace cw::physics {
namespace {
using test::model_of;

constexpr double kPi = std::numbers::pi;

road::RoadNetwork load(const std::string& path) {
  road::RoadNetwork net;
  const Status st = road::load_xodr(path, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

std::string shipped(const char* name) {
  return std::string(CW_ASSETS_DIR) + "/roads/" + name;
}

// Brute force: every barrier whose bounds meet the cube, in index order.
std::vector<std::uint32_t> all_near(const BarrierSet& set, const glm::dvec3& c, double r) {
  const Aabb q{c - glm::dvec3(r), c + glm::dvec3(r)};
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < set.size(); ++i)
    if (overlaps(set.bounds(i), q)) out.push_back(i);
  return out;
}

bool inside(const Obb& b, const glm::dvec3& p, double slack) {
  const glm::dvec3 d = p - b.centre;
  for (int k = 0; k < 3; ++k)
    if (std::abs(glm::dot(d, b.axes[k])) > b.half[k] + slack) return false;
  return true;
}

TEST(Guardrails, every_vertex_of_the_drawn_rails_lies_in_a_barrier_box) {
  for (const char* name : {"highway.xodr", "hills.xodr", "town.xodr"}) {
    const road::RoadNetwork net = load(shipped(name));
    const road::SurfaceOptions so;
    const BarrierSet set(guardrail_barriers(net, so));
    const road::RoadSurface surface = road::build_road_surface(net, so);
    ASSERT_GT(set.size(), 0u) << name;
    ASSERT_GT(surface.guardrail.positions.size(), 0u) << name;
    std::size_t outside = 0;
    std::vector<std::uint32_t> near;
    for (const glm::dvec3& p : surface.guardrail.positions) {
      set.query(p, 0.05, near);
      // 3 cm: the chord error of the two samplings (2 cm each) and float rounding.
      const bool covered =
          std::any_of(near.begin(), near.end(), [&](std::uint32_t i) { return inside(set[i].box, p, 0.03); });
      outside += covered ? 0 : 1;
    }
    EXPECT_EQ(outside, 0u) << name << ": of " << surface.guardrail.positions.size() << " rail vertices";
    for (const Barrier& b : set.barriers()) {
      EXPECT_TRUE(b.across_only);
      EXPECT_GE(2 * b.box.half.x, 0.5);  // thick enough not to be crossed in a sub-step
      EXPECT_NEAR(glm::dot(b.box.axes[0], b.box.axes[1]), 0.0, 1e-9);
      EXPECT_NEAR(glm::dot(b.box.axes[0], b.box.axes[2]), 0.0, 1e-9);
    }
  }
}

TEST(BarrierSet, reports_exactly_the_boxes_a_brute_force_test_finds_over_random_poses) {
  const road::RoadNetwork net = load(shipped("hills.xodr"));
  const BarrierSet set(guardrail_barriers(net));
  const auto model = model_of(passenger_car());
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const road::Road& r = net.roads[0];
  int near_poses = 0, touching_poses = 0;
  std::vector<std::uint32_t> grid;
  for (int trial = 0; trial < 4000; ++trial) {
    // A car pose near the road (up to 20 m either side), any yaw, a little pitch and roll.
    const double s = unit(rng) * r.length, t = (unit(rng) - 0.5) * 40.0;
    const road::Pose q = road::pose_at(r, s, t);
    RigidCar car = make_car(model);
    car.state.position = road::to_engine(q.position) + glm::dvec3(0, 0.2 + unit(rng), 0);
    car.state.orientation = glm::angleAxis(unit(rng) * 2 * kPi, glm::dvec3(0, 1, 0)) *
                            glm::angleAxis((unit(rng) - 0.5) * 0.3, glm::dvec3(1, 0, 0)) *
                            glm::angleAxis((unit(rng) - 0.5) * 0.3, glm::dvec3(0, 0, 1));
    const double reach = model->max_reach;
    set.query(car.state.position, reach, grid);
    std::vector<std::uint32_t> sorted = grid;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) << "a box reported twice";
    ASSERT_EQ(sorted, all_near(set, car.state.position, reach)) << "trial " << trial;
    near_poses += grid.empty() ? 0 : 1;
    // The narrow phase over the candidates finds the same touching boxes as over every box.
    const Obb box = car_box(car);
    std::vector<std::uint32_t> touching_grid, touching_all;
    Contact c;
    for (std::uint32_t i : sorted)
      if (obb_overlap(box, set[i].box, c)) touching_grid.push_back(i);
    for (std::uint32_t i = 0; i < set.size(); ++i)
      if (obb_overlap(box, set[i].box, c)) touching_all.push_back(i);
    ASSERT_EQ(touching_grid, touching_all) << "trial " << trial;
    touching_poses += touching_all.empty() ? 0 : 1;
  }
  // The poses exercised both outcomes.
  EXPECT_GT(near_poses, 200);
  EXPECT_GT(touching_poses, 50);
}

TEST(BarrierSet, matches_brute_force_on_random_boxes_cell_sizes_and_far_coordinates) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double offset : {0.0, -1.0e5, 1.0e5}) {
    for (const double cell : {0.7, 3.0, 8.0, 50.0}) {
      std::vector<Barrier> boxes(500);
      for (Barrier& b : boxes) {
        b.box.centre = glm::dvec3(offset + (unit(rng) - 0.5) * 400, (unit(rng) - 0.5) * 20,
                                  offset + (unit(rng) - 0.5) * 400);
        glm::dvec3 axis(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
        if (glm::length(axis) < 1e-3) axis = glm::dvec3(0, 1, 0);
        b.box.axes = glm::mat3_cast(glm::angleAxis(unit(rng) * 2 * kPi, glm::normalize(axis)));
        b.box.half = glm::dvec3(0.05 + 10 * unit(rng), 0.05 + 2 * unit(rng), 0.05 + 10 * unit(rng));
      }
      const BarrierSet set(boxes, cell);
      std::vector<std::uint32_t> got;
      for (int trial = 0; trial < 500; ++trial) {
        const glm::dvec3 c(offset + (unit(rng) - 0.5) * 440, (unit(rng) - 0.5) * 24,
                           offset + (unit(rng) - 0.5) * 440);
        const double r = trial % 50 == 0 ? 300.0 : 8 * unit(rng);  // now and then wider than the set
        set.query(c, r, got);
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, all_near(set, c, r)) << "cell " << cell << " offset " << offset << " trial " << trial;
      }
    }
  }
  // No barriers, and a NaN query: nothing.
  std::vector<std::uint32_t> got{1};
  BarrierSet().query(glm::dvec3(0.0), 10, got);
  EXPECT_TRUE(got.empty());
  const BarrierSet one({Barrier{}});
  one.query(glm::dvec3(std::nan("")), 10, got);
  EXPECT_TRUE(got.empty());
}

// A car thrown at a rail: at `angle` to the road, from the middle of the outermost driving lane of road
// `road_index` at s0 on the `side` (−1 right, +1 left), coasting in neutral with the default settings.
struct RailRun {
  double max_beyond = -1e300;      // m, farthest a body corner below the rail's top got past its inner face
  double max_com_beyond = -1e300;  // m, the same for the centre of mass (negative: on the road side)
  double max_depth = 0;            // m, deepest overlap of the body box with a barrier box (across the rail)
  double max_speed = 0, start_speed = 0;
  double max_energy_gain = -1e300;  // J, max over time of E(t) − E(0)
  double max_step_gain = -1e300;    // J, max over steps of E(t + dt) − E(t)
  double start_energy = 0;
  double start_towards = 0, end_towards = 0;  // m/s of the velocity across the road towards the rail
  bool finite = true;
};

RailRun throw_at_rail(const road::RoadNetwork& net, int road_index, double s0, int side, double speed,
                      double angle, double seconds) {
  RailRun out;
  const road::Road& r = net.roads[static_cast<std::size_t>(road_index)];
  const road::RoadLocator locator(net, 2.0, 3.0);
  const RoadGround ground(net, locator, nullptr);
  const road::SurfaceOptions so;
  const BarrierSet barriers(guardrail_barriers(net, so));
  const std::size_t si = road::section_at(r, s0);
  const road::LaneSection& sec = r.sections[si];
  const std::vector<road::Lane>& lanes = side < 0 ? sec.right : sec.left;
  int drive = 0;
  for (const road::Lane& l : lanes)
    if (l.type == road::LaneType::driving) drive = l.id;  // the outermost driving lane
  EXPECT_NE(drive, 0);
  double ti = 0, to = 0;
  road::lane_edges(r, si, drive, s0, ti, to);
  const road::Pose q = road::pose_at(r, s0, 0.5 * (ti + to));
  // Travel in +s on the right, −s on the left; turned by `angle` to the right of travel, at the rail.
  const double travel = side < 0 ? q.heading : q.heading + kPi;
  const double heading = travel - angle;
  const auto model = model_of(passenger_car());
  RigidCar car = make_car(model);
  // Inertial heading h points the model's +z along (cos h, 0, −sin h): yaw = h + π/2.
  EXPECT_TRUE(place_on_ground(car, ground, road::to_engine(q.position), heading + 0.5 * kPi));
  set_speed(car, speed);
  CarControls c;
  c.gear = 0;  // neutral: no engine, so any energy gained would come from the contacts
  c.automatic = false;
  out.start_speed = glm::length(car.state.velocity);
  out.start_energy = mechanical_energy(car);
  const int outer = lanes.back().id;
  // side · (t − t_rail) of an inertial point, and its height above the lane edge; false off this road.
  auto beyond = [&](const glm::dvec3& in, double& past, double& height) {
    road::RoadCoord rc;
    if (!locator.project(in.x, in.y, rc) || rc.road != road_index) return false;
    double a = 0, b = 0;
    road::lane_edges(r, road::section_at(r, rc.s), outer, rc.s, a, b);
    past = side * (rc.t - (b + side * so.guardrail_offset));
    height = in.z - road::pose_at(r, rc.s, b).position.z;
    return true;
  };
  auto towards = [&] {
    const glm::dvec3 in = road::from_engine(car.state.position);
    road::RoadCoord rc;
    if (!locator.project(in.x, in.y, rc)) return 0.0;
    const double h = road::pose_at(r, rc.s, rc.t).heading;
    return glm::dot(car.state.velocity, double(side) * road::to_engine({-std::sin(h), std::cos(h), 0.0}));
  };
  out.start_towards = towards();
  double last_energy = out.start_energy;
  const CarRef ref{&car, &c};
  const PhysicsSettings settings;
  const double dt = 1.0 / 120;
  for (long k = 0; k < std::lround(seconds / dt); ++k) {
    step_cars(std::span<const CarRef>(&ref, 1), ground, barriers, settings, dt);
    if (!test::finite(car)) {
      out.finite = false;
      return out;
    }
    // Body corners within the rail's height (a rolling car may lean its roof over the rail).
    const Obb box = car_box(car);
    for (int v = 0; v < 8; ++v) {
      glm::dvec3 p = box.centre;
      for (int a = 0; a < 3; ++a) p += ((v >> a) & 1 ? box.half[a] : -box.half[a]) * box.axes[a];
      double past = 0, height = 0;
      if (beyond(road::from_engine(p), past, height) && height < so.guardrail_top)
        out.max_beyond = std::max(out.max_beyond, past);
    }
    double past = 0, height = 0;
    if (beyond(road::from_engine(car.state.position), past, height))
      out.max_com_beyond = std::max(out.max_com_beyond, past);
    barriers.for_each_near(car.state.position, model->max_reach, [&](std::uint32_t i) {
      Contact contact;
      if (obb_overlap_across(box, barriers[i].box, 0, contact))
        out.max_depth = std::max(out.max_depth, contact.depth);
    });
    out.max_speed = std::max(out.max_speed, glm::length(car.state.velocity));
    const double e = mechanical_energy(car);
    out.max_energy_gain = std::max(out.max_energy_gain, e - out.start_energy);
    out.max_step_gain = std::max(out.max_step_gain, e - last_energy);
    last_energy = e;
  }
  out.end_towards = towards();
  return out;
}

void report(const RailRun& run, const std::string& what) {
  std::printf(
      "%s: corner beyond the rail %.4f m, centre of mass %.3f m, box depth %.4f m, speed max %.4f of %.4f "
      "m/s, energy gain max %.4g J of E0 %.6g J, towards the rail %.2f then %.2f m/s, step gain max %.4g J\n",
      what.c_str(), run.max_beyond, run.max_com_beyond, run.max_depth, run.max_speed, run.start_speed,
      run.max_energy_gain, run.start_energy, run.start_towards, run.end_towards, run.max_step_gain);
}

// The reference: a rigid rail. No part of the body below the rail's top gets past its inner face by more
// than one sub-step's lateral travel (100 km/h · sin 20° · 1/480 s = 2 cm; 5 cm allowed), the centre of
// mass stays on the road side, the car hits the rail (its speed towards it at least halves), and with
// restitution 0.2 and Coulomb friction the impact only takes energy: speed and mechanical energy
// (kinetic, potential and spring) never exceed their start, and from one step to the next the energy
// rises by at most 0.05% of the start's kinetic energy (the symplectic integrator's energy ripple in the
// body's roll and bounce after the impact: up to 0.025% measured; with a restitution of 1.2 instead of
// 0.2 a step gains 0.09% and this fails).
TEST(Guardrails, a_car_at_100_kmh_and_20_degrees_stays_on_the_road_side_and_gains_no_energy) {
  struct Case {
    const char* what;
    std::string file;
    int road;
    double s;
    int side;
  };
  const std::string xodr = std::string(CW_SHARED_DATA) + "/xodr/";
  const Case cases[] = {
      {"highway, right rail", shipped("highway.xodr"), 0, 300, -1},
      {"highway, left rail", shipped("highway.xodr"), 1, 900, 1},
      {"hills, right rail on the outside of a left bend", shipped("hills.xodr"), 0, 560, -1},
      {"esmini straight_500m, right rail", xodr + "straight_500m.xodr", 0, 150, -1},
      {"esmini curve_r100, left rail", xodr + "curve_r100.xodr", 0, 40, 1},
  };
  for (const Case& k : cases) {
    if (k.file.rfind(xodr, 0) == 0 && !std::filesystem::exists(k.file)) {
      // Like the other shared-data tests: without ../shared/data beside the repository the case is
      // skipped with a note, and the shipped roads are still checked.
      std::printf("%s: skipped, %s is absent (../shared/data is not beside the repository)\n", k.what,
                  k.file.c_str());
      continue;
    }
    const road::RoadNetwork net = load(k.file);
    ASSERT_FALSE(net.roads.empty()) << k.what;
    const RailRun run = throw_at_rail(net, k.road, k.s, k.side, 100 / 3.6, 20 * kPi / 180, 3.0);
    report(run, k.what);
    EXPECT_TRUE(run.finite) << k.what;
    EXPECT_LT(run.end_towards, 0.5 * run.start_towards) << k.what << ": the car never hit the rail";
    EXPECT_LT(run.max_beyond, 0.05) << k.what;
    EXPECT_LT(run.max_com_beyond, -0.5) << k.what;
    EXPECT_LE(run.max_speed, run.start_speed) << k.what;
    EXPECT_LE(run.max_energy_gain, 0.0) << k.what;
    EXPECT_LE(run.max_step_gain, 5e-4 * 0.5 * passenger_car().mass * run.start_speed * run.start_speed)
        << k.what;
  }
}

// Tunnelling: at 250 km/h, at 20°, 45° and head-on, the car stays on the road side.
TEST(Guardrails, a_car_at_250_kmh_does_not_pass_through_a_rail) {
  const road::RoadNetwork highway = load(shipped("highway.xodr"));
  for (const double deg : {20.0, 45.0, 90.0}) {
    const std::string what = "highway at 250 km/h and " + std::to_string(static_cast<int>(deg)) + " deg";
    const RailRun run = throw_at_rail(highway, 0, 300, -1, 250 / 3.6, deg * kPi / 180, 2.0);
    report(run, what);
    EXPECT_TRUE(run.finite) << what;
    EXPECT_LT(run.end_towards, 0.5 * run.start_towards) << what;
    EXPECT_LT(run.max_beyond, 0.1) << what;  // one sub-step's travel: 69 m/s / 720 = 0.1 m
    EXPECT_LT(run.max_com_beyond, -0.5) << what;
    EXPECT_LE(run.max_speed, run.start_speed) << what;
  }
}

}  // namespace
}  // namespace cw::physics
