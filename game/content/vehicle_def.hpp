// Vehicle definitions (assets/vehicles/<name>.json): which model a vehicle uses and which of its glTF
// nodes are the body and the wheels, so physics can spin and steer the wheels. Adding a vehicle is a
// JSON file and a model, no code. The physics issue extends this file with mass, tyres and drivetrain.
#pragma once

#include <string>
#include <vector>

#include "assets/gltf.hpp"

namespace cw::content {

struct WheelDef {
  std::string node;
  bool front = true;
  bool left = true;
  bool steered = false;
  bool driven = false;
};

struct VehicleDef {
  std::string name;
  std::string description;
  std::string model;      // path relative to the assets folder, e.g. "vehicles/sedan.glb"
  std::string body_node;  // glTF node of the body
  std::vector<WheelDef> wheels;
};

// Parses a definition. Errors name the file, the JSON path and what was expected, e.g.
// "sedan.json: /wheels/2/axle: expected \"front\" or \"rear\", got \"middle\"".
bool load_vehicle_def(const std::string& path, VehicleDef& out, std::string& error);

// Checks that the nodes the definition names exist in `model`; the error names the missing node.
bool check_vehicle_nodes(const VehicleDef& def, const assets::Model& model, std::string& error);

}  // namespace cw::content
