// Calibration and dead zones, keyboard smoothing, gamepad/joystick mapping, and the input config file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "clearway/input/calibration.hpp"
#include "clearway/input/gamepad.hpp"
#include "clearway/input/input_config.hpp"
#include "clearway/input/keyboard.hpp"
#include "status_check.hpp"

using namespace cw::input;

TEST(Calibration, Steer_sides_are_scaled_around_the_centre) {
  AxisCalibration c{-0.8f, 0.9f, 0.1f, 0.0f, false};
  EXPECT_FLOAT_EQ(calibrate_steer(c, 0.1f), 0.0f);
  EXPECT_FLOAT_EQ(calibrate_steer(c, 0.9f), 1.0f);
  EXPECT_FLOAT_EQ(calibrate_steer(c, -0.8f), -1.0f);
  EXPECT_NEAR(calibrate_steer(c, 0.5f), 0.5f, 1e-6f);     // (0.5 - 0.1) / 0.8
  EXPECT_NEAR(calibrate_steer(c, -0.35f), -0.5f, 1e-6f);  // (-0.35 - 0.1) / 0.9
  EXPECT_FLOAT_EQ(calibrate_steer(c, 1.0f), 1.0f) << "clamped past the calibrated end";
  c.invert = true;
  EXPECT_FLOAT_EQ(calibrate_steer(c, 0.9f), -1.0f);
}

TEST(Calibration, Steer_dead_zone_is_cut_out_and_the_rest_rescaled) {
  AxisCalibration c = default_steer_calibration();
  c.dead_zone = 0.1f;
  EXPECT_FLOAT_EQ(calibrate_steer(c, 0.05f), 0.0f);
  EXPECT_FLOAT_EQ(calibrate_steer(c, -0.1f), 0.0f);
  EXPECT_NEAR(calibrate_steer(c, 0.55f), 0.5f, 1e-6f);  // (0.55 - 0.1) / 0.9
  EXPECT_FLOAT_EQ(calibrate_steer(c, -1.0f), -1.0f);
}

TEST(Calibration, Pedal_min_max_dead_zone_and_invert) {
  AxisCalibration c{0.1f, 0.9f, 0.0f, 0.0f, false};
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 0.1f), 0.0f);
  EXPECT_NEAR(calibrate_pedal(c, 0.5f), 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 0.95f), 1.0f);
  c.dead_zone = 0.2f;
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 0.2f), 0.0f);       // 0.125 of travel, inside the dead zone
  EXPECT_NEAR(calibrate_pedal(c, 0.5f), 0.375f, 1e-6f);  // (0.5 - 0.2) / 0.8
  c = default_pedal_calibration();
  c.invert = true;
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(calibrate_pedal(c, 0.0f), 1.0f);
}

TEST(Keyboard, Digital_steering_is_smoothed_and_returns_to_centre) {
  KeyboardSettings s;
  s.steer_rate = 2.0f;
  s.return_rate = 4.0f;
  KeyboardDriver k;
  KeyboardKeys keys;
  keys.right = true;
  EXPECT_NEAR(k.update(keys, 0.1f, s).steer, 0.2f, 1e-6f);
  EXPECT_NEAR(k.update(keys, 0.1f, s).steer, 0.4f, 1e-6f);
  for (int i = 0; i < 10; ++i) (void)k.update(keys, 0.1f, s);
  EXPECT_FLOAT_EQ(k.update(keys, 0.1f, s).steer, 1.0f) << "never past full lock";
  keys.right = false;
  EXPECT_NEAR(k.update(keys, 0.1f, s).steer, 0.6f, 1e-6f);
  keys.left = true;  // counter-steer: both rates
  EXPECT_NEAR(k.update(keys, 0.1f, s).steer, 0.0f, 1e-6f);
  EXPECT_NEAR(k.update(keys, 0.1f, s).steer, -0.2f, 1e-6f);
  keys.left = keys.right = false;
  EXPECT_FLOAT_EQ(k.update(keys, 1.0f, s).steer, 0.0f);
}

