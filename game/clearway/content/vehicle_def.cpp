#include "clearway/content/vehicle_def.hpp"

#include <filesystem>
#include <numbers>
#include <nlohmann/json.hpp>

#include "clearway/content/json_fields.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/platform/json_text.hpp"

namespace cw::content {
using nlohmann::json;

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// An optional [x, y, z] of numbers in [lo, hi]; `required` makes its absence an error.
bool vec3(JsonFields& c, const json& j, const std::string& path, const char* key, double lo, double hi,
          glm::dvec3& out, bool required) {
  const auto it = j.find(key);
  const std::string p = path + "/" + key;
  if (it == j.end()) return required ? c.fail(p, "missing; expected [x, y, z] in metres") : true;
  if (!it->is_array() || it->size() != 3) return c.fail(p, "expected an array of three numbers [x, y, z]");
  for (std::size_t k = 0; k < 3; ++k) {
    const json& v = (*it)[k];
    if (!v.is_number())
      return c.fail(p + "/" + std::to_string(k), std::string("expected a number, got ") + v.type_name());
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi))
      return c.fail(p + "/" + std::to_string(k),
                    "expected a number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                        std::to_string(x),
                    Errc::bad_value);
    out[static_cast<int>(k)] = x;
  }
  return true;
}

bool required_number(JsonFields& c, const json& j, const std::string& path, const char* key, double lo,
                     double hi, double& out) {
  if (j.find(key) == j.end()) return c.fail(path + "/" + key, "missing; expected a number");
  return c.number(j, path, key, lo, hi, out);
}

bool magic_formula(JsonFields& c, const json& tyre, const std::string& path, const char* key,
                   physics::MagicFormula& mf) {
  const json* o = nullptr;
  if (!c.object(tyre, path, key, o)) return false;
  if (!o) return true;
  const std::string p = path + "/" + key;
  return c.number(*o, p, "B", 0.1, 1000, mf.B) && c.number(*o, p, "C", 1.0, 1.99, mf.C) &&
         c.number(*o, p, "E", -10, 0.99, mf.E);
}

bool tyre(JsonFields& c, const json& j, const std::string& path, physics::TyreParams& t) {
  const json* o = nullptr;
  if (!c.object(j, path, "tyre", o)) return false;
  if (!o) return true;
  const std::string p = path + "/tyre";
  return c.number(*o, p, "radius", 0.05, 5, t.radius) && c.number(*o, p, "inertia", 0.01, 1e4, t.inertia) &&
         c.number(*o, p, "mu", 0, 5, t.mu) && magic_formula(c, *o, p, "longitudinal", t.lon) &&
         magic_formula(c, *o, p, "lateral", t.lat) &&
         c.number(*o, p, "carcass_longitudinal", 1e3, 1e9, t.carcass_lon) &&
         c.number(*o, p, "carcass_lateral", 1e3, 1e9, t.carcass_lat) &&
         c.number(*o, p, "carcass_damping", 0, 1e6, t.carcass_damping) &&
         c.number(*o, p, "pneumatic_trail", 0, 1, t.pneumatic_trail) &&
         c.number(*o, p, "rolling_resistance", 0, 0.5, t.rolling_resistance);
}

bool suspension(JsonFields& c, const json& j, const std::string& path, physics::SuspensionParams& s) {
  const json* o = nullptr;
  if (!c.object(j, path, "suspension", o)) return false;
  if (!o) return true;
  const std::string p = path + "/suspension";
  return c.number(*o, p, "stiffness", 100, 1e8, s.stiffness) &&
         c.number(*o, p, "damping", 0, 1e7, s.damping) && c.number(*o, p, "bump", 0.001, 2, s.bump) &&
         c.number(*o, p, "droop", 0.001, 2, s.droop) && c.number(*o, p, "bump_stop", 0, 1e9, s.bump_stop);
}

