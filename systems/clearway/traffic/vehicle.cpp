#include "clearway/traffic/vehicle.hpp"

#include <cmath>

namespace cw::traffic {

const char* to_string(VehicleType type) {
  return type == VehicleType::truck ? "truck" : type == VehicleType::van ? "van" : "car";
}

VehicleParams default_params(VehicleType type) {
  VehicleParams p;
  if (type == VehicleType::van) {
    p.idm = IdmParams{100.0 / 3.6, 1.8, 2.0, 0.8, 2.0, 4.0};
    p.mobil.politeness = 0.3;
    p.length = 5.3;
    p.width = 2.0;
    p.lane_change_s = 4.0;
  } else if (type == VehicleType::truck) {
    p.idm = IdmParams{85.0 / 3.6, 2.0, 3.0, 0.5, 1.5, 4.0};
    p.mobil.politeness = 0.5;
    p.length = 9.5;
    p.width = 2.5;
    p.lane_change_s = 5.0;
    p.speed_factor_min = 0.95;
    p.speed_factor_max = 1.0;  // speed-limited trucks
  } else {
    p.idm = IdmParams{120.0 / 3.6, 1.5, 2.0, 1.0, 2.5, 4.0};
  }
  return p;
}

Status validate(const VehicleParams& p) {
  if (Status st = validate(p.idm); !st) return st;
  if (Status st = validate(p.mobil); !st) return st;
  const char* bad = nullptr;
  if (!(std::isfinite(p.length) && p.length > 0.0))
    bad = "length";
  else if (!(std::isfinite(p.width) && p.width > 0.0))
    bad = "width";
  else if (!(std::isfinite(p.lane_change_s) && p.lane_change_s > 0.0))
    bad = "lane_change_s";
  else if (!(std::isfinite(p.speed_factor_min) && std::isfinite(p.speed_factor_max) &&
             p.speed_factor_min > 0.0 && p.speed_factor_min <= p.speed_factor_max))
    bad = "speed_factor_min/max";
  if (!bad) return Status::ok();
  return {Errc::bad_value,
          std::string("vehicle parameter ").append(bad).append(" must be finite and positive")};
}

}  // namespace cw::traffic
