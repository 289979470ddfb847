#include "clearway/traffic/mobil.hpp"

#include <cmath>

namespace cw::traffic {

Status validate(const MobilParams& p) {
  const char* bad = nullptr;
  if (!(std::isfinite(p.politeness) && p.politeness >= 0.0))
    bad = "politeness";
  else if (!(std::isfinite(p.b_safe) && p.b_safe > 0.0))
    bad = "b_safe";
  else if (!(std::isfinite(p.threshold) && p.threshold >= 0.0))
    bad = "threshold";
  else if (!std::isfinite(p.bias_right))
    bad = "bias_right";
  if (!bad) return Status::ok();
  return {
      Errc::bad_value,
      std::string("MOBIL parameter ").append(bad).append(" must be finite (and positive, except the bias)")};
}

bool mobil_safe(const MobilParams& p, const MobilInput& in) {
  return in.new_follower_after >= -p.b_safe && in.self_after >= -p.b_safe;
}

double mobil_incentive(const MobilParams& p, const MobilInput& in) {
  return in.self_after - in.self_now +
         p.politeness *
             ((in.new_follower_after - in.new_follower_now) + (in.old_follower_after - in.old_follower_now));
}

bool mobil_should_change(const MobilParams& p, const MobilInput& in, Side side) {
  if (!mobil_safe(p, in)) return false;
  const double gain = mobil_incentive(p, in);
  return side == Side::left ? gain > p.threshold + p.bias_right : gain >= p.threshold - p.bias_right;
}

}  // namespace cw::traffic
