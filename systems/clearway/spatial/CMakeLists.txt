# The spatial hierarchy: static BVH, dynamic AABB tree, the combined scene hierarchy, queries
# and the ECS update system. Depends on engine/ only (DESIGN.md §2).
add_library(cw_spatial STATIC
  geometry.cpp
  tree_queries.cpp
  dynamic_tree.cpp
  tree_rebuild.cpp
  static_bvh.cpp
  scene_hierarchy.cpp
  spatial_update.cpp
  world_bounds.cpp
)
clearway_library(cw_spatial spatial)
target_include_directories(cw_spatial PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_spatial PUBLIC cw_core)
