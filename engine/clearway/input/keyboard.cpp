#include "clearway/input/keyboard.hpp"

#include <algorithm>

namespace cw::input {

namespace {

float approach(float value, float target, float step) {
  if (value < target) return std::min(value + step, target);
  return std::max(value - step, target);
}

}  // namespace

std::uint32_t keyboard_buttons(const KeyboardKeys& k) {
  return (k.gear_up ? kFlagGearUp : 0u) | (k.gear_down ? kFlagGearDown : 0u) |
         (k.handbrake ? kFlagHandbrake : 0u) | (k.reset ? kFlagReset : 0u) | (k.pause ? kFlagPause : 0u) |
         (k.camera_next ? kFlagCameraNext : 0u) | (k.camera_prev ? kFlagCameraPrev : 0u);
}

DriverInput KeyboardDriver::update(const KeyboardKeys& keys, float dt, const KeyboardSettings& s) {
  dt = std::clamp(dt, 0.0f, 0.1f);
  const float target = (keys.right ? 1.0f : 0.0f) - (keys.left ? 1.0f : 0.0f);
  float rate = s.steer_rate;
  if (target == 0.0f) {
    rate = s.return_rate;
  } else if (steer_ * target < 0.0f) {
    rate = s.steer_rate + s.return_rate;  // counter-steer: return and steer at once
  }
  steer_ = approach(steer_, target, rate * dt);
  throttle_ = approach(throttle_, keys.throttle ? 1.0f : 0.0f, s.pedal_rate * dt);
  brake_ = approach(brake_, keys.brake ? 1.0f : 0.0f, s.pedal_rate * dt);
  clutch_ = approach(clutch_, keys.clutch ? 1.0f : 0.0f, s.pedal_rate * dt);

  DriverInput in;
  in.steer = steer_;
  in.throttle = throttle_;
  in.brake = brake_;
  in.clutch = clutch_;
  const std::uint32_t level = keyboard_buttons(keys);
  const std::uint32_t edges = edges_.rising(level);
  unpack_flags(edges, in);
  in.handbrake = keys.handbrake;  // a level, not an edge
  return in;
}

void KeyboardDriver::reset() {
  steer_ = throttle_ = brake_ = clutch_ = 0.0f;
  edges_.reset();
}

}  // namespace cw::input
