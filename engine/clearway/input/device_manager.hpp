// InputDeviceManager: picks the best input device every frame, survives hot-plug, and turns the chosen
// device's state into the player's DriverInput.
//
// Priority: a steering wheel (hidapi) > a gamepad (GLFW mapping) > a generic joystick (GLFW axes) > the
// keyboard. The keyboard's action keys (reset, pause, camera, gears) work whatever the active device.
// Wheels are looked for at start and then every rescan_interval_s while none is connected; a classic
// Logitech wheel found in compatibility mode is switched to native mode and picked up when it comes back.
// Unplugging never crashes: the failed read or write drops the wheel, the next device down takes over, and
// notice() says so for the HUD ("Logitech G29 disconnected — using keyboard"). Replugging reconnects.
//
// Per frame, in the game's input phase:
//   PolledDevices polled = poll_glfw_devices(window);          // glfw_input.hpp
//   DriverInput in = manager.update(polled, now_s, frame_dt);
//   ... physics ...
//   manager.send_aligning_torque(rim_torque_nm);               // positive clockwise, N·m
//   if (auto n = manager.notice(now_s); !n.empty()) hud.show(n);
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/input/button_edges.hpp"
#include "clearway/input/driver_input.hpp"
#include "clearway/input/gamepad.hpp"
#include "clearway/input/hid_backend.hpp"
#include "clearway/input/input_config.hpp"
#include "clearway/input/keyboard.hpp"
#include "clearway/input/wheel.hpp"

namespace cw::input {

enum class InputSource : std::uint8_t { keyboard, gamepad, joystick, wheel };
const char* to_string(InputSource source);  // "keyboard", "gamepad", "joystick", "wheel"

// What the window layer polled this frame (poll_glfw_devices fills it; tests fill it by hand).
struct PolledDevices {
  KeyboardKeys keys;
  std::optional<GamepadState> gamepad;  // the first joystick with a gamepad mapping
  std::string gamepad_name;
  std::optional<JoystickState> joystick;  // the first joystick without one: the generic HID fallback
  std::string joystick_name;
};

struct DeviceManagerOptions {
  double rescan_interval_s = 1.0;  // how often to enumerate HID devices while no wheel is connected
  double notice_duration_s = 5.0;  // how long notice() returns a message
};

class InputDeviceManager {
 public:
  // `hid` may be null (no wheel support, e.g. a headless run); it must outlive the manager.
  InputDeviceManager(HidBackend* hid, InputConfig config, DeviceManagerOptions options = {});
  ~InputDeviceManager();
  InputDeviceManager(const InputDeviceManager&) = delete;
  InputDeviceManager& operator=(const InputDeviceManager&) = delete;

  // Once a frame: polls the wheel, handles plug/unplug, returns this frame's DriverInput. now_s is a
  // monotonic time in s; dt the frame's duration in s (keyboard smoothing).
  DriverInput update(const PolledDevices& polled, double now_s, float dt);

  // The tyre model's aligning torque at the rim, N·m, positive clockwise; goes to the wheel as a constant
  // force (scaled by the config's max_torque_nm and gain, clamped). No-op without a wheel.
  void send_aligning_torque(float torque_nm);
  // Zero force, e.g. while paused. The next send_aligning_torque resumes it.
  void release_force();

  InputSource source() const { return source_; }
  const std::string& device_name() const { return device_name_; }  // "Logitech G29", "keyboard", ...
  // The latest device event for the HUD, until notice_duration_s after it happened; empty otherwise.
  std::string_view notice(double now_s) const;
  // Every notice raised so far, oldest first (tests, logs).
  const std::vector<std::string>& notices() const { return notices_; }
  const Wheel* wheel() const { return wheel_.get(); }
  const InputConfig& config() const { return config_; }
  void set_config(const InputConfig& config);  // e.g. after a calibration screen; reconnects the wheel

 private:
  void raise(std::string message, double now_s);
  void scan_for_wheel(double now_s);
  void drop_wheel(double now_s, const PolledDevices& polled);
  DriverInput wheel_input();
  const char* fallback_name(const PolledDevices& polled) const;

  HidBackend* hid_;
  InputConfig config_;
  DeviceManagerOptions options_;
  std::unique_ptr<Wheel> wheel_;
  KeyboardDriver keyboard_;
  ButtonEdges device_edges_;
  InputSource source_ = InputSource::keyboard;
  std::string device_name_ = "keyboard";
  double next_scan_s_ = -1e300;
  bool had_gamepad_ = false, had_joystick_ = false;
  bool shifter_seen_ = false;
  std::vector<std::string> mode_switched_;  // compat-mode paths already told to switch
  std::vector<std::string> open_failed_;    // paths whose open failed, not retried while still listed
  std::string notice_;
  double notice_time_s_ = -1e300;
  std::vector<std::string> notices_;
};

}  // namespace cw::input
