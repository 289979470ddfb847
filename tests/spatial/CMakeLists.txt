# Tests of systems/clearway/spatial: every query against brute force, random operation sequences with
# validate(), degenerate input, stable ids, and the ECS system in a real World.
cw_test(cw_test_spatial unit
  dynamic_tree_test.cpp
  static_bvh_test.cpp
  scene_hierarchy_test.cpp
  degenerate_test.cpp
  spatial_update_test.cpp
  frustum_coherence_test.cpp
  world_bounds_test.cpp
)
target_link_libraries(cw_test_spatial PRIVATE cw_spatial)

cw_bench(cw_bench_spatial spatial_bench.cpp)
target_link_libraries(cw_bench_spatial PRIVATE cw_spatial)