TEST(Keyboard, Pedals_ramp_and_actions_are_edges) {
  KeyboardSettings s;
  s.pedal_rate = 5.0f;
  KeyboardDriver k;
  KeyboardKeys keys;
  keys.throttle = true;
  keys.gear_up = true;
  keys.handbrake = true;
  DriverInput in = k.update(keys, 0.1f, s);
  EXPECT_NEAR(in.throttle, 0.5f, 1e-6f);
  EXPECT_TRUE(in.gear_up);
  EXPECT_TRUE(in.handbrake);
  in = k.update(keys, 0.1f, s);
  EXPECT_FLOAT_EQ(in.throttle, 1.0f);
  EXPECT_FALSE(in.gear_up) << "held, not pressed again";
  EXPECT_TRUE(in.handbrake) << "handbrake is a level";
}

TEST(Gamepad, Stick_triggers_and_buttons) {
  ButtonEdges edges;
  GamepadState g;
  GamepadSettings s;
  s.dead_zone = 0.1f;
  g.axes[GamepadState::kLeftX] = 0.05f;
  g.axes[GamepadState::kRightTrigger] = 1.0f;
  g.axes[GamepadState::kLeftTrigger] = 0.0f;
  g.buttons[GamepadState::kRightBumper] = true;
  DriverInput in = map_gamepad(g, s, edges);
  EXPECT_FLOAT_EQ(in.steer, 0.0f);
  EXPECT_FLOAT_EQ(in.throttle, 1.0f);
  EXPECT_FLOAT_EQ(in.brake, 0.5f);
  EXPECT_TRUE(in.gear_up);
  EXPECT_FALSE(map_gamepad(g, s, edges).gear_up);
  g.axes[GamepadState::kLeftX] = -1.0f;
  EXPECT_FLOAT_EQ(map_gamepad(g, s, edges).steer, -1.0f);
  EXPECT_FLOAT_EQ(map_gamepad(GamepadState{}, s, edges).throttle, 0.0f) << "triggers rest at -1";
}

TEST(Joystick, Configured_axes_and_inverted_pedals) {
  ButtonEdges edges;
  InputConfig cfg;
  cfg.throttle.dead_zone = 0.0f;
  JoystickState j;
  j.axes = {0.5f, 1.0f, -1.0f, 1.0f};  // steer, clutch released, throttle floored (-1), brake released
  j.buttons = {false, true};
  const DriverInput in = map_joystick(j, cfg.joystick, cfg, edges);
  EXPECT_FLOAT_EQ(in.steer, 0.5f);
  EXPECT_FLOAT_EQ(in.throttle, 1.0f);
  EXPECT_FLOAT_EQ(in.brake, 0.0f);
  EXPECT_FLOAT_EQ(in.clutch, 0.0f);
  EXPECT_TRUE(in.gear_down);
  JoystickState empty;  // fewer axes than configured: neutral, no crash
  EXPECT_FLOAT_EQ(map_joystick(empty, cfg.joystick, cfg, edges).throttle, 0.0f);
}

TEST(InputConfig, Round_trip_through_a_file) {
  InputConfig c;
  c.steer = {-0.9f, 0.95f, 0.02f, 0.05f, true};
  c.brake = {0.05f, 0.8f, 0.0f, 0.1f, false};
  c.force_feedback.gain = 0.7f;
  c.force_feedback.max_torque_nm = 3.5f;
  c.force_feedback.invert = true;
  c.force_feedback.range_deg = 540;
  c.keyboard.steer_rate = 3.0f;
  c.gamepad.dead_zone = 0.2f;
  c.joystick.clutch_axis = -1;
  const auto dir = std::filesystem::temp_directory_path() / "cw_input_config_test";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "clearway" / "input.json").string();
  ASSERT_TRUE(cw::test::succeeded(save_input_config(path, c)));
  const InputConfigLoad back = load_input_config(path);
  ASSERT_TRUE(cw::test::succeeded(back.status));
  EXPECT_TRUE(back.found);
  EXPECT_EQ(back.config.steer.min, c.steer.min);
  EXPECT_EQ(back.config.steer.centre, c.steer.centre);
  EXPECT_EQ(back.config.steer.dead_zone, c.steer.dead_zone);
  EXPECT_TRUE(back.config.steer.invert);
  EXPECT_EQ(back.config.brake.max, c.brake.max);
  EXPECT_EQ(back.config.force_feedback.gain, 0.7f);
  EXPECT_EQ(back.config.force_feedback.max_torque_nm, 3.5f);
  EXPECT_TRUE(back.config.force_feedback.invert);
  EXPECT_EQ(back.config.force_feedback.range_deg, 540);
  EXPECT_EQ(back.config.keyboard.steer_rate, 3.0f);
  EXPECT_EQ(back.config.gamepad.dead_zone, 0.2f);
  EXPECT_EQ(back.config.joystick.clutch_axis, -1);
  std::filesystem::remove_all(dir);
}

