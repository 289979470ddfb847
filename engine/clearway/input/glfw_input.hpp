// The thin GLFW layer: reads the keyboard, gamepads and joysticks of a window into PolledDevices.
// Needs an initialised GLFW and a window; not exercised by unit tests (the mapping it feeds is).
#pragma once

#include "clearway/input/device_manager.hpp"

struct GLFWwindow;

namespace cw::input {

// Keys: arrows/WASD, C clutch, Space handbrake, E/Left Shift gear up, Q/Left Ctrl gear down, R reset,
// P/Escape pause, V/B camera. The first joystick with a gamepad mapping becomes `gamepad`; the first one
// without becomes `joystick`. Wheels driven over hidapi also show up as GLFW joysticks: the manager
// prefers its hidapi wheel, so they are ignored while it is connected.
PolledDevices poll_glfw_devices(GLFWwindow* window);

}  // namespace cw::input
