# Tests of systems/clearway/physics: accuracy against closed forms (braking, coast-down, steady circle,
# energy, rest on a slope), numerical stress (step sizes, speed, hitches, far from the origin, landings),
# collisions and contacts (no energy gained, no car launched), the automatic gearbox, the ECS system, and
# the shipped vehicle definitions driven through content.
cw_test(cw_test_physics unit
  accuracy_test.cpp
  stress_test.cpp
  collision_test.cpp
  system_test.cpp
  manoeuvre_test.cpp
  barrier_test.cpp
  ground_test.cpp
  contact_test.cpp
)
target_link_libraries(cw_test_physics PRIVATE cw_physics cw_content)
target_compile_definitions(cw_test_physics PRIVATE CW_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                                                   CW_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                                                   CW_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")


# Run time against error for each step size (make bench BENCH=physics).
cw_bench(cw_bench_physics physics_bench.cpp)
target_link_libraries(cw_bench_physics PRIVATE cw_physics)
target_compile_definitions(cw_bench_physics PRIVATE CW_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
