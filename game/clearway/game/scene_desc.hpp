// A scene file (assets/scenes/<name>.json) and where the shipped ones are: what RoadScene::create builds
// from. Parsing checks every field and names the file, the JSON path and what was expected.
#pragma once

#include <cstdint>
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/platform/status.hpp"

namespace cw::game {

// What a scene file says (assets/scenes/<name>.json). Units: m, km/h, hours.
struct SceneDesc {
  std::string name;
  std::string description;
  std::string road;  // .xodr, relative to the assets folder or absolute
  // A SUMO configuration (.sumocfg) for this road, relative to the assets folder or absolute: what
  // `--traffic sumo` runs when no --sumo-config is given. Empty: none.
  std::string sumo;
  bool terrain = true;
  std::uint32_t terrain_seed = 1;
  double terrain_amplitude_m = 12.0;
  double terrain_wavelength_m = 300.0;
  double cars_per_km_per_lane = 20.0;
  double van_fraction = 0.3;
  double truck_fraction = 0.0;  // van_fraction + truck_fraction ≤ 1
  double traffic_radius_m = 2000.0;
  std::uint32_t traffic_seed = 1;
  std::string spawn_road;  // road id; empty: the first road with a driving lane
  double spawn_s_m = 0.0;
  int spawn_lane = -1;
  double spawn_speed_kmh = 80.0;
  double time_of_day_h = 12.0;
  double fog_m = 1200.0;
  std::vector<std::string> systems;  // the systems the scene needs (traffic, spatial, visibility, render)
  // Whether the scene needs `system`: a scene without a list needs them all.
  bool wants(std::string_view system) const {
    return systems.empty() || std::find(systems.begin(), systems.end(), system) != systems.end();
  }
  // Rows of props beside every road outside junctions: a building, tree or noise_barrier every
  // `spacing_m` along s, `setback_m` beyond the outermost lane edge on both sides. Props that would
  // stand within 3 m of any road's lanes are left out.
  struct PropRow {
    std::string kind;
    double spacing_m = 30.0;
    double setback_m = 12.0;
  };
  std::vector<PropRow> props;
  // A timed course along one road ("laps" in the scene file): from start_s_m to finish_s_m in the
  // direction of travel of `lane`, with `checkpoints` gates evenly between. After the finish the car is
  // put back at the spawn point for the next lap.
  struct Laps {
    bool enabled = false;
    std::string road;
    int lane = -1;
    double start_s_m = 0.0, finish_s_m = 0.0;
    int checkpoints = 0;
  };
  Laps laps;
};

// Reads and validates a scene file. Errors name the file, the JSON path and what was expected.
Status load_scene_desc(const std::string& path, SceneDesc& out);

// The folder holding scenes/, roads/ and vehicles/: the one set_assets_dir() named, else assets/ beside
// the executable, else ../share/clearway from it (an installed program), else $CLEARWAY_ASSETS, else the
// install prefix's share/clearway, else the source tree's assets/.
std::string assets_dir();
// A program of its own that links the installed package names the assets here (the package config's
// clearway_ASSETS_DIR); empty returns to the search above.
void set_assets_dir(std::string dir);

// Resolves --scene NAME (a shipped scene) or a path to a .json file, or builds a default description
// for a bare .xodr file.
Status resolve_scene(const std::string& scene_or_file, SceneDesc& out);

}  // namespace cw::game
