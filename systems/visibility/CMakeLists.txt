# The visibility system: VFC, stop-and-wait, CHC, CHC++, adaptive CHC and the oracle over the spatial
# hierarchy, and the error metrics against a ground-truth frame.
add_library(cw_visibility STATIC culler.cpp adaptive.cpp metrics.cpp image_error.cpp)
target_include_directories(cw_visibility PUBLIC ${PROJECT_SOURCE_DIR}/systems)
target_link_libraries(cw_visibility PUBLIC cw_render cw_spatial cw_gfx glm::glm)
