// Vehicle definitions (assets/vehicles/<name>.json): which model a vehicle uses and which of its glTF
// nodes are the body and the wheels, so physics can spin and steer the wheels, and, in its optional
// "physics" block, the vehicle's mass, dimensions, tyres, suspension, engine, gears, brakes and drag
// (physics/vehicle_params.hpp lists every field, its unit and its default). Adding a vehicle is a JSON file
// and a model, no code: vehicle_model() turns the definition into what physics::make_car() takes.
#pragma once

#include <string>
#include <vector>

#include <memory>

#include "clearway/assets/gltf.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/platform/status.hpp"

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
  std::string model;      // a path relative to the definition's folder, or else to the assets folder
  std::string body_node;  // glTF node of the body
  std::vector<WheelDef> wheels;
  // Filled from the "physics" block; its wheels follow `wheels` in order. Without the block the vehicle
  // can be drawn but not simulated.
  bool has_physics = false;
  physics::VehicleParams physics;
};

// Parses a definition. Errors name the file, the JSON path and what was expected, e.g.
// "sedan.json: /wheels/2/axle: expected \"front\" or \"rear\", got \"middle\"".
Status load_vehicle_def(const std::string& path, VehicleDef& out);

// The simulation model of a definition with a "physics" block (validated again, so a definition edited in
// code is checked too); a failure naming the definition otherwise.
Result<std::shared_ptr<const physics::CarModel>> vehicle_model(const VehicleDef& def);

// The definition file for `vehicle`: a path when it names a .json file or holds a '/', else the shipped
// `assets/vehicles/<vehicle>.json`.
std::string vehicle_def_path(const std::string& vehicle, const std::string& assets_dir);

// The model file of a definition read from `def_path`: `def.model` when absolute; else beside the
// definition when such a file exists there (a user's vehicle carries its own model), else under the assets
// folder (the shipped definitions name "vehicles/sedan.glb").
std::string vehicle_model_path(const VehicleDef& def, const std::string& def_path, const std::string& assets_dir);

// Checks that the nodes the definition names exist in `model`; the error names the missing node.
Status check_vehicle_nodes(const VehicleDef& def, const assets::Model& model);

}  // namespace cw::content
