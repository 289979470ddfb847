// The input config file: calibration, dead zones, force feedback and keyboard feel, in JSON.
//
// Where: $XDG_CONFIG_HOME/clearway/input.json, else ~/.config/clearway/input.json (default_config_path()).
// A missing file gives the defaults. A malformed one gives the defaults too, plus an error that names the
// file, the JSON path and what was expected; the loader never writes, so a bad file is never overwritten
// behind the user's back. Every key is optional; unknown keys are errors (a typo must not be lost silently).
//
//   {
//     "version": 1,
//     "axes": {                      // per axis: min, max, centre (steer), dead_zone 0..0.9, invert
//       "steer":    {"min": -1, "max": 1, "centre": 0, "dead_zone": 0, "invert": false},
//       "throttle": {"min": 0, "max": 1, "dead_zone": 0.02, "invert": false},
//       "brake": {...}, "clutch": {...}
//     },
//     "force_feedback": {"enabled": true, "gain": 1.0, "max_torque_nm": 6.0, "invert": false,
//                        "range_deg": 900},
//     "keyboard": {"steer_rate": 2.5, "return_rate": 4.0, "pedal_rate": 6.0},
//     "gamepad":  {"dead_zone": 0.1},
//     "joystick": {"steer_axis": 0, "throttle_axis": 2, "brake_axis": 3, "clutch_axis": 1,
//                  "pedals_inverted": true}
//   }
#pragma once

#include <string>

#include "clearway/input/calibration.hpp"
#include "clearway/platform/status.hpp"

namespace cw::input {

// Force feedback. The torque the game sends (N·m at the rim) is divided by max_torque_nm, times gain, and
// clamped to the wheel's full force: max_torque_nm is the torque that the wheel's full force stands for.
struct ForceFeedbackSettings {
  bool enabled = true;
  float gain = 1.0f;           // 0..2
  float max_torque_nm = 6.0f;  // > 0; a G29 peaks near 2.2 N·m, a T300RS near 3.9 N·m of real torque
  bool invert = false;         // flips the sign convention (force_feedback.hpp) for a wheel that pulls wrong
  int range_deg = 900;         // rotation range set at connection, 40..900 (Logitech) / 40..1080 (T300RS)
};

// Digital keys are smoothed: steering moves towards the key's target at steer_rate (1/s, full lock per
// second), back to centre at return_rate, pedals at pedal_rate.
struct KeyboardSettings {
  float steer_rate = 2.5f;
  float return_rate = 4.0f;
  float pedal_rate = 6.0f;
};

struct GamepadSettings {
  float dead_zone = 0.1f;  // of the left stick's X axis
};

// Generic joystick (GLFW joystick axes, -1..1). An axis index of -1 means "not present". The defaults fit
// a wheel that hidapi cannot open (e.g. no permission on its hidraw node) but the kernel drives: GLFW lists
// evdev axes in code order, X (wheel), Y (clutch), Z (throttle), Rz (brake), as hid-lg4ff's wheels do.
struct JoystickSettings {
  int steer_axis = 0;
  int throttle_axis = 2;
  int brake_axis = 3;
  int clutch_axis = 1;
  bool pedals_inverted = true;  // the pedal reads +1 released, -1 floored
};

struct InputConfig {
  AxisCalibration steer = default_steer_calibration();
  AxisCalibration throttle = default_pedal_calibration();
  AxisCalibration brake = default_pedal_calibration();
  AxisCalibration clutch = default_pedal_calibration();
  ForceFeedbackSettings force_feedback;
  KeyboardSettings keyboard;
  GamepadSettings gamepad;
  JoystickSettings joystick;
};

struct InputConfigLoad {
  InputConfig config;  // the file's settings, or the defaults when it is missing or malformed
  bool found = false;  // the file exists
  // ok, or why the defaults are used: "FILE: /json/path: expected ..., got ...; using default input settings"
  Status status;
};

// $XDG_CONFIG_HOME/clearway/input.json, else $HOME/.config/clearway/input.json; empty if neither is set.
std::string default_config_path();

InputConfigLoad load_input_config(const std::string& path);
InputConfigLoad parse_input_config(const std::string& text, const std::string& file_name);

std::string input_config_to_json(const InputConfig& config);
// Writes the file (creating its folder) through a temporary and a rename; a failure names the file.
Status save_input_config(const std::string& path, const InputConfig& config);

}  // namespace cw::input
