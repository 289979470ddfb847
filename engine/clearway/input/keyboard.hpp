// The keyboard as a driving device: arrows and WASD, with smoothed steering for digital keys.
//
// A key is either down or up, so a car steered by it directly would snap to full lock. KeyboardDriver moves
// the steering towards the pressed direction at steer_rate (full lock per second), and back to centre at
// return_rate when no key is pressed; reversing direction uses both rates, so counter-steering is quick.
// Throttle and brake ramp at pedal_rate. All rates are in config (input_config.hpp).
#pragma once

#include <cstdint>

#include "clearway/input/button_edges.hpp"
#include "clearway/input/driver_input.hpp"
#include "clearway/input/input_config.hpp"

namespace cw::input {

// Which keys are down this frame. glfw_input.hpp fills it from a window: left = Left or A, right = Right or
// D, throttle = Up or W, brake = Down or S, clutch = C, handbrake = Space, gear_up = E or Left Shift,
// gear_down = Q or Left Ctrl, reset = R, pause = P or Escape, camera_next = V, camera_prev = B.
struct KeyboardKeys {
  bool left = false, right = false, throttle = false, brake = false, clutch = false, handbrake = false;
  bool gear_up = false, gear_down = false, reset = false, pause = false, camera_next = false,
       camera_prev = false;
};

class KeyboardDriver {
 public:
  // dt in s, the frame's duration (clamped to 0.1 s so a hitch does not jump to full lock).
  DriverInput update(const KeyboardKeys& keys, float dt, const KeyboardSettings& settings);
  void reset();  // centre the wheel, release the pedals, forget held buttons

 private:
  float steer_ = 0.0f, throttle_ = 0.0f, brake_ = 0.0f, clutch_ = 0.0f;
  ButtonEdges edges_;
};

// The action buttons of `keys` as a bit mask of DriverInputFlag (level, not edge); used to merge the
// keyboard's buttons with another device's.
std::uint32_t keyboard_buttons(const KeyboardKeys& keys);

}  // namespace cw::input
