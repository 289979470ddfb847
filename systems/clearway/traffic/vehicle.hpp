// The vehicle types of AI traffic and their driver parameters (DESIGN.md §9, Treiber's typical values).
#pragma once

#include <cstdint>
#include <string>

#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/mobil.hpp"

namespace cw::traffic {

// The thesis drove with two models, a passenger car and a van; a rigid box truck joins them, the tall and
// long vehicle that hides most of the traffic behind it on a highway (Scene 1).
enum class VehicleType : std::uint8_t { car, van, truck };
inline constexpr int kVehicleTypes = 3;
const char* to_string(VehicleType type);

struct VehicleParams {
  IdmParams idm;
  MobilParams mobil;
  double length = 4.6;         // m, bumper to bumper
  double width = 1.8;          // m
  double lane_change_s = 3.0;  // duration of the lateral move of a lane change (s)
  // A driver's desired speed is min(idm.v0, speed limit) times a factor drawn uniformly from
  // [speed_factor_min, speed_factor_max], so that platoons break up and MOBIL has work to do.
  double speed_factor_min = 0.9, speed_factor_max = 1.05;
};

// Car: v0 = 120 km/h, T = 1.5 s, s0 = 2 m, a = 1 m/s², b = 2.5 m/s², δ = 4, p = 0.2; 4.6 × 1.8 m.
// Van: v0 = 100 km/h, T = 1.8 s, s0 = 2 m, a = 0.8 m/s², b = 2 m/s², δ = 4, p = 0.3; 5.3 × 2.0 m, and
// slower lane changes (4 s).
// Truck: v0 = 85 km/h, T = 2 s, s0 = 3 m, a = 0.5 m/s², b = 1.5 m/s², δ = 4, p = 0.5; 9.5 × 2.5 m, and
// lane changes over 5 s (Treiber and Kesting's truck values, scaled to a rigid truck).
VehicleParams default_params(VehicleType type);

// Errc::bad_value, with a message naming the bad field, unless the IDM and MOBIL parameters, the size,
// the lane-change time and the speed factors are in range.
Status validate(const VehicleParams& p);

}  // namespace cw::traffic
