#include "clearway/physics/drivetrain.hpp"

#include <algorithm>
#include <cmath>

namespace cw::physics {

double engine_curve(const EngineParams& e, double rpm) {
  const auto& c = e.torque_curve;
  if (rpm <= c.front().first) return c.front().second;
  if (rpm >= c.back().first) return c.back().second;
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (rpm <= c[i].first) {
      const double u = (rpm - c[i - 1].first) / (c[i].first - c[i - 1].first);
      return c[i - 1].second + u * (c[i].second - c[i - 1].second);
    }
  }
  return c.back().second;
}

double engine_torque(const EngineParams& e, double rpm, double throttle) {
  const double friction = e.braking_torque * std::clamp(rpm / e.redline_rpm, 0.0, 1.5);
  if (rpm >= e.redline_rpm) return -friction;
  return throttle * engine_curve(e, rpm) - (1.0 - throttle) * friction;
}

double overall_ratio(const GearboxParams& g, int gear) {
  if (gear < 0) return -g.reverse * g.final_drive;
  if (gear == 0 || g.ratios.empty()) return 0.0;
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(gear), g.ratios.size()) - 1;
  return g.ratios[i] * g.final_drive;
}

int automatic_shift(const GearboxParams& g, const ShiftInput& in) {
  constexpr double kStandstill = 1.0;  // m/s
  constexpr double kOffThrottle = 0.1;
  const int top = static_cast<int>(g.ratios.size());
  const int gear = std::clamp(in.gear, 1, std::max(top, 1));
  const bool off = in.throttle < kOffThrottle;
  if (off && std::abs(in.road_speed) < kStandstill) return 1;
  if (std::max(in.road_rpm, in.engine_rpm) > g.upshift_rpm && gear < top) return gear + 1;
  if (in.road_rpm < g.downshift_rpm && gear > 1 && (in.road_speed < in.upshift_speed || off)) return gear - 1;
  return gear;
}

}  // namespace cw::physics
