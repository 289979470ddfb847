#include "vehicle_def.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "json_fields.hpp"

namespace cw::content {
using nlohmann::json;

bool load_vehicle_def(const std::string& path, VehicleDef& out, std::string& error) {
  JsonFields c(path);
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot open the vehicle definition";
    return false;
  }
  json j = json::parse(f, nullptr, false);
  if (j.is_discarded()) {
    error = path + ": not valid JSON";
    return false;
  }
  if (!j.is_object()) {
    error = path + ": /: expected an object";
    return false;
  }
  VehicleDef d;
  bool ok = c.string(j, "", "name", d.name, true) && c.string(j, "", "description", d.description, false) &&
            c.string(j, "", "model", d.model, true) && c.string(j, "", "body_node", d.body_node, true);
  if (ok) {
    const auto w = j.find("wheels");
    if (w == j.end() || !w->is_array()) {
      ok = c.fail("/wheels", "expected an array of wheels");
    } else if (w->size() < 2) {
      ok = c.fail("/wheels", "expected at least two wheels, got " + std::to_string(w->size()));
    } else {
      for (std::size_t i = 0; ok && i < w->size(); ++i) {
        const std::string p = "/wheels/" + std::to_string(i);
        const json& e = (*w)[i];
        if (!e.is_object()) {
          ok = c.fail(p, "expected an object");
          break;
        }
        WheelDef wheel;
        ok = c.string(e, p, "node", wheel.node, true) &&
             c.choice(e, p, "axle", "front", "rear", wheel.front) &&
             c.choice(e, p, "side", "left", "right", wheel.left) &&
             c.boolean(e, p, "steered", wheel.steered) && c.boolean(e, p, "driven", wheel.driven);
        if (ok) d.wheels.push_back(wheel);
      }
    }
  }
  if (!ok) {
    error = c.error();
    return false;
  }
  out = std::move(d);
  return true;
}

bool check_vehicle_nodes(const VehicleDef& def, const assets::Model& model, std::string& error) {
  if (model.find_node(def.body_node) < 0) {
    error = def.name + ": body node '" + def.body_node + "' is not in " + model.source;
    return false;
  }
  for (const WheelDef& w : def.wheels) {
    if (model.find_node(w.node) < 0) {
      error = def.name + ": wheel node '" + w.node + "' is not in " + model.source;
      return false;
    }
  }
  return true;
}

}  // namespace cw::content
