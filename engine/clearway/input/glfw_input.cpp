#include "clearway/input/glfw_input.hpp"

#include <GLFW/glfw3.h>

namespace cw::input {

namespace {

bool down(GLFWwindow* w, int key) {
  return glfwGetKey(w, key) == GLFW_PRESS;
}

}  // namespace

PolledDevices poll_glfw_devices(GLFWwindow* window) {
  PolledDevices p;
  if (window != nullptr) {
    KeyboardKeys& k = p.keys;
    k.left = down(window, GLFW_KEY_LEFT) || down(window, GLFW_KEY_A);
    k.right = down(window, GLFW_KEY_RIGHT) || down(window, GLFW_KEY_D);
    k.throttle = down(window, GLFW_KEY_UP) || down(window, GLFW_KEY_W);
    k.brake = down(window, GLFW_KEY_DOWN) || down(window, GLFW_KEY_S);
    k.clutch = down(window, GLFW_KEY_C);
    k.handbrake = down(window, GLFW_KEY_SPACE);
    k.gear_up = down(window, GLFW_KEY_E) || down(window, GLFW_KEY_LEFT_SHIFT);
    k.gear_down = down(window, GLFW_KEY_Q) || down(window, GLFW_KEY_LEFT_CONTROL);
    k.reset = down(window, GLFW_KEY_R);
    k.pause = down(window, GLFW_KEY_P) || down(window, GLFW_KEY_ESCAPE);
    k.camera_next = down(window, GLFW_KEY_V);
    k.camera_prev = down(window, GLFW_KEY_B);
  }
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
    if (glfwJoystickPresent(jid) != GLFW_TRUE) continue;
    if (glfwJoystickIsGamepad(jid) == GLFW_TRUE) {
      GLFWgamepadstate state;
      if (p.gamepad || glfwGetGamepadState(jid, &state) != GLFW_TRUE) continue;
      GamepadState g;
      for (int a = 0; a < GamepadState::kAxisCount; ++a) g.axes[static_cast<std::size_t>(a)] = state.axes[a];
      for (int b = 0; b < GamepadState::kButtonCount; ++b)
        g.buttons[static_cast<std::size_t>(b)] = state.buttons[b] == GLFW_PRESS;
      p.gamepad = g;
      const char* name = glfwGetGamepadName(jid);
      p.gamepad_name = name != nullptr ? name : "gamepad";
    } else if (!p.joystick) {
      int axis_count = 0, button_count = 0;
      const float* axes = glfwGetJoystickAxes(jid, &axis_count);
      const unsigned char* buttons = glfwGetJoystickButtons(jid, &button_count);
      JoystickState j;
      if (axes != nullptr) j.axes.assign(axes, axes + axis_count);
      if (buttons != nullptr)
        for (int b = 0; b < button_count; ++b) j.buttons.push_back(buttons[b] == GLFW_PRESS);
      p.joystick = std::move(j);
      const char* name = glfwGetJoystickName(jid);
      p.joystick_name = name != nullptr ? name : "joystick";
    }
  }
  return p;
}

}  // namespace cw::input
