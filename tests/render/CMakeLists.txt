cw_test(cw_test_render gfx render_test.cpp query_test.cpp)
target_link_libraries(cw_test_render PRIVATE cw_render cw_assets PkgConfig::EPOXY)
target_compile_definitions(cw_test_render PRIVATE CW_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
                                                  CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
