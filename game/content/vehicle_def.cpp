#include "vehicle_def.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace cw::content {
namespace {

using nlohmann::json;

struct Ctx {
  std::string file;
  std::string error;
  bool fail(const std::string& path, const std::string& what) {
    error = file + ": " + path + ": " + what;
    return false;
  }
};

bool get_string(Ctx& c, const json& j, const std::string& path, const char* key, std::string& out,
                bool required) {
  const auto it = j.find(key);
  if (it == j.end()) return required ? c.fail(path + "/" + key, "missing; expected a string") : true;
  if (!it->is_string())
    return c.fail(path + "/" + key, std::string("expected a string, got ") + it->type_name());
  out = it->get<std::string>();
  if (required && out.empty()) return c.fail(path + "/" + key, "expected a non-empty string");
  return true;
}

bool get_bool(Ctx& c, const json& j, const std::string& path, const char* key, bool& out) {
  const auto it = j.find(key);
  if (it == j.end()) return true;
  if (!it->is_boolean())
    return c.fail(path + "/" + key, std::string("expected true or false, got ") + it->type_name());
  out = it->get<bool>();
  return true;
}

bool get_choice(Ctx& c, const json& j, const std::string& path, const char* key, const char* a, const char* b,
                bool& is_a) {
  std::string v;
  if (!get_string(c, j, path, key, v, true)) return false;
  if (v != a && v != b)
    return c.fail(path + "/" + key,
                  std::string("expected \"") + a + "\" or \"" + b + "\", got \"" + v + "\"");
  is_a = v == a;
  return true;
}

}  // namespace

bool load_vehicle_def(const std::string& path, VehicleDef& out, std::string& error) {
  Ctx c{path, {}};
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
  bool ok = get_string(c, j, "", "name", d.name, true) &&
            get_string(c, j, "", "description", d.description, false) &&
            get_string(c, j, "", "model", d.model, true) &&
            get_string(c, j, "", "body_node", d.body_node, true);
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
        ok = get_string(c, e, p, "node", wheel.node, true) &&
             get_choice(c, e, p, "axle", "front", "rear", wheel.front) &&
             get_choice(c, e, p, "side", "left", "right", wheel.left) &&
             get_bool(c, e, p, "steered", wheel.steered) && get_bool(c, e, p, "driven", wheel.driven);
        if (ok) d.wheels.push_back(wheel);
      }
    }
  }
  if (!ok) {
    error = c.error;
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
