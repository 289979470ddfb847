// SUMO traffic against real SUMO servers on loopback ports chosen at run time (sumo_fixture.hpp):
// SUMO's cars as entities on Clearway's lane centres, the ego as a leader SUMO's drivers brake for, a
// server killed mid-drive, two drivers on one server, and the same seed giving the same drive.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <numbers>
#include <set>

#include "clearway/road/network.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/sumo/grid_scenario.hpp"
#include "clearway/sumo/sumo_traffic.hpp"
#include "sumo/sumo_fixture.hpp"

namespace cw {
namespace {

using sumo::SumoCar;
using sumo::SumoOptions;
using sumo::SumoTraffic;
using test::kLaneWidth;
using test::kRoadX0;
using test::kRoadY0;

using test::car_at;
using test::Drive;
using test::heading_of;
using test::kDt;

TEST(SumoAddress, ParsesAndRefuses) {
  sumo::Endpoint e;
  const Status ok = sumo::parse_address("sumo://10.0.0.2:8813", e);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(e.host, "10.0.0.2");
  EXPECT_EQ(e.port, 8813);
  for (const char* bad : {"sumo://host", "sumo://host:", "sumo://:80", "sumo://h:0", "sumo://h:70000", "sumo://h:8x"}) {
    const Status st = sumo::parse_address(bad, e);
    EXPECT_EQ(st.code(), Errc::bad_format) << bad;
    EXPECT_NE(st.message().find(bad), std::string::npos) << st.message();
  }
}

TEST(SumoNet, ReadsTheOffsetAndRefusesBadFiles) {
  const auto dir = test::test_dir("net");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.net.xml") << "<net><location netOffset=\"-5000.00,300.50\"/></net>";
  std::ofstream(dir / "b.net.xml") << "<net><location netOffset=\"12\"/></net>";
  std::ofstream(dir / "c.net.xml") << "<net><location/></net>";
  sumo::NetOffset o;
  const Status ok = sumo::read_net_offset((dir / "a.net.xml").string(), o);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(o.x, -5000.0);
  EXPECT_EQ(o.y, 300.5);
  for (const char* bad : {"b.net.xml", "c.net.xml", "missing.net.xml"}) {
    const Status st = sumo::read_net_offset((dir / bad).string(), o);
    EXPECT_EQ(st.code(), std::string(bad) == "missing.net.xml" ? Errc::bad_file : Errc::bad_format) << bad;
    EXPECT_NE(st.message().find(bad), std::string::npos) << st.message();
  }
  std::filesystem::remove_all(dir);
}

TEST(SumoNet, VehicleClassesMapToModels) {
  EXPECT_EQ(sumo::vehicle_type_of("passenger"), traffic::VehicleType::car);
  EXPECT_EQ(sumo::vehicle_type_of("delivery"), traffic::VehicleType::van);
  for (const char* t : {"truck", "trailer", "bus", "coach"}) EXPECT_EQ(sumo::vehicle_type_of(t), traffic::VehicleType::truck);
  EXPECT_EQ(sumo::vehicle_type_of("custom1"), traffic::VehicleType::car);
}

// The benchmark's generated grid: every vehicle asked for runs, circling its block on the streets (each
// within a lane's reach of a grid line, 500 m apart), and the link reaches the ones near the centre.
TEST(SumoGrid, AllVehiclesRunOnTheStreets) {
  const auto dir = test::test_dir("grid");
  sumo::GridScenario g;
  const Status made = sumo::make_grid_scenario(dir.string(), 400, g);
  ASSERT_TRUE(made) << made.message();
  EXPECT_EQ(g.junctions_per_side, 4);  // (K − 1)² blocks ≥ 400 / 80
  sumo::LocalServer server;
  sumo::ServerOptions so;
  so.config = g.config;
  const Status started = server.start(so);
  ASSERT_TRUE(started) << started.message();
  sumo::LinkOptions lo;
  lo.at = server.endpoint();
  lo.connect_retries = 0;
  lo.radius_m = 2000.0;
  lo.clear_m = 0.0;  // no room made for the ego: every vehicle stays
  Result<std::unique_ptr<sumo::Link>> opened = sumo::Link::open(lo);
  ASSERT_TRUE(opened) << opened.message();
  std::unique_ptr<sumo::Link> link = std::move(*opened);
  sumo::Snapshot snap;
  for (int i = 0; i < 100; ++i) {
    sumo::EgoSample ego;
    ego.valid = true;
    ego.x = g.centre_x;
    ego.y = g.centre_y;
    ego.angle_deg = 90.0;
    ASSERT_TRUE(link->request(ego));
    const Status answered = link->wait(snap);
    ASSERT_TRUE(answered) << answered.message();
  }
  EXPECT_EQ(snap.total, 401u);  // the 400 and the ego
  EXPECT_GT(snap.vehicles.size(), 300u);
  for (const sumo::VehicleSample& v : snap.vehicles) {
    const double dx = std::abs(v.x - 500.0 * std::round(v.x / 500.0));
    const double dy = std::abs(v.y - 500.0 * std::round(v.y / 500.0));
    EXPECT_LT(std::min(dx, dy), 12.0) << v.id << " at " << v.x << ", " << v.y;  // on a street or in a junction
  }
  link.reset();
  std::filesystem::remove_all(dir);
}

// SUMO's cars appear as entities at the places SUMO gives them, after the netOffset: on Clearway's lane
// centres (OpenDRIVE: right lane −k at y0 − 3.5(k − ½), left lane +k at y0 + 3.5(k − ½)) within 0.1 m,
// along the road (+x on the right, −x on the left) within 1°, and within the road's length; over TraCI
// from a server, and in process through libsumo.
void expect_cars_on_the_lane_centres(bool in_process) {
  const auto dir = test::test_dir(in_process ? "centres_in_process" : "centres");
  SumoOptions o;
  o.in_process = in_process;
  o.config = test::make_straight_sumo(dir, 2,
                                      "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"2400\" departLane=\"random\"/>"
                                      "<flow id=\"w\" route=\"west\" type=\"truck\" begin=\"0\" end=\"600\" vehsPerHour=\"1200\" departLane=\"random\"/>");
  Drive d;
  std::string error;
  // The ego drives east at 20 m/s in lane −1, from x0 + 100 m.
  ASSERT_TRUE(d.start(o, car_at(kRoadX0 + 100.0, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  EXPECT_EQ(d.sumo->steps_per_exchange(), 0);
  std::size_t checked = 0, trucks = 0;
  for (int step = 0; step < 120 * 40; ++step) {
    auto& tf = d.world.get<scene::Transform>(d.ego);
    tf.position.x += 20.0 * kDt;
    d.sumo->step(d.world, kDt);
    ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
    if (step % d.sumo->steps_per_exchange() != 0) continue;  // at a boundary a car stands at SUMO's answer
    d.world.view<SumoCar, scene::Transform>().each([&](const SumoCar& c, const scene::Transform& t) {
      const glm::dvec3 p = road::from_engine(t.position);
      const double y = p.y - kRoadY0;
      const bool right = y < 0;
      const double lane = std::abs(y) / kLaneWidth + 0.5;  // k for a car on lane ±k's centre
      EXPECT_NEAR(lane, std::round(lane), 0.1 / kLaneWidth) << "y " << y;
      EXPECT_GE(std::round(lane), 1.0);
      EXPECT_LE(std::round(lane), 2.0);
      const double h = heading_of(t.rotation) * 180.0 / std::numbers::pi;
      EXPECT_NEAR(right ? h : std::abs(h), right ? 0.0 : 180.0, 1.0);
      EXPECT_GT(p.x, kRoadX0 - 10.0);
      EXPECT_LT(p.x, kRoadX0 + test::kRoadLength + 10.0);
      if (!right) trucks += c.type == traffic::VehicleType::truck;
      ++checked;
    });
  }
  EXPECT_GT(checked, 500u);
  EXPECT_GT(trucks, 50u);  // the west flow's trucks are drawn as trucks
  EXPECT_EQ(d.sumo->car_count(), d.world.count<SumoCar>());
  EXPECT_GT(d.spawned, 20u);
  EXPECT_GT(d.despawned, 0u);  // cars leave the radius or the road
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

TEST(SumoTraffic, CarsAppearOnTheLaneCentres) {
  expect_cars_on_the_lane_centres(false);
}

TEST(SumoInProcess, CarsAppearOnTheLaneCentres) {
  expect_cars_on_the_lane_centres(true);
}

// The ego written into SUMO is a leader: on a one-lane road with the ego standing in the lane, SUMO's
// followers stop behind it and none passes through it.
TEST(SumoTraffic, FollowersBrakeForTheEgo) {
  const auto dir = test::test_dir("leader");
  SumoOptions o;
  o.config = test::make_straight_sumo(dir, 1,
                                      "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"1800\" departSpeed=\"max\"/>");
  Drive d;
  std::string error;
  const double ego_x = kRoadX0 + 400.0;  // its centre; the rear is 2.3 m behind
  ASSERT_TRUE(d.start(o, car_at(ego_x, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  double nearest_gap = 1e9, nearest_speed = 1e9;
  int passed = 0;
  for (int step = 0; step < 120 * 60; ++step) {
    d.sumo->step(d.world, kDt);
    ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
  }
  for (const sumo::VehicleSample& v : d.sumo->last().vehicles) {
    const double front = v.x - d.sumo->offset().x;  // inertial x of its front bumper
    if (front > ego_x - 2.3) {
      ++passed;
      continue;
    }
    const double gap = ego_x - 2.3 - front;
    if (gap < nearest_gap) {
      nearest_gap = gap;
      nearest_speed = v.speed;
    }
  }
  EXPECT_EQ(passed, 0);
  EXPECT_LT(nearest_gap, 10.0);      // the first follower stands close behind the ego
  EXPECT_GT(nearest_gap, 0.0);
  EXPECT_LT(nearest_speed, 0.5);     // and it has stopped (m/s)
  EXPECT_GE(d.sumo->last().vehicles.size(), 5u);  // a queue formed behind it
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

// SUMO's drivers change lanes around the ego: on a two-lane carriageway with the ego standing in the
// outer lane, the followers in that lane overtake it in the inner lane (SUMO's drivers pass on the
// left), and none drives through it. The one-lane road of FollowersBrakeForTheEgo is the control, where
// nobody passes.
TEST(SumoTraffic, DriversChangeLanesAroundTheEgo) {
  const auto dir = test::test_dir("around");
  SumoOptions o;
  o.config = test::make_straight_sumo(
      dir, 2, "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"900\" departLane=\"0\"/>");
  Drive d;
  std::string error;
  const double ego_x = kRoadX0 + 400.0, outer_y = kRoadY0 - 1.5 * kLaneWidth;  // lane −2's centre
  ASSERT_TRUE(d.start(o, car_at(ego_x, outer_y, 0.0), error)) << error;
  std::set<std::string> passed;
  std::size_t through = 0;
  for (int step = 0; step < 120 * 90; ++step) {
    d.sumo->step(d.world, kDt);
    ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
    if (step % 12 != 0) continue;
    for (const sumo::VehicleSample& v : d.sumo->last().vehicles) {
      const double front = v.x - d.sumo->offset().x, y = v.y - d.sumo->offset().y;
      const bool in_ego_lane = std::abs(y - outer_y) < 0.5 * kLaneWidth;
      // Its body (front − length … front) overlaps the ego's (ego_x ± 2.3) in the ego's lane.
      if (in_ego_lane && front > ego_x - 2.3 && front - v.length < ego_x + 2.3) ++through;
      if (front > ego_x + 2.3 + v.length) passed.insert(v.id);
    }
  }
  EXPECT_EQ(through, 0u);
  EXPECT_GE(passed.size(), 10u);  // 900 veh/h for 90 s is 22 entering; 19 got by when this was written
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

// A server killed mid-drive (SIGKILL, as a crash ends it) is noticed within 1 s of wall time, with the
// address in the message; the drive goes on with SUMO's cars frozen.
TEST(SumoTraffic, AKilledServerIsReportedWithinASecond) {
  const auto dir = test::test_dir("killed");
  SumoOptions o;
  o.config = test::make_straight_sumo(dir, 2,
                                      "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"2400\"/>");
  Drive d;
  std::string error;
  ASSERT_TRUE(d.start(o, car_at(kRoadX0 + 300.0, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  d.steps(120 * 20);
  ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
  const std::size_t cars = d.sumo->car_count();
  ASSERT_GT(cars, 0u);
  const std::string address = d.sumo->address();
  d.sumo->server()->kill_now();
  const auto t0 = std::chrono::steady_clock::now();
  int steps = 0;
  while (!d.sumo->failed() && steps < 1200) {
    d.sumo->step(d.world, kDt);
    ++steps;
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(d.sumo->failed());
  EXPECT_LE(waited, 1.0);
  EXPECT_NE(d.sumo->failure().find(address), std::string::npos) << d.sumo->failure();
  EXPECT_NE(d.sumo->failure().find("stay where they were"), std::string::npos) << d.sumo->failure();
  // Frozen: the cars are still there, and steps go on without waiting.
  const auto t1 = std::chrono::steady_clock::now();
  d.steps(240);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 0.5);
  EXPECT_EQ(d.sumo->car_count(), cars);
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

// A server that stops answering (SIGSTOP: alive, its socket open, silent) costs one answer timeout, not
// a hang: noticed within 1 s of its last answer being due, the drive goes on frozen.
TEST(SumoTraffic, AServerThatStopsAnsweringIsReportedWithinASecond) {
  const auto dir = test::test_dir("stopped");
  SumoOptions o;
  o.config = test::make_straight_sumo(dir, 2,
                                      "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"2400\"/>");
  Drive d;
  std::string error;
  ASSERT_TRUE(d.start(o, car_at(kRoadX0 + 300.0, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  d.steps(120 * 5);
  ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
  const pid_t pid = d.sumo->server()->pid();
  ASSERT_EQ(kill(pid, SIGSTOP), 0);
  const auto t0 = std::chrono::steady_clock::now();
  int steps = 0;
  while (!d.sumo->failed() && steps < 1200) {
    d.sumo->step(d.world, kDt);
    ++steps;
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  kill(pid, SIGCONT);
  ASSERT_TRUE(d.sumo->failed());
  EXPECT_LE(waited, 1.5);  // one answer timeout (1 s) and the steps around it
  EXPECT_NE(d.sumo->failure().find("no answer within 1"), std::string::npos) << d.sumo->failure();
  EXPECT_NE(d.sumo->failure().find(d.sumo->address()), std::string::npos) << d.sumo->failure();
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

// A server waiting for drivers that never come (--num-clients 2, one driver) is given up after the
// wait, with a message that says why.
TEST(SumoTraffic, WaitingForAbsentDriversEnds) {
  const auto dir = test::test_dir("absent");
  SumoOptions o;
  o.config = test::make_straight_sumo(dir, 1, "");
  o.num_clients = 2;
  o.wait_for_drivers_s = 1.0;
  std::string notice;
  const auto t0 = std::chrono::steady_clock::now();
  auto s = SumoTraffic::create(o, [&](const std::string& n) { notice = n; });
  EXPECT_FALSE(s);
  EXPECT_EQ(*s, nullptr);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
  EXPECT_EQ(s.code(), Errc::unavailable);
  EXPECT_NE(s.message().find("are all the drivers connected?"), std::string::npos) << s.message();
  EXPECT_NE(notice.find("waits for 1 more driver"), std::string::npos) << notice;
  EXPECT_NE(notice.find("--client-order 2"), std::string::npos) << notice;
  std::filesystem::remove_all(dir);
}

TEST(SumoTraffic, NoServerAndBadConfigurationsAreClearErrors) {
  SumoOptions o;
  const Result<int> port = sumo::free_loopback_port();
  ASSERT_TRUE(port) << port.message();
  o.address = "sumo://127.0.0.1:" + std::to_string(*port);
  const auto t0 = std::chrono::steady_clock::now();
  auto s = SumoTraffic::create(o);
  EXPECT_FALSE(s);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(s.code(), Errc::unavailable);
  EXPECT_NE(s.message().find(o.address.substr(7)), std::string::npos) << s.message();

  const auto dir = test::test_dir("badcfg");
  const std::string cfg = test::make_straight_sumo(dir, 1, "<flow id=\"e\" route=\"nowhere\" begin=\"0\" end=\"9\" number=\"3\"/>");
  o = SumoOptions{};
  o.config = cfg;
  s = SumoTraffic::create(o);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("straight.sumocfg"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("nowhere"), std::string::npos) << s.message();  // SUMO's own message, passed on

  o.config = (dir / "missing.sumocfg").string();
  s = SumoTraffic::create(o);
  EXPECT_FALSE(s);
  EXPECT_EQ(s.code(), Errc::bad_file);
  EXPECT_NE(s.message().find("missing.sumocfg"), std::string::npos) << s.message();
  std::filesystem::remove_all(dir);
}

// The same seed gives the same drive: the applied answers hash alike over 30 s; another seed differs
// (the positive control: speed factors and departures are drawn from SUMO's seed).
TEST(SumoTraffic, TheSameSeedGivesTheSameDrive) {
  const auto dir = test::test_dir("seed");
  const std::string cfg = test::make_straight_sumo(
      dir, 2,
      "<vType id=\"rnd\" vClass=\"passenger\" speedFactor=\"normc(1,0.2,0.5,1.5)\"/>"
      "<flow id=\"e\" route=\"east\" type=\"rnd\" begin=\"0\" end=\"600\" probability=\"0.3\" departLane=\"random\" departSpeed=\"random\"/>");
  auto run = [&](std::uint64_t seed) { return test::drive_hash(cfg, false, seed, 30); };
  const std::uint64_t a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::filesystem::remove_all(dir);
}

// Two drivers on one server (--num-clients 2): each sees the other's car as a SUMO car, at the place
// the other put it. libtraci allows one connection per process, so the second driver is a child
// process, forked before any thread starts.
TEST(SumoTraffic, TwoClientsSeeEachOther) {
  const auto dir = test::test_dir("two");
  const std::string cfg = test::make_straight_sumo(dir, 2, "");
  sumo::LocalServer server;
  sumo::ServerOptions so;
  so.config = cfg;
  so.num_clients = 2;
  const Status started = server.start(so);
  ASSERT_TRUE(started) << started.message();
  const std::string address = "sumo://" + server.endpoint().text();
  // Each driver stands still in its own lane: driver 1 at x0 + 300 (lane −1), driver 2 at x0 + 320 (lane −2).
  auto drive = [&](int order, double x, double y, const char* other, double other_x, double other_y) {
    SumoOptions o;
    o.config = cfg;
    o.address = address;
    o.num_clients = 2;
    o.order = order;
    Drive d;
    std::string e;
    if (!d.start(o, car_at(x, y, 0.0), e)) {
      ADD_FAILURE() << e;
      return false;
    }
    d.steps(120 * 3);
    if (d.sumo->failed()) {
      ADD_FAILURE() << d.sumo->failure();
      return false;
    }
    bool seen = false;
    for (const sumo::VehicleSample& v : d.sumo->last().vehicles) {
      if (v.id != other) continue;
      // SUMO reports the front bumper: the centre is 2.3 m behind it.
      const double cx = v.x - d.sumo->offset().x - 2.3, cy = v.y - d.sumo->offset().y;
      seen = std::abs(cx - other_x) < 0.1 && std::abs(cy - other_y) < 0.1;
      EXPECT_TRUE(seen) << other << " at " << cx << ", " << cy;
    }
    bool drawn = false;
    d.world.view<SumoCar, scene::Transform>().each([&](const SumoCar& c, const scene::Transform& t) {
      const glm::dvec3 p = road::from_engine(t.position);
      drawn |= d.sumo->sumo_id(c) == other && c.type == traffic::VehicleType::car && std::abs(p.x - other_x) < 0.1 &&
               std::abs(p.y - other_y) < 0.1;
    });
    EXPECT_TRUE(drawn);
    return seen && drawn;
  };
  const double y1 = kRoadY0 - 0.5 * kLaneWidth, y2 = kRoadY0 - 1.5 * kLaneWidth;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const bool ok = drive(2, kRoadX0 + 320.0, y2, "clearway_1", kRoadX0 + 300.0, y1);
    _exit(ok && !::testing::Test::HasFailure() ? 0 : 1);
  }
  const bool ok = drive(1, kRoadX0 + 300.0, y1, "clearway_2", kRoadX0 + 320.0, y2);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(ok);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the second driver did not see the first";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cw
