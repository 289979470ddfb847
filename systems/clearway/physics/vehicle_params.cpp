#include "clearway/physics/vehicle_params.hpp"

#include <cmath>
#include <cstdio>

namespace cw::physics {
namespace {

struct Checker {
  std::string& error;
  bool ok = true;
  bool range(const std::string& field, double v, double lo, double hi) {
    if (!ok) return false;
    if (std::isfinite(v) && v >= lo && v <= hi) return true;
    char buf[160];
    std::snprintf(buf, sizeof buf, ": expected a number from %g to %g, got %g", lo, hi, v);
    error = field;
    error.append(buf);
    return ok = false;
  }
  bool positive(const std::string& field, double v, double hi = 1e12) {
    if (!ok) return false;
    if (std::isfinite(v) && v > 0 && v <= hi) return true;
    char buf[160];
    std::snprintf(buf, sizeof buf, ": expected a number > 0 and at most %g, got %g", hi, v);
    error = field;
    error.append(buf);
    return ok = false;
  }
  bool fail(const std::string& field, const char* what) {
    if (!ok) return false;
    error = field;
    error.append(": ").append(what);
    return ok = false;
  }
};

std::string at(const char* a, std::size_t i, const char* b) {
  std::string s(a);
  s.append("[").append(std::to_string(i)).append("].").append(b);
  return s;
}

}  // namespace

VehicleParams passenger_car() {
  VehicleParams p;
  p.name = "passenger_car";
  const double x = 0.775, zf = 1.35, y = 0.32;
  const glm::dvec3 pos[4] = {{x, y, zf}, {-x, y, zf}, {x, y, -zf}, {-x, y, -zf}};
  for (int i = 0; i < 4; ++i) {
    WheelParams w;
    w.position = pos[i];
    w.front = i < 2;
    w.left = i % 2 == 0;
    w.steered = w.front;
    w.driven = w.front;
    w.handbrake = !w.front;
    p.wheels.push_back(w);
  }
  return p;
}

Status validate(const VehicleParams& p) {
  std::string error;
  Checker c{error};
  c.positive("mass", p.mass, 1e6);
  for (int a = 0; a < 3; ++a) {
    c.range("inertia", p.inertia[a], 0, 1e8);
    c.positive("dimensions", p.dimensions[a], 100);
    c.range("centre_of_mass", p.centre_of_mass[a], -50, 50);
    c.range("box_centre", p.box_centre[a], -50, 50);
  }
  c.range("drag_area", p.drag_area, 0, 100);
  c.range("air_density", p.air_density, 0, 10);
  if (p.wheels.size() < 3 || p.wheels.size() > static_cast<std::size_t>(kMaxWheels))
    c.fail("wheels", "expected 3 to 8 wheels");
  bool any_driven = false;
  for (std::size_t i = 0; i < p.wheels.size() && c.ok; ++i) {
    const WheelParams& w = p.wheels[i];
    any_driven = any_driven || w.driven;
    for (int a = 0; a < 3; ++a) c.range(at("wheels", i, "position"), w.position[a], -50, 50);
    c.positive(at("wheels", i, "suspension.stiffness"), w.suspension.stiffness);
    c.range(at("wheels", i, "suspension.damping"), w.suspension.damping, 0, 1e7);
    c.positive(at("wheels", i, "suspension.bump"), w.suspension.bump, 2);
    c.positive(at("wheels", i, "suspension.droop"), w.suspension.droop, 2);
    c.range(at("wheels", i, "suspension.bump_stop"), w.suspension.bump_stop, 0, 1e9);
    const TyreParams& t = w.tyre;
    c.positive(at("wheels", i, "tyre.radius"), t.radius, 5);
    c.positive(at("wheels", i, "tyre.inertia"), t.inertia, 1e4);
    c.range(at("wheels", i, "tyre.mu"), t.mu, 0, 5);
    c.positive(at("wheels", i, "tyre.longitudinal.B"), t.lon.B, 1000);
    c.range(at("wheels", i, "tyre.longitudinal.C"), t.lon.C, 1.0, 1.99);
    c.range(at("wheels", i, "tyre.longitudinal.E"), t.lon.E, -10, 0.99);
    c.positive(at("wheels", i, "tyre.lateral.B"), t.lat.B, 1000);
    c.range(at("wheels", i, "tyre.lateral.C"), t.lat.C, 1.0, 1.99);
    c.range(at("wheels", i, "tyre.lateral.E"), t.lat.E, -10, 0.99);
    c.positive(at("wheels", i, "tyre.carcass_longitudinal"), t.carcass_lon);
    c.positive(at("wheels", i, "tyre.carcass_lateral"), t.carcass_lat);
    c.range(at("wheels", i, "tyre.carcass_damping"), t.carcass_damping, 0, 1e6);
    c.range(at("wheels", i, "tyre.pneumatic_trail"), t.pneumatic_trail, 0, 1);
    c.range(at("wheels", i, "tyre.rolling_resistance"), t.rolling_resistance, 0, 0.5);
  }
  if (c.ok) {
    // The static loads need three wheels not on one line (plan view, x and z).
    const glm::dvec3 a = p.wheels[0].position;
    double area = 0;
    for (std::size_t i = 1; i < p.wheels.size(); ++i)
      for (std::size_t j = i + 1; j < p.wheels.size(); ++j) {
        const glm::dvec3 u = p.wheels[i].position - a, v = p.wheels[j].position - a;
        area = std::max(area, std::abs(u.x * v.z - u.z * v.x));
      }
    if (area < 1e-3) c.fail("wheels", "expected wheel positions not all on one line");
  }
  if (c.ok && !any_driven) c.fail("wheels", "expected at least one driven wheel");
  const EngineParams& e = p.engine;
  if (c.ok && e.torque_curve.size() < 2)
    c.fail("engine.torque_curve", "expected at least two [rpm, N·m] points");
  for (std::size_t i = 0; i < e.torque_curve.size() && c.ok; ++i) {
    c.positive(at("engine.torque_curve", i, "rpm"), e.torque_curve[i].first, 1e5);
    c.range(at("engine.torque_curve", i, "torque"), e.torque_curve[i].second, 0, 1e5);
    if (c.ok && i > 0 && e.torque_curve[i].first <= e.torque_curve[i - 1].first)
      c.fail(at("engine.torque_curve", i, "rpm"), "expected rpm rising along the curve");
  }
  c.positive("engine.idle_rpm", e.idle_rpm, 1e5);
  c.positive("engine.redline_rpm", e.redline_rpm, 1e5);
  if (c.ok && e.redline_rpm <= e.idle_rpm) c.fail("engine.redline_rpm", "expected above idle_rpm");
  c.range("engine.braking_torque", e.braking_torque, 0, 1e5);
  c.positive("engine.inertia", e.inertia, 100);
  const GearboxParams& g = p.gearbox;
  if (c.ok && g.ratios.empty()) c.fail("gearbox.ratios", "expected at least one forward gear");
  for (std::size_t i = 0; i < g.ratios.size() && c.ok; ++i)
    c.positive(at("gearbox.ratios", i, ""), g.ratios[i], 100);
  c.positive("gearbox.reverse", g.reverse, 100);
  c.positive("gearbox.final_drive", g.final_drive, 100);
  c.range("gearbox.efficiency", g.efficiency, 0.01, 1);
  c.positive("gearbox.upshift_rpm", g.upshift_rpm, 1e5);
  c.positive("gearbox.downshift_rpm", g.downshift_rpm, 1e5);
  if (c.ok && g.downshift_rpm >= g.upshift_rpm) c.fail("gearbox.downshift_rpm", "expected below upshift_rpm");
  c.range("gearbox.shift_time", g.shift_time, 0, 5);
  c.range("brakes.max_torque", p.brakes.max_torque, 0, 1e6);
  c.range("brakes.front_bias", p.brakes.front_bias, 0, 1);
  c.range("brakes.handbrake_torque", p.brakes.handbrake_torque, 0, 1e6);
  c.range("brakes.abs_slip", p.brakes.abs_slip, 0.01, 1);
  c.positive("steering.ratio", p.steering.ratio, 100);
  c.range("steering.max_wheel_angle", p.steering.max_wheel_angle, 0, 1.2);
  c.positive("steering.rate", p.steering.rate, 100);
  if (c.ok) return Status::ok();
  return {Errc::bad_value, std::move(error)};
}

}  // namespace cw::physics
