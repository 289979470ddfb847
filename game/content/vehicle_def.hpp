// Vehicle definitions (assets/vehicles/<name>.json): which model a vehicle uses and which of its glTF
// nodes are the body and the wheels, so physics can spin and steer the wheels, and, in its optional
// "physics" block, the vehicle's mass, dimensions, tyres, suspension, engine, gears, brakes and drag
// (physics/vehicle_params.hpp lists every field, its unit and its default). Adding a vehicle is a JSON file
// and a model, no code: vehicle_model() turns the definition into what physics::make_car() takes.
#pragma once

#include <string>
#include <vector>

#include <memory>

#include "assets/gltf.hpp"
#include "physics/components.hpp"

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
  // Filled from the "physics" block; its wheels follow `wheels` in order. Without the block the vehicle
  // can be drawn but not simulated.
  bool has_physics = false;
  physics::VehicleParams physics;
};

// Parses a definition. Errors name the file, the JSON path and what was expected, e.g.
// "sedan.json: /wheels/2/axle: expected \"front\" or \"rear\", got \"middle\"".
bool load_vehicle_def(const std::string& path, VehicleDef& out, std::string& error);

// The simulation model of a definition with a "physics" block (validated again, so a definition edited in
// code is checked too); null with `error` set otherwise.
std::shared_ptr<const physics::CarModel> vehicle_model(const VehicleDef& def, std::string& error);

// Checks that the nodes the definition names exist in `model`; the error names the missing node.
bool check_vehicle_nodes(const VehicleDef& def, const assets::Model& model, std::string& error);

}  // namespace cw::content
