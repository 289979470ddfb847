# input/: the player's DriverInput from the keyboard, a gamepad, a generic joystick (GLFW) or a steering wheel
# (hidapi), force feedback, calibration config, and the record/replay log format. Everything but
# glfw_input.cpp and hidapi_backend.cpp is pure and unit-tested through the fake HID layer (fake_hid.hpp).
add_library(cw_input STATIC
  button_edges.cpp
  calibration.cpp
  input_config.cpp
  keyboard.cpp
  gamepad.cpp
  wheel_model.cpp
  logitech_classic.cpp
  thrustmaster_t300rs.cpp
  force_feedback.cpp
  wheel.cpp
  fake_hid.cpp
  hidapi_backend.cpp
  device_manager.cpp
  glfw_input.cpp
  recording.cpp
)
clearway_library(cw_input input)
target_compile_definitions(cw_input PRIVATE GLFW_INCLUDE_NONE)
target_link_libraries(cw_input PUBLIC cw_core PRIVATE glfw nlohmann_json::nlohmann_json PkgConfig::HIDAPI)
