# The road model (issue 4): OpenDRIVE 1.6 parsing, reference-line geometry, point queries, projection,
# the lane graph, road surface and terrain meshes in tiles, and the generator of the shipped scenes' roads.
find_package(pugixml REQUIRED)
add_library(cw_road STATIC
  fresnel.cpp
  geometry.cpp
  query.cpp
  xodr.cpp
)
target_include_directories(cw_road PUBLIC ${PROJECT_SOURCE_DIR}/systems)
target_link_libraries(cw_road PUBLIC cw_core cw_assets glm::glm PRIVATE pugixml::pugixml)
