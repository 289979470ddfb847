#include "clearway/input/gamepad.hpp"

#include <algorithm>

namespace cw::input {

namespace {

float trigger01(float axis) {
  return std::clamp((axis + 1.0f) * 0.5f, 0.0f, 1.0f);
}

float axis_or(const std::vector<float>& axes, int index, float fallback) {
  if (index < 0 || static_cast<std::size_t>(index) >= axes.size()) return fallback;
  return axes[static_cast<std::size_t>(index)];
}

bool button(const std::vector<bool>& buttons, std::size_t index) {
  return index < buttons.size() && buttons[index];
}

}  // namespace

DriverInput map_gamepad(const GamepadState& pad, const GamepadSettings& settings, ButtonEdges& edges) {
  using P = GamepadState;
  AxisCalibration steer = default_steer_calibration();
  steer.dead_zone = settings.dead_zone;
  DriverInput in;
  in.steer = calibrate_steer(steer, pad.axes[P::kLeftX]);
  in.throttle = trigger01(pad.axes[P::kRightTrigger]);
  in.brake = trigger01(pad.axes[P::kLeftTrigger]);
  const auto& b = pad.buttons;
  const std::uint32_t level = (b[P::kRightBumper] ? kFlagGearUp : 0u) |
                              (b[P::kLeftBumper] ? kFlagGearDown : 0u) | (b[P::kBack] ? kFlagReset : 0u) |
                              (b[P::kStart] ? kFlagPause : 0u) | (b[P::kY] ? kFlagCameraNext : 0u) |
                              (b[P::kX] ? kFlagCameraPrev : 0u);
  unpack_flags(edges.rising(level), in);
  in.handbrake = b[P::kA];
  return in;
}

DriverInput map_joystick(const JoystickState& stick, const JoystickSettings& s, const InputConfig& cal,
                         ButtonEdges& edges) {
  const auto pedal_raw = [&](int axis) {
    const float v = axis_or(stick.axes, axis, s.pedals_inverted ? 1.0f : -1.0f);
    return std::clamp(s.pedals_inverted ? (1.0f - v) * 0.5f : (v + 1.0f) * 0.5f, 0.0f, 1.0f);
  };
  DriverInput in;
  in.steer = calibrate_steer(cal.steer, axis_or(stick.axes, s.steer_axis, 0.0f));
  in.throttle = calibrate_pedal(cal.throttle, pedal_raw(s.throttle_axis));
  in.brake = calibrate_pedal(cal.brake, pedal_raw(s.brake_axis));
  in.clutch = s.clutch_axis < 0 ? 0.0f : calibrate_pedal(cal.clutch, pedal_raw(s.clutch_axis));
  const auto& b = stick.buttons;
  const std::uint32_t level = (button(b, 0) ? kFlagGearUp : 0u) | (button(b, 1) ? kFlagGearDown : 0u) |
                              (button(b, 2) ? kFlagReset : 0u) | (button(b, 3) ? kFlagPause : 0u);
  unpack_flags(edges.rising(level), in);
  return in;
}

}  // namespace cw::input
