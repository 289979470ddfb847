# The HUD headless in an EGL context (draws, leaves the controls alone without input, writes clicks back,
# the pause menu) and the settings file (round trip, missing, malformed, unknown keys).
cw_test(cw_test_hud gfx
  hud_test.cpp
  settings_test.cpp
)
target_link_libraries(cw_test_hud PRIVATE cw_hud cw_gfx cw_visibility PkgConfig::EPOXY)
target_compile_definitions(cw_test_hud PRIVATE CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# The window test needs a display: under a virtual X server when xvfb-run is installed (make test installs it).
if(XVFB_RUN)
  add_test(NAME cw_test_hud_window_under_xvfb
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:cw_test_hud> --gtest_filter=HudWindow.*)
  set_tests_properties(cw_test_hud_window_under_xvfb PROPERTIES LABELS gfx PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test")
endif()
