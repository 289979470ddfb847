// Gamepads (GLFW gamepad mappings) and generic HID joysticks (GLFW joystick axes): pure mapping functions
// from a polled state to DriverInput. glfw_input.hpp does the polling; these are what the tests exercise.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "clearway/input/button_edges.hpp"
#include "clearway/input/driver_input.hpp"
#include "clearway/input/input_config.hpp"

namespace cw::input {

// The layout of GLFWgamepadstate: axes are -1..1 (triggers rest at -1), buttons in GLFW_GAMEPAD_BUTTON_*
// order: A, B, X, Y, left bumper, right bumper, back, start, guide, left thumb, right thumb, d-pad up,
// right, down, left.
struct GamepadState {
  enum Axis { kLeftX, kLeftY, kRightX, kRightY, kLeftTrigger, kRightTrigger, kAxisCount };
  enum Button {
    kA,
    kB,
    kX,
    kY,
    kLeftBumper,
    kRightBumper,
    kBack,
    kStart,
    kGuide,
    kLeftThumb,
    kRightThumb,
    kDpadUp,
    kDpadRight,
    kDpadDown,
    kDpadLeft,
    kButtonCount
  };
  std::array<float, kAxisCount> axes{0.0f, 0.0f, 0.0f, 0.0f, -1.0f, -1.0f};
  std::array<bool, kButtonCount> buttons{};
};

// Left stick X steers (dead zone from settings), right trigger is throttle, left trigger brake; A is the
// handbrake, right/left bumper shift up/down, Back resets, Start pauses, Y and X cycle the camera.
DriverInput map_gamepad(const GamepadState& pad, const GamepadSettings& settings, ButtonEdges& edges);

// A generic joystick: axes -1..1 and buttons as GLFW reports them (glfwGetJoystickAxes/Buttons). Axis
// indices come from JoystickSettings; a pedal axis reads released at +1 when pedals_inverted. Button 0/1
// shift up/down, 2 resets, 3 pauses.
struct JoystickState {
  std::vector<float> axes;
  std::vector<bool> buttons;
};
DriverInput map_joystick(const JoystickState& stick, const JoystickSettings& settings,
                         const InputConfig& calibration, ButtonEdges& edges);

}  // namespace cw::input
