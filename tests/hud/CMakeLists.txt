# The HUD headless in an EGL context (draws, leaves the controls alone without input, writes clicks back,
# the pause menu) and the settings file (round trip, missing, malformed, unknown keys).
cw_test(cw_test_hud gfx
  hud_test.cpp
  settings_test.cpp
)
target_link_libraries(cw_test_hud PRIVATE cw_hud cw_gfx cw_visibility PkgConfig::EPOXY)
target_compile_definitions(cw_test_hud PRIVATE CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
