// A straight test road for the SUMO tests, made the way a user makes one: an OpenDRIVE file converted
// by netconvert (with assets/sumo/clearway.typ.xml), routes, and a .sumocfg, in a fresh folder.
//
// The road is 1,000 m long along +x, placed at (x0, y0) = (5000, −300) in OpenDRIVE's inertial frame, so
// that netconvert shifts it (netOffset = (−5000, 300)) and a mapping that forgot the offset would put
// every car 5 km away. `lanes` driving lanes of 3.5 m on each side: right lane −k has its centre at
// y0 − 3.5 (k − ½), left lane +k at y0 + 3.5 (k − ½).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <cmath>
#include <memory>
#include <numbers>

#include "clearway/ecs/world.hpp"
#include "clearway/platform/process.hpp"
#include "clearway/road/network.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/sumo/server.hpp"
#include "clearway/sumo/sumo_traffic.hpp"

namespace cw::test {

constexpr double kRoadX0 = 5000.0, kRoadY0 = -300.0, kRoadLength = 1000.0, kLaneWidth = 3.5;

// `grade`: the road climbs along +x by this much per metre (OpenDRIVE elevation b).
inline std::string straight_xodr(int lanes, double grade = 0.0) {
  std::string left, right;
  for (int k = lanes; k >= 1; --k)
    left += "<lane id=\"" + std::to_string(k) + "\" type=\"driving\" level=\"false\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>";
  for (int k = 1; k <= lanes; ++k)
    right += "<lane id=\"-" + std::to_string(k) + "\" type=\"driving\" level=\"false\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>";
  return "<?xml version=\"1.0\"?><OpenDRIVE><header revMajor=\"1\" revMinor=\"6\" name=\"straight\"/>"
         "<road name=\"\" length=\"1000\" id=\"1\" junction=\"-1\"><planView>"
         "<geometry s=\"0\" x=\"5000\" y=\"-300\" hdg=\"0\" length=\"1000\"><line/></geometry></planView>"
         "<elevationProfile><elevation s=\"0\" a=\"0\" b=\"" + std::to_string(grade) + "\" c=\"0\" d=\"0\"/></elevationProfile>"
         "<lanes><laneSection s=\"0\"><left>" + left + "</left><center><lane id=\"0\" type=\"none\" level=\"false\"/></center>"
         "<right>" + right + "</right></laneSection></lanes></road></OpenDRIVE>";
}

// Writes the road, converts it and writes routes (`flows`: <flow> elements over routes "east" = edge −1
// and "west" = edge 1) and a configuration. Returns the .sumocfg path.
inline std::string make_straight_sumo(const std::filesystem::path& dir, int lanes, const std::string& flows,
                                      double grade = 0.0) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "straight.xodr") << straight_xodr(lanes, grade);
  sumo::ensure_sumo_home();
  const platform::ProcessResult r = platform::run_process(
      {"netconvert", "--opendrive-files", "straight.xodr", "--type-files",
       std::string(CW_SUMO_ASSETS) + "/clearway.typ.xml", "-o", "straight.net.xml", "--no-warnings", "true"},
      dir.string(), (dir / "netconvert.log").string(), (dir / "netconvert.out").string());
  EXPECT_TRUE(r.ok()) << r.error;
  std::ofstream(dir / "straight.rou.xml")
      << "<routes><vType id=\"car\" vClass=\"passenger\" length=\"4.6\" sigma=\"0\"/>"
         "<vType id=\"truck\" vClass=\"truck\" length=\"9.5\" sigma=\"0\"/>"
         "<route id=\"east\" edges=\"-1\"/><route id=\"west\" edges=\"1\"/>"
      << flows << "</routes>";
  std::ofstream(dir / "straight.sumocfg")
      << "<configuration><input><net-file value=\"straight.net.xml\"/><route-files value=\"straight.rou.xml\"/>"
         "</input><time><step-length value=\"0.1\"/></time><report><no-step-log value=\"true\"/></report>"
         "</configuration>";
  return (dir / "straight.sumocfg").string();
}

inline constexpr double kDt = 1.0 / 120.0;

// An engine-frame Transform for a car whose centre is at inertial (x, y) heading h (rad from +x).
inline scene::Transform car_at(double x, double y, double h) {
  scene::Transform t;
  t.position = road::to_engine({x, y, 0.0});
  t.rotation = glm::angleAxis(static_cast<float>(h + 0.5 * std::numbers::pi), glm::vec3(0, 1, 0));
  return t;
}

// Heading (rad from +x, inertial) of an engine rotation: where it turns the model's forward (+z).
inline double heading_of(const glm::quat& q) {
  const glm::dvec3 d = road::from_engine(glm::dvec3(q * glm::vec3(0, 0, 1)));
  return std::atan2(d.y, d.x);
}

struct Drive {
  ecs::World world;
  ecs::Entity ego;
  std::unique_ptr<sumo::SumoTraffic> sumo;
  std::size_t spawned = 0, despawned = 0;

  bool start(const sumo::SumoOptions& o, const scene::Transform& ego_pose, std::string& error) {
    ego = world.create();
    world.add<scene::Transform>(ego, ego_pose);
    Result<std::unique_ptr<sumo::SumoTraffic>> made = sumo::SumoTraffic::create(o);
    if (!made) {
      error = made.message();
      return false;
    }
    sumo = std::move(*made);
    sumo->on_spawn([this](ecs::World&, ecs::Entity, traffic::VehicleType) { ++spawned; });
    sumo->on_despawn([this](ecs::World&, ecs::Entity) { ++despawned; });
    sumo->follow(ego);
    return true;
  }
  void steps(int n) {
    for (int i = 0; i < n; ++i) sumo->step(world, kDt);
  }
};

// `seconds` of a drive east at 15 m/s from 200 m along the straight road, in lane −1: the hash of the
// answers SUMO gave and of every Transform, for determinism tests.
inline std::uint64_t drive_hash(const std::string& config, bool in_process, std::uint64_t seed, int seconds) {
  sumo::SumoOptions o;
  o.config = config;
  o.in_process = in_process;
  o.seed = seed;
  Drive d;
  std::string error;
  EXPECT_TRUE(d.start(o, car_at(kRoadX0 + 200.0, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  if (!d.sumo) return 0;
  for (int i = 0; i < 120 * seconds; ++i) {
    d.world.get<scene::Transform>(d.ego).position.x += 15.0 * kDt;
    d.sumo->step(d.world, kDt);
  }
  EXPECT_FALSE(d.sumo->failed()) << d.sumo->failure();
  EXPECT_GT(d.sumo->car_count(), 3u);
  return d.sumo->state_hash() ^ d.world.state_hash<scene::Transform>();
}

inline std::filesystem::path test_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cw_sumo_test_" + std::to_string(getpid()) + "_" + name);
}

}  // namespace cw::test
