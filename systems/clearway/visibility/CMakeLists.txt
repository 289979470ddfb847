# The visibility system: VFC, stop-and-wait, CHC, CHC++, adaptive CHC and the oracle over the spatial
# hierarchy, and the error metrics against a ground-truth frame.
add_library(cw_visibility STATIC culler.cpp traversals.cpp adaptive.cpp metrics.cpp image_error.cpp)
clearway_library(cw_visibility visibility)
target_include_directories(cw_visibility PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_visibility PUBLIC cw_render cw_spatial cw_gfx glm::glm)
