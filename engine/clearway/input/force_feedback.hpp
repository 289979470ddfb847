// From the tyre model's self-aligning torque to a wheel's constant force.
//
// The game sends a torque in N·m at the steering-wheel rim, positive clockwise (turning the rim to the
// right as the driver sees it, the sign of DriverInput::steer). A car steered right feels a negative
// aligning torque that pulls the rim back to centre.
#pragma once

#include "clearway/input/input_config.hpp"

namespace cw::input {

// fraction of the wheel's full force, -1..1: gain × torque / max_torque_nm, clamped, negated when
// settings.invert; 0 when force feedback is disabled or the torque is not finite.
float torque_to_force_fraction(float torque_nm, const ForceFeedbackSettings& settings);

}  // namespace cw::input
