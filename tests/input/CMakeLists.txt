# Tests of engine/clearway/input: wheel reports from recorded bytes, force-feedback command bytes, the fake HID
# layer with hot-plug, calibration and config files, and the record/replay format. No hardware, no display.
cw_test(cw_test_input unit
  wheel_report_test.cpp
  force_feedback_test.cpp
  device_manager_test.cpp
  calibration_test.cpp
  recording_test.cpp
)
target_link_libraries(cw_test_input PRIVATE cw_input)
