// The AI cars' poses (TrafficSim::pose and write_poses): each is the plain formula's, bit for bit, and
// the same on any number of threads.
//   The plain formula: the lane centre from road::lane_edges at the car's centre s, plus its lateral
//   offset; the road point of OpenDRIVE 1.6 §7.2 / §8.4 at (s, t) with every cos, sin and atan called;
//   the heading turned by π on left lanes; the model turned by heading + π/2 about +y and tilted by
//   −pitch about x. It is the computation write_poses makes before its shortcuts (a lane centre taken once
//   where the lane's edges do not change, no trig of ±0), so the frames and recordings made before them
//   stay bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "clearway/platform/workers.hpp"
#include "clearway/road/query.hpp"
#include "traffic_fixture.hpp"

namespace cw::traffic {
namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

struct Placed {
  CarId id;
  int road, section, lane;
  double u;  // the front bumper's distance along the lane, as the simulation's locate() computes it
};

// The plain pose of a car placed at u on its lane, not changing lanes.
CarPose plain_pose(const road::RoadNetwork& net, const Placed& p, double length, double lateral) {
  const road::Road& r = net.roads[static_cast<std::size_t>(p.road)];
  const road::LaneSection& sec = r.sections[static_cast<std::size_t>(p.section)];
  const double s0 = sec.s0, s1 = std::min(sec.s1, r.length);
  const int dir = p.lane < 0 ? 1 : -1;
  const double uc = p.u - 0.5 * length;
  const double s = dir > 0 ? s0 + uc : s1 - uc;
  double ti = 0, to = 0;
  EXPECT_TRUE(road::lane_edges(r, static_cast<std::size_t>(p.section), p.lane, s, ti, to));
  const double t = 0.5 * (ti + to) + dir * lateral;
  const double sc = std::clamp(s, 0.0, r.length);
  const road::RefPoint ref = road::reference_at(r, sc);
  const double phi = r.superelevation.eval(sc);
  const double lat = t * std::cos(phi);
  const glm::dvec3 inertial(ref.x - std::sin(ref.hdg) * lat, ref.y + std::cos(ref.hdg) * lat,
                            r.elevation.eval(sc) + t * std::sin(phi));
  const double slope_pitch = std::atan(r.elevation.slope(sc));
  const double yaw = ref.hdg + (dir < 0 ? std::numbers::pi : 0.0);
  const double pitch = dir < 0 ? -slope_pitch : slope_pitch;
  CarPose out;
  out.position = road::to_engine(inertial);
  out.rotation = glm::angleAxis(static_cast<float>(yaw + 0.5 * std::numbers::pi), glm::vec3(0, 1, 0)) *
                 glm::angleAxis(static_cast<float>(-pitch), glm::vec3(1, 0, 0));
  return out;
}

// Cars every `spacing` m on every driving lane of every road, each with its centre on its lane section.
std::vector<Placed> place_everywhere(test::World& w, double spacing) {
  std::vector<Placed> out;
  const road::LaneGraph& g = *w.graph;
  for (int n = 0; n < static_cast<int>(g.size()); ++n) {
    if (!w.sim->is_driving(n)) continue;
    const road::LaneKey& k = g.key(n);
    const road::Road& r = w.net.roads[static_cast<std::size_t>(k.road)];
    const road::LaneSection& sec = r.sections[static_cast<std::size_t>(k.section)];
    const double s0 = sec.s0, s1 = std::min(sec.s1, r.length), length = std::max(0.0, s1 - s0);
    for (double u = 6.0; u < length; u += spacing) {
      const double s = k.lane < 0 ? s0 + u : s1 - u;
      const Result<CarId> id =
          w.sim->spawn(road::LanePosition{k.road, k.section, k.lane, s}, VehicleType::car, 10.0);
      if (!id) continue;  // too close to a car on a lane joining this one
      // locate(): u = s − s0 on right lanes, s1 − s on left lanes, clamped to the lane.
      const double at_u = std::clamp(k.lane < 0 ? s - s0 : s1 - s, 0.0, length);
      out.push_back({*id, k.road, k.section, k.lane, at_u});
    }
  }
  return out;
}

// How many of the cars checked stand level and how many tilted (on a grade).
struct Checked {
  std::size_t level = 0, tilted = 0;
};

void expect_plain_poses(test::World& w, const char* what, Checked& checked) {
  ASSERT_TRUE(w.sim) << what;
  const std::vector<Placed> cars = place_everywhere(w, 23.0);
  ASSERT_GT(cars.size(), 20u) << what;
  std::vector<CarPose> got(cars.size());
  std::vector<PoseTarget> targets;
  for (std::size_t i = 0; i < cars.size(); ++i)
    targets.push_back({cars[i].id, &got[i].position, &got[i].rotation});
  w.sim->write_poses(targets);
  for (std::size_t i = 0; i < cars.size(); ++i) {
    const CarState st = w.state(cars[i].id);
    const CarPose want = plain_pose(w.net, cars[i], st.length, st.lateral);
    ASSERT_TRUE(same_bits(got[i].position, want.position) && same_bits(got[i].rotation, want.rotation))
        << what << ": car on road " << cars[i].road << " lane " << cars[i].lane << " at u " << cars[i].u;
    CarPose one;
    ASSERT_TRUE(w.sim->pose(cars[i].id, one));
    ASSERT_TRUE(same_bits(one.position, want.position) && same_bits(one.rotation, want.rotation));
    // The tilt about the model's x axis, after the turn about y, shows in the quaternion's x and z.
    (std::abs(want.rotation.x) + std::abs(want.rotation.z) > 0.0f ? checked.tilted : checked.level) += 1;
  }
}

std::string load_asset(const char* name) {
  std::ifstream in(std::string(CW_ROAD_ASSETS) + "/" + name);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(Poses, are_the_plain_formulas_bit_for_bit_on_the_shipped_roads_and_a_ring) {
  Checked checked;
  for (const char* name : {"highway.xodr", "hills.xodr", "town.xodr"}) {
    test::World w(load_asset(name));
    expect_plain_poses(w, name, checked);
  }
  test::World ring(make_ring_xodr(2000.0, 3));
  expect_plain_poses(ring, "ring", checked);
  EXPECT_GT(checked.level, 100u);
  EXPECT_GT(checked.tilted, 100u) << "the hills' cars stand on grades";
}

TEST(Poses, are_the_plain_formulas_bit_for_bit_on_widening_offset_graded_and_cambered_lanes) {
  // Lane −1 widens (no fixed centre for −1 and −2), the lanes sit on a constant offset (fixed centres on
  // the left), and the road climbs and leans: every shortcut is both taken and not taken here.
  const std::string lanes =
      "<lanes><laneOffset s=\"0\" a=\"0.4\" b=\"0\" c=\"0\" d=\"0\"/><laneSection s=\"0\">"
      "<left><lane id=\"1\" type=\"driving\"><link><successor id=\"1\"/></link>"
      "<width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane></left>"
      "<center><lane id=\"0\" type=\"none\"/></center><right>"
      "<lane id=\"-1\" type=\"driving\"><width sOffset=\"0\" a=\"3.2\" b=\"0.002\" c=\"0\" d=\"0\"/></lane>"
      "<lane id=\"-2\" type=\"driving\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>"
      "</right></laneSection></lanes>";
  const std::string profiles =
      "<elevationProfile><elevation s=\"0\" a=\"2\" b=\"0.04\" c=\"0\" d=\"0\"/>"
      "<elevation s=\"200\" a=\"10\" b=\"0\" c=\"0\" d=\"0\"/>"
      "<elevation s=\"300\" a=\"10\" b=\"-0.03\" c=\"1e-5\" d=\"0\"/></elevationProfile>"
      "<lateralProfile><superelevation s=\"0\" a=\"0\" b=\"0\" c=\"0\" d=\"0\"/>"
      "<superelevation s=\"150\" a=\"0.04\" b=\"0\" c=\"0\" d=\"0\"/></lateralProfile>";
  test::World w(road::test::road_xml(
      500, road::test::geometry_xml(0, 0, 0, 0.2, 500, "<arc curvature=\"-0.002\"/>"), profiles, lanes));
  Checked checked;
  expect_plain_poses(w, "graded arc", checked);
  EXPECT_GT(checked.level, 10u) << "the level stretch from 200 to 300 m";
  EXPECT_GT(checked.tilted, 10u);
}

TEST(Poses, are_the_same_bits_on_one_thread_and_on_several_after_lane_changes) {
  // Slow vans among fast cars, so that cars pull out to pass them.
  TrafficConfig config;
  config.van.idm.v0 = 18.0;
  test::World w(make_ring_xodr(28000.0, 3), config);
  ASSERT_TRUE(w.sim);
  int k = 0;
  for (int lane = 1; lane <= 3; ++lane)
    for (double s = 5.0 + 13.0 * lane; s < 13990.0; s += 40.0, ++k) {  // on both roads of the ring
      w.spawn(0, -lane, s, 18.0, k % 4 == 0 ? VehicleType::van : VehicleType::car);
      w.spawn(1, -lane, s, 18.0, k % 5 == 0 ? VehicleType::van : VehicleType::car);
    }
  ASSERT_GE(w.sim->car_count(), 2 * kPosesPerThread);
  for (int i = 0; i < 1200; ++i) w.sim->step(1.0 / 120);  // 10 s: lane changes and passes into the next road
  ASSERT_GT(w.sim->lane_changes(), 0u);
  std::vector<CarId> ids;
  w.sim->cars(ids);
  auto poses_on = [&](platform::Workers* workers) {
    std::vector<CarPose> out(ids.size());
    std::vector<PoseTarget> t;
    for (std::size_t i = 0; i < ids.size(); ++i) t.push_back({ids[i], &out[i].position, &out[i].rotation});
    w.sim->write_poses(t, workers);
    return out;
  };
  const std::vector<CarPose> alone = poses_on(nullptr);
  std::size_t changing = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    CarPose p;
    ASSERT_TRUE(w.sim->pose(ids[i], p));
    ASSERT_TRUE(same_bits(p.position, alone[i].position) && same_bits(p.rotation, alone[i].rotation));
    changing += w.state(ids[i]).changing_from != 0 ? 1 : 0;
  }
  EXPECT_GT(changing, 0u) << "some cars are in a lane change, with their turned heading";
  for (const unsigned threads : {2u, 3u, 5u}) {
    platform::Workers workers(threads);
    ASSERT_GT(workers.threads_for(ids.size(), kPosesPerThread), 1u) << "the targets are shared out";
    const std::vector<CarPose> split = poses_on(&workers);
    for (std::size_t i = 0; i < ids.size(); ++i)
      ASSERT_TRUE(same_bits(split[i].position, alone[i].position) &&
                  same_bits(split[i].rotation, alone[i].rotation))
          << threads << " threads, car " << i;
  }
  // A stale id's target is left as it was.
  ASSERT_TRUE(w.sim->despawn(ids[0]));
  CarPose untouched;
  untouched.position = glm::dvec3(-1.0);
  const PoseTarget stale{ids[0], &untouched.position, &untouched.rotation};
  w.sim->write_poses(std::span<const PoseTarget>(&stale, 1));
  EXPECT_EQ(untouched.position, glm::dvec3(-1.0));
}

}  // namespace cw::traffic