// The "physics" block; `wheels` is the JSON wheel array (for each wheel's position and overrides).
bool physics_block(JsonFields& c, const json& j, const json& wheels, VehicleDef& d) {
  physics::VehicleParams& p = d.physics;
  const std::string root = "/physics";
  if (!(required_number(c, j, root, "mass", 1, 1e6, p.mass) &&
        vec3(c, j, root, "dimensions", 0.05, 100, p.dimensions, true) &&
        vec3(c, j, root, "inertia", 0, 1e8, p.inertia, false) &&
        vec3(c, j, root, "centre_of_mass", -50, 50, p.centre_of_mass, true)))
    return false;
  p.box_centre = glm::dvec3(0.0, 0.5 * p.dimensions.y, 0.0);
  double cd = 0.3, area = 2.2;
  if (!(vec3(c, j, root, "box_centre", -50, 50, p.box_centre, false) &&
        c.number(j, root, "drag_coefficient", 0, 5, cd) && c.number(j, root, "frontal_area", 0, 100, area) &&
        c.number(j, root, "air_density", 0, 10, p.air_density)))
    return false;
  p.drag_area = cd * area;
  physics::TyreParams tyre_all;
  physics::SuspensionParams suspension_all;
  if (!tyre(c, j, root, tyre_all) || !suspension(c, j, root, suspension_all)) return false;
  p.wheels.clear();
  for (std::size_t i = 0; i < d.wheels.size(); ++i) {
    const json& e = wheels[i];
    const std::string wp = "/wheels/" + std::to_string(i);
    physics::WheelParams w;
    w.tyre = tyre_all;
    w.suspension = suspension_all;
    w.front = d.wheels[i].front;
    w.left = d.wheels[i].left;
    w.steered = d.wheels[i].steered;
    w.driven = d.wheels[i].driven;
    w.handbrake = !w.front;
    if (!(vec3(c, e, wp, "position", -50, 50, w.position, true) &&
          c.boolean(e, wp, "handbrake", w.handbrake) && tyre(c, e, wp, w.tyre) &&
          suspension(c, e, wp, w.suspension)))
      return false;
    p.wheels.push_back(w);
  }
  const json* o = nullptr;
  if (!c.object(j, root, "engine", o)) return false;
  if (o) {
    const std::string ep = root + "/engine";
    if (!(c.number(*o, ep, "idle_rpm", 100, 1e5, p.engine.idle_rpm) &&
          c.number(*o, ep, "redline_rpm", 100, 1e5, p.engine.redline_rpm) &&
          c.number(*o, ep, "braking_torque", 0, 1e5, p.engine.braking_torque) &&
          c.number(*o, ep, "inertia", 0.001, 100, p.engine.inertia)))
      return false;
    const auto curve = o->find("torque_curve");
    if (curve != o->end()) {
      const std::string cp = ep + "/torque_curve";
      if (!curve->is_array() || curve->size() < 2)
        return c.fail(cp, "expected an array of at least two [rpm, N·m] pairs");
      p.engine.torque_curve.clear();
      for (std::size_t i = 0; i < curve->size(); ++i) {
        const json& pt = (*curve)[i];
        const std::string pp = cp + "/" + std::to_string(i);
        if (!pt.is_array() || pt.size() != 2 || !pt[0].is_number() || !pt[1].is_number())
          return c.fail(pp, "expected [rpm, N·m], two numbers");
        const double rpm = pt[0].get<double>(), nm = pt[1].get<double>();
        if (!(rpm > 0 && rpm < 1e5) || !(nm >= 0 && nm < 1e5))
          return c.fail(pp, "expected rpm in (0, 100000) and torque in [0, 100000) N·m", Errc::bad_value);
        if (i > 0 && rpm <= p.engine.torque_curve.back().first)
          return c.fail(pp, "expected rpm rising along the curve", Errc::bad_value);
        p.engine.torque_curve.emplace_back(rpm, nm);
      }
    }
  }
  if (!c.object(j, root, "gearbox", o)) return false;
  if (o) {
    const std::string gp = root + "/gearbox";
    if (!(c.number(*o, gp, "reverse", 0.1, 100, p.gearbox.reverse) &&
          c.number(*o, gp, "final_drive", 0.1, 100, p.gearbox.final_drive) &&
          c.number(*o, gp, "efficiency", 0.01, 1, p.gearbox.efficiency) &&
          c.boolean(*o, gp, "automatic", p.gearbox.automatic) &&
          c.number(*o, gp, "upshift_rpm", 100, 1e5, p.gearbox.upshift_rpm) &&
          c.number(*o, gp, "downshift_rpm", 100, 1e5, p.gearbox.downshift_rpm) &&
          c.number(*o, gp, "shift_time", 0, 5, p.gearbox.shift_time)))
      return false;
    const auto ratios = o->find("ratios");
    if (ratios != o->end()) {
      if (!ratios->is_array() || ratios->empty())
        return c.fail(gp + "/ratios", "expected an array of forward gear ratios");
      p.gearbox.ratios.clear();
      for (std::size_t i = 0; i < ratios->size(); ++i) {
        const json& r = (*ratios)[i];
        if (!r.is_number() || !(r.get<double>() > 0 && r.get<double>() < 100))
          return c.fail(gp + "/ratios/" + std::to_string(i), "expected a ratio > 0 and < 100");
        p.gearbox.ratios.push_back(r.get<double>());
      }
    }
  }
  if (!c.object(j, root, "brakes", o)) return false;
  if (o) {
    const std::string bp = root + "/brakes";
    if (!(c.number(*o, bp, "max_torque", 0, 1e6, p.brakes.max_torque) &&
          c.number(*o, bp, "front_bias", 0, 1, p.brakes.front_bias) &&
          c.number(*o, bp, "handbrake_torque", 0, 1e6, p.brakes.handbrake_torque) &&
          c.boolean(*o, bp, "abs", p.brakes.abs) && c.number(*o, bp, "abs_slip", 0.01, 1, p.brakes.abs_slip)))
      return false;
  }
  if (!c.object(j, root, "steering", o)) return false;
  if (o) {
    const std::string sp = root + "/steering";
    double lock = p.steering.max_wheel_angle / kDegree, rate = p.steering.rate / kDegree;
    if (!(c.number(*o, sp, "ratio", 1, 100, p.steering.ratio) &&
          c.number(*o, sp, "max_wheel_angle_deg", 1, 70, lock) &&
          c.number(*o, sp, "rate_deg_per_s", 1, 5000, rate)))
      return false;
    p.steering.max_wheel_angle = lock * kDegree;
    p.steering.rate = rate * kDegree;
  }
  p.name = d.name;
  // What the ranges above cannot see: wheels on one line, no driven wheel, the centre of mass outside the
  // wheels, idle above the redline.
  if (const auto model = physics::build_car_model(p); !model)
    return c.fail(root, model.message(), model.code());
  return true;
}

}  // namespace

