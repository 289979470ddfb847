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

#include "clearway/platform/process.hpp"
#include "clearway/sumo/server.hpp"

namespace cw::test {

constexpr double kRoadX0 = 5000.0, kRoadY0 = -300.0, kRoadLength = 1000.0, kLaneWidth = 3.5;

inline std::string straight_xodr(int lanes) {
  std::string left, right;
  for (int k = lanes; k >= 1; --k)
    left += "<lane id=\"" + std::to_string(k) + "\" type=\"driving\" level=\"false\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>";
  for (int k = 1; k <= lanes; ++k)
    right += "<lane id=\"-" + std::to_string(k) + "\" type=\"driving\" level=\"false\"><width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>";
  return "<?xml version=\"1.0\"?><OpenDRIVE><header revMajor=\"1\" revMinor=\"6\" name=\"straight\"/>"
         "<road name=\"\" length=\"1000\" id=\"1\" junction=\"-1\"><planView>"
         "<geometry s=\"0\" x=\"5000\" y=\"-300\" hdg=\"0\" length=\"1000\"><line/></geometry></planView>"
         "<lanes><laneSection s=\"0\"><left>" + left + "</left><center><lane id=\"0\" type=\"none\" level=\"false\"/></center>"
         "<right>" + right + "</right></laneSection></lanes></road></OpenDRIVE>";
}

// Writes the road, converts it and writes routes (`flows`: <flow> elements over routes "east" = edge −1
// and "west" = edge 1) and a configuration. Returns the .sumocfg path.
inline std::string make_straight_sumo(const std::filesystem::path& dir, int lanes, const std::string& flows) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "straight.xodr") << straight_xodr(lanes);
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

inline std::filesystem::path test_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cw_sumo_test_" + std::to_string(getpid()) + "_" + name);
}

}  // namespace cw::test
