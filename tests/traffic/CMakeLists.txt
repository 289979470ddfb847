# Tests of systems/clearway/traffic: IDM equilibrium, ring-road convergence, MOBIL decisions, lane-change
# continuity, long runs without collisions, determinism, and spawning around a moving player.
cw_test(cw_test_traffic unit
  idm_test.cpp
  ring_test.cpp
  mobil_test.cpp
  lane_end_test.cpp
  traffic_system_test.cpp
  leader_query_test.cpp
  pose_test.cpp
  car_state_test.cpp
  step_threads_test.cpp
  search_test.cpp
)
target_link_libraries(cw_test_traffic PRIVATE cw_traffic cw_road)
target_compile_definitions(cw_test_traffic PRIVATE CW_ROAD_ASSETS="${PROJECT_SOURCE_DIR}/assets/roads"
                                                   CW_ROAD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/road/data")
