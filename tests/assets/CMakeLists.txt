cw_test(cw_test_assets unit gltf_test.cpp lod_test.cpp)
target_link_libraries(cw_test_assets PRIVATE cw_assets nlohmann_json::nlohmann_json)
# Shared test data lives beside the repository (../shared/data); tests skip with a message without it.
target_compile_definitions(cw_test_assets PRIVATE CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                                                  CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
