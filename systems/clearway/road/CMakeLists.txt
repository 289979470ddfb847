# The road model: OpenDRIVE 1.6 parsing, reference-line geometry, point queries, projection,
# the lane graph, road surface and terrain meshes in tiles, and the generator of the shipped scenes' roads.
add_library(cw_road STATIC
  fresnel.cpp
  geometry.cpp
  query.cpp
  xodr.cpp
  network.cpp
  locator.cpp
  lane_graph.cpp
  tiles.cpp
  surface.cpp
  terrain.cpp
  scene_tiles.cpp
  generator.cpp
)
clearway_library(cw_road road)
target_include_directories(cw_road PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_road PUBLIC cw_core cw_assets glm::glm PRIVATE pugixml::pugixml)

# clearway-xodrgen: writes the shipped scenes' road networks (assets/roads/*.xodr are its output).
if(CLEARWAY_BUILD_GAME)
  add_executable(clearway-xodrgen tools/xodr_gen.cpp)
  target_link_libraries(clearway-xodrgen PRIVATE cw_road cw_options)
endif()
