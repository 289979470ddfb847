# Tests of systems/clearway/road: geometry accuracy against independent references, the esmini files in
# ../shared/data/xodr, bad input and mutated files, projection, lane graph, meshes and the generator.
cw_test(cw_test_road unit
  geometry_test.cpp
  bad_input_test.cpp
  locator_test.cpp
  mesh_test.cpp
  generator_test.cpp
  border_test.cpp
  marking_test.cpp
  terrain_lod_test.cpp
  shortcut_test.cpp
)
target_link_libraries(cw_test_road PRIVATE cw_road)
# Shared test data lives beside the repository (../shared/data); tests skip with a message without it.
target_compile_definitions(cw_test_road PRIVATE CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                                                CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                CW_ROAD_ASSETS="${PROJECT_SOURCE_DIR}/assets/roads"
                                                CW_ROAD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

cw_bench(cw_bench_road road_bench.cpp)
target_link_libraries(cw_bench_road PRIVATE cw_road)
target_compile_definitions(cw_bench_road PRIVATE CW_ROAD_ASSETS="${PROJECT_SOURCE_DIR}/assets/roads")
