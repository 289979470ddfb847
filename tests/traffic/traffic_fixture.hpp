// Road networks written inline for the traffic tests, and small helpers over TrafficSim.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "clearway/road/lane_graph.hpp"
#include "clearway/road/xodr.hpp"
#include "road/xodr_text.hpp"
#include "clearway/traffic/ring.hpp"
#include "clearway/traffic/simulation.hpp"

namespace cw::traffic::test {

// A straight road of `length` m heading east with `lanes` right lanes (3.5 m, driving with s). With
// end_lane_at > 0 a second lane section starts there without the outermost lane, which ends (a dead end).
inline std::string straight_xodr(double length, int lanes, double end_lane_at = 0) {
  auto lane = [](int id, bool linked_on) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "<lane id=\"%d\" type=\"driving\"><link><predecessor id=\"%d\"/>%s</link>"
                  "<width sOffset=\"0\" a=\"3.5\" b=\"0\" c=\"0\" d=\"0\"/></lane>\n",
                  id, id, linked_on ? ("<successor id=\"" + std::to_string(id) + "\"/>").c_str() : "");
    return std::string(buf);
  };
  std::string lanes_text =
      "<lanes>\n<laneSection s=\"0\"><center><lane id=\"0\" type=\"none\"/></center><right>\n";
  for (int i = 1; i <= lanes; ++i) lanes_text.append(lane(-i, end_lane_at <= 0 || i < lanes));
  lanes_text.append("</right></laneSection>\n");
  if (end_lane_at > 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "<laneSection s=\"%.17g\"><center><lane id=\"0\" type=\"none\"/></center><right>\n",
                  end_lane_at);
    lanes_text.append(buf);
    for (int i = 1; i < lanes; ++i) lanes_text.append(lane(-i, true));
    lanes_text.append("</right></laneSection>\n");
  }
  lanes_text.append("</lanes>\n");
  return road::test::road_xml(length, road::test::geometry_xml(0, 0, 0, 0, length, "<line/>"), "",
                              lanes_text);
}

// A network with its graph and a simulation over it.
struct World {
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  std::unique_ptr<TrafficSim> sim;

  explicit World(const std::string& xodr, const TrafficConfig& config = {}) {
    if (const Status st = road::parse_xodr(xodr, "test.xodr", net); !st) {
      ADD_FAILURE() << st.message();
      return;
    }
    graph = std::make_unique<road::LaneGraph>(net);
    Result<std::unique_ptr<TrafficSim>> made = TrafficSim::create(net, *graph, config);
    if (!made) ADD_FAILURE() << made.message();
    sim = std::move(*made);
  }
  CarId spawn(int road, int lane, double s, double speed, VehicleType type = VehicleType::car) {
    const Result<CarId> id = sim->spawn(road::LanePosition{road, 0, lane, s}, type, speed);
    EXPECT_TRUE(id) << id.message();
    return *id;
  }
  CarState state(CarId id) const {
    CarState st;
    EXPECT_TRUE(sim->state(id, st));
    return st;
  }
};

// Vehicle parameters without driver variation (speed factor exactly 1), for analytic checks.
inline TrafficConfig exact_config() {
  TrafficConfig c;
  c.car.speed_factor_min = c.car.speed_factor_max = 1.0;
  c.van.speed_factor_min = c.van.speed_factor_max = 1.0;
  return c;
}

}  // namespace cw::traffic::test
