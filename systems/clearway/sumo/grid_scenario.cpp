#include "clearway/sumo/grid_scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <pugixml.hpp>
#include <utility>
#include <vector>

#include "clearway/platform/process.hpp"
#include "clearway/sumo/server.hpp"

namespace cw::sumo {

Status make_grid_scenario(const std::string& dir, int vehicles, GridScenario& out) {
  namespace fs = std::filesystem;
  if (vehicles < 1) {
    return {Errc::bad_value, "a scenario needs at least one vehicle"};
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return {Errc::bad_file, "cannot create " + dir + ": " + ec.message()};
  }
  const int blocks = static_cast<int>(std::ceil(std::sqrt(vehicles / 80.0)));
  const int k = std::max(2, blocks + 1);
  const double block = 500.0;
  ensure_sumo_home();
  const platform::ProcessResult r = platform::run_process(
      {"netgenerate", "--grid", "--grid.number", std::to_string(k), "--grid.length", "500", "--default.lanenumber",
       "2", "--default.speed", "13.89", "--no-turnarounds", "true", "--no-warnings", "true", "-o", "grid.net.xml"},
      dir, (fs::path(dir) / "netgenerate.log").string(), (fs::path(dir) / "netgenerate.out").string());
  if (!r.ok()) {
    return {Errc::bad_file, "netgenerate: " + r.error + " (see " + (fs::path(dir) / "netgenerate.log").string() + ")"};
  }
  // Junctions by grid place (x, y in blocks), edges by their two ends.
  pugi::xml_document net;
  const std::string net_path = (fs::path(dir) / "grid.net.xml").string();
  if (const pugi::xml_parse_result p = net.load_file(net_path.c_str()); !p) {
    return {Errc::bad_file, net_path + ": " + p.description()};
  }
  std::map<std::pair<int, int>, std::string> junction;
  for (const pugi::xml_node j : net.child("net").children("junction")) {
    const std::string id = j.attribute("id").value();
    if (id.empty() || id[0] == ':') continue;
    junction[{static_cast<int>(std::lround(j.attribute("x").as_double() / block)),
              static_cast<int>(std::lround(j.attribute("y").as_double() / block))}] = id;
  }
  std::map<std::pair<std::string, std::string>, std::string> edge;
  for (const pugi::xml_node e : net.child("net").children("edge")) {
    if (e.attribute("function")) continue;  // internal
    edge[{e.attribute("from").value(), e.attribute("to").value()}] = e.attribute("id").value();
  }
  auto find = [&](int x0, int y0, int x1, int y1) -> std::string {
    const auto a = junction.find({x0, y0}), b = junction.find({x1, y1});
    if (a == junction.end() || b == junction.end()) return {};
    const auto it = edge.find({a->second, b->second});
    return it == edge.end() ? std::string() : it->second;
  };
  std::ofstream rou(fs::path(dir) / "grid.rou.xml");
  rou << "<routes>\n  <vType id=\"car\" vClass=\"passenger\" length=\"4.6\"/>\n";
  std::vector<std::string> routes;
  for (int x = 0; x + 1 < k; ++x) {
    for (int y = 0; y + 1 < k; ++y) {
      // Clockwise round the block whose lower-left junction is (x, y): north, east, south, west.
      const std::string loop[4] = {find(x, y, x, y + 1), find(x, y + 1, x + 1, y + 1), find(x + 1, y + 1, x + 1, y),
                                   find(x + 1, y, x, y)};
      if (loop[0].empty() || loop[1].empty() || loop[2].empty() || loop[3].empty()) {
        return {Errc::bad_format,
                net_path + ": no street round block (" + std::to_string(x) + ", " + std::to_string(y) + ")"};
      }
      for (int r0 = 0; r0 < 4; ++r0) {  // each of its four streets starts a route
        const std::string id = "b" + std::to_string(x) + "_" + std::to_string(y) + "_" + std::to_string(r0);
        rou << "  <route id=\"" << id << "\" edges=\"" << loop[r0] << ' ' << loop[(r0 + 1) % 4] << ' '
            << loop[(r0 + 2) % 4] << ' ' << loop[(r0 + 3) % 4] << "\" repeat=\"200\"/>\n";
        routes.push_back(id);
      }
    }
  }
  for (int v = 0; v < vehicles; ++v)
    rou << "  <vehicle id=\"v" << v << "\" type=\"car\" route=\"" << routes[static_cast<std::size_t>(v) % routes.size()]
        << "\" depart=\"0\" departPos=\"random_free\" departLane=\"random\"/>\n";
  rou << "</routes>\n";
  std::ofstream cfg(fs::path(dir) / "grid.sumocfg");
  cfg << "<configuration><input><net-file value=\"grid.net.xml\"/><route-files value=\"grid.rou.xml\"/></input>"
         "<time><step-length value=\"0.1\"/></time><report><no-step-log value=\"true\"/><no-warnings value=\"true\"/>"
         "<duration-log.disable value=\"true\"/></report></configuration>\n";
  if (!rou || !cfg) {
    return {Errc::bad_file, "cannot write the scenario into " + dir};
  }
  out.config = (fs::path(dir) / "grid.sumocfg").string();
  out.junctions_per_side = k;
  out.block_m = block;
  // Beside the centre junction, on a street (not in the junction): half a block east of it.
  out.centre_x = (k / 2) * block + 0.5 * block;
  out.centre_y = (k / 2) * block - 1.6;
  return Status::ok();
}

}  // namespace cw::sumo
