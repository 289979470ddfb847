// The physical description of one vehicle: what assets/vehicles/<name>.json holds in its "physics" block
// (game/clearway/content/vehicle_def.cpp fills it, with errors naming the file and JSON path).
//
// Body frame (the glTF model's): metres, +x left, +y up, +z forward, origin on the ground under the model.
// Wheel positions are the wheel centres at static ride height, i.e. where the model draws them: each
// spring is preloaded with its share of the static weight, so a car at rest sits exactly as modelled.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

#include "clearway/physics/pacejka.hpp"
#include "clearway/platform/status.hpp"

namespace cw::physics {

inline constexpr int kMaxWheels = 8;

struct TyreParams {
  double radius = 0.32;  // m
  double inertia = 1.2;  // kg·m², wheel and tyre about the axle
  double mu = 1.0;       // peak friction coefficient on a μ = 1 surface (D = μ μ_surface Fz)
  MagicFormula lon{12.0, 1.65, 0.1};
  MagicFormula lat{12.0, 1.55, 0.04};
  // Carcass stiffness (N/m): with the slip stiffness it sets the relaxation length σ = (∂F/∂slip) / k
  // (Pacejka 2006, §7.2), about 0.15 m longitudinally and 0.4 m laterally for a passenger tyre at 4 kN.
  double carcass_lon = 5.0e5;
  double carcass_lat = 1.8e5;
  double carcass_damping = 3000.0;    // N·s/m, acts below ~2 m/s where the relaxation gives no damping
  double pneumatic_trail = 0.035;     // m at zero slip; the aligning torque is −trail · Fy
  double rolling_resistance = 0.012;  // rolling resistance coefficient Crr (torque Crr Fz r opposing spin)
};

struct SuspensionParams {
  double stiffness = 35000.0;  // N/m at the wheel
  double damping = 3500.0;     // N·s/m
  double bump = 0.09;          // m of travel above the static position before the bump stop
  double droop = 0.12;         // m of travel below it before the wheel hangs free
  double bump_stop = 3.5e5;    // N/m beyond `bump`
};

struct WheelParams {
  glm::dvec3 position{0.0};  // m, body frame, wheel centre at static ride height
  bool steered = false;
  bool driven = false;
  bool handbrake = false;  // the handbrake acts on this wheel (usually the rear axle)
  bool front = true;       // which brake circuit (front_bias) it is on
  bool left = true;
  SuspensionParams suspension;
  TyreParams tyre;
};

struct EngineParams {
  std::vector<std::pair<double, double>> torque_curve{{1000, 170}, {2500, 230}, {4500, 240}, {6500, 190}};
  double idle_rpm = 800;
  double redline_rpm = 6500;
  double braking_torque = 40;  // N·m of engine friction at the redline with the throttle closed (∝ rpm)
  double inertia = 0.15;       // kg·m², crankshaft and flywheel
};

struct GearboxParams {
  std::vector<double> ratios{3.5, 2.1, 1.4, 1.05, 0.85};
  double reverse = 3.3;
  double final_drive = 3.9;
  double efficiency = 0.92;
  bool automatic = true;  // default mode for a car created from this definition
  double upshift_rpm = 5800;
  double downshift_rpm = 2200;
  double shift_time = 0.25;  // s without drive torque while shifting
};

struct BrakeParams {
  double max_torque = 6000;        // N·m over all wheels at full pedal
  double front_bias = 0.65;        // share of max_torque on the front wheels
  double handbrake_torque = 1800;  // N·m per handbrake wheel
  bool abs = false;
  double abs_slip = 0.12;  // |κ| above which ABS releases a wheel
};

struct SteeringParams {
  double ratio = 15.0;           // steering-wheel angle / road-wheel angle
  double max_wheel_angle = 0.6;  // rad at the road wheels (full lock)
  double rate = 1.2;             // rad/s, fastest change of the road-wheel angle
};

struct VehicleParams {
  std::string name;
  double mass = 1500;       // kg
  glm::dvec3 inertia{0.0};  // kg·m² about the centre of mass, body axes; 0: from `dimensions`
  glm::dvec3 centre_of_mass{0, 0.55, 0.1};  // m, body frame
  glm::dvec3 dimensions{1.8, 1.45, 4.6};    // m, width (x), height (y), length (z): the collision box
  glm::dvec3 box_centre{0, 0.72, 0};        // m, body frame, centre of the collision box
  double drag_area = 0.66;                  // m², Cd · frontal area
  double air_density = 1.225;               // kg/m³
  std::vector<WheelParams> wheels;
  EngineParams engine;
  GearboxParams gearbox;
  BrakeParams brakes;
  SteeringParams steering;
};

// The usual passenger car of DESIGN.md §9 (1500 kg, 2.7 m wheelbase, 1.55 m track, front-wheel drive),
// for tests and as the template of the shipped definitions.
VehicleParams passenger_car();

// Checks every field for finiteness and physical range (positive mass, wheels not collinear, a rising
// rpm axis...). On failure, Errc::bad_value with a message naming the field, e.g.
// "wheels[2].tyre.radius: expected > 0, got -1".
Status validate(const VehicleParams& p);

}  // namespace cw::physics