Status load_vehicle_def(const std::string& path, VehicleDef& out) {
  JsonFields c(path);
  json j;
  if (Status st = platform::read_json_file(path, j, "cannot open the vehicle definition"); !st) return st;
  if (!j.is_object()) return {Errc::bad_format, path + ": /: expected an object"};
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
  if (ok) {
    const json* phys = nullptr;
    ok = c.object(j, "", "physics", phys);
    if (ok && phys) {
      d.has_physics = true;
      ok = physics_block(c, *phys, j["wheels"], d);
    }
  }
  if (!ok) return c.status();
  out = std::move(d);
  return Status::ok();
}

Result<std::shared_ptr<const physics::CarModel>> vehicle_model(const VehicleDef& def) {
  if (!def.has_physics)
    return Status(Errc::bad_format, def.name + ": the definition has no \"physics\" block");
  auto model = physics::build_car_model(def.physics);
  if (!model) return Status(model.code(), def.name + ": " + model.message());
  return model;
}

Status check_vehicle_nodes(const VehicleDef& def, const assets::Model& model) {
  if (model.find_node(def.body_node) < 0)
    return {Errc::bad_format, def.name + ": body node '" + def.body_node + "' is not in " + model.source};
  for (const WheelDef& w : def.wheels) {
    if (model.find_node(w.node) < 0)
      return {Errc::bad_format, def.name + ": wheel node '" + w.node + "' is not in " + model.source};
  }
  return Status::ok();
}

std::string vehicle_def_path(const std::string& vehicle, const std::string& assets_dir) {
  const std::filesystem::path v(vehicle);
  if (v.extension() == ".json" || vehicle.find('/') != std::string::npos) return vehicle;
  return (std::filesystem::path(assets_dir) / "vehicles" / (vehicle + ".json")).string();
}

std::string vehicle_model_path(const VehicleDef& def, const std::string& def_path, const std::string& assets_dir) {
  const std::filesystem::path m(def.model);
  if (m.is_absolute()) return m.string();
  std::error_code ec;
  const std::filesystem::path beside = std::filesystem::path(def_path).parent_path() / m;
  if (std::filesystem::is_regular_file(beside, ec)) return beside.string();
  return (std::filesystem::path(assets_dir) / m).string();
}

}  // namespace cw::content
