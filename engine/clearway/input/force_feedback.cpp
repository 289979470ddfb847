#include "clearway/input/force_feedback.hpp"

#include <algorithm>
#include <cmath>

namespace cw::input {

float torque_to_force_fraction(float torque_nm, const ForceFeedbackSettings& s) {
  if (!s.enabled || !std::isfinite(torque_nm) || !(s.max_torque_nm > 0.0f)) return 0.0f;
  const float f = std::clamp(s.gain * torque_nm / s.max_torque_nm, -1.0f, 1.0f);
  return s.invert ? -f : f;
}

}  // namespace cw::input