TEST(InputConfig, Missing_file_gives_defaults_without_error) {
  const InputConfigLoad l = load_input_config("/nonexistent/clearway/input.json");
  EXPECT_FALSE(l.found);
  EXPECT_TRUE(cw::test::succeeded(l.status));
  EXPECT_EQ(l.config.force_feedback.range_deg, 900);
}

TEST(InputConfig, Partial_file_keeps_defaults_for_the_rest) {
  const InputConfigLoad l = parse_input_config(R"({"force_feedback": {"gain": 0.5}})", "input.json");
  ASSERT_TRUE(cw::test::succeeded(l.status));
  EXPECT_EQ(l.config.force_feedback.gain, 0.5f);
  EXPECT_EQ(l.config.force_feedback.max_torque_nm, 6.0f);
  EXPECT_EQ(l.config.throttle.dead_zone, default_pedal_calibration().dead_zone);
}

TEST(InputConfig, Malformed_json_names_file_line_and_column_and_uses_defaults) {
  const InputConfigLoad l =
      parse_input_config("{\n  \"axes\": {\n    \"steer\": {\"min\": -1,,}\n", "/cfg/input.json");
  EXPECT_TRUE(l.found);
  EXPECT_NE(l.status.message().find("/cfg/input.json:3:"), std::string::npos) << l.status.message();
  EXPECT_NE(l.status.message().find("not valid JSON"), std::string::npos) << l.status.message();
  EXPECT_NE(l.status.message().find("using default input settings"), std::string::npos) << l.status.message();
  EXPECT_EQ(l.config.steer.min, -1.0f);
}

TEST(InputConfig, Wrong_type_names_the_json_path_and_what_was_expected) {
  const InputConfigLoad l = parse_input_config(
      R"({"axes": {"brake": {"dead_zone": "lots"}}, "force_feedback": {"gain": 0.3}})", "f.json");
  EXPECT_EQ(l.status.message(),
            "f.json: /axes/brake/dead_zone: expected a number in [0, 0.9], got \"lots\"; "
            "using default input settings");
  EXPECT_EQ(l.config.force_feedback.gain, 1.0f) << "nothing from a bad file is half-applied";
}

TEST(InputConfig, Out_of_range_unknown_key_and_bad_travel_are_errors) {
  EXPECT_NE(parse_input_config(R"({"force_feedback": {"range_deg": 2000}})", "f")
                .status.message()
                .find("/force_feedback/range_deg: expected an integer in [40, 1080], got 2000"),
            std::string::npos);
  EXPECT_NE(parse_input_config(R"({"axes": {"stear": {}}})", "f")
                .status.message()
                .find("/axes/stear: unknown key; expected one of the keys steer, throttle, brake, clutch"),
            std::string::npos);
  EXPECT_NE(parse_input_config(R"({"axes": {"throttle": {"min": 0.5, "max": 0.5}}})", "f")
                .status.message()
                .find("/axes/throttle: expected max - min >= 0.05"),
            std::string::npos);
  EXPECT_NE(parse_input_config(R"({"version": 2})", "f").status.message().find("/version: expected 1, got 2"),
            std::string::npos);
  EXPECT_NE(parse_input_config("[1, 2]", "f").status.message().find("/: expected an object"),
            std::string::npos);
}

TEST(InputConfig, Loading_a_bad_file_does_not_touch_it) {
  const auto dir = std::filesystem::temp_directory_path() / "cw_input_config_bad";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "input.json").string();
  { std::ofstream(path) << "{ not json"; }
  const InputConfigLoad l = load_input_config(path);
  EXPECT_NE(l.status.message().find(path), std::string::npos);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{ not json");
  std::filesystem::remove_all(dir);
}

TEST(InputConfig, Default_path_follows_xdg_then_home) {
  const char* old_xdg = std::getenv("XDG_CONFIG_HOME");
  const std::string saved_xdg = old_xdg ? old_xdg : "";
  setenv("XDG_CONFIG_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(default_config_path(), "/tmp/xdg/clearway/input.json");
  unsetenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (home != nullptr) {
    EXPECT_EQ(default_config_path(), std::string(home) + "/.config/clearway/input.json");
  }
  if (old_xdg != nullptr) setenv("XDG_CONFIG_HOME", saved_xdg.c_str(), 1);
}
