// A generated SUMO scenario of a given size, for `clearway bench traffic --backend sumo`: a square grid of
// two-lane streets (netgenerate, 500 m blocks, 50 km/h) holding `vehicles` vehicles at about 20 per km
// and lane, each circling one block clockwise (right turns only, so the junctions never lock), all
// entering at t = 0 at random free places. K × K junctions with (K − 1)² = vehicles / 80 blocks: a block's
// loop is 2 km of two lanes, 80 vehicles at 20 per km and lane.
#pragma once

#include <string>

#include "clearway/platform/status.hpp"

namespace cw::sumo {

struct GridScenario {
  std::string config;     // the .sumocfg
  int junctions_per_side = 0;
  double block_m = 500.0;
  double centre_x = 0, centre_y = 0;  // the grid's centre, network frame (m): where a bench puts its ego
};

// Writes the network, routes and configuration into `dir` (created). Errc::bad_value for fewer than one
// vehicle; bad_file when netgenerate is missing or fails, or a file cannot be made, read or written; the
// message names the file.
Status make_grid_scenario(const std::string& dir, int vehicles, GridScenario& out);

}  // namespace cw::sumo
