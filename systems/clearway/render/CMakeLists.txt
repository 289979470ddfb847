# The render system: instanced drawing of visible Renderables, and the object-id pass.
set(shader_dir ${PROJECT_SOURCE_DIR}/assets/shaders)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
# "|" separates entries: a ";" list would be split into separate command-line arguments.
set(shader_files "scene_vert=${shader_dir}/scene.vert|scene_frag=${shader_dir}/scene.frag|ids_frag=${shader_dir}/ids.frag")
add_custom_command(OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${shader_files}" -DOUT=${embedded} -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${shader_dir}/scene.vert ${shader_dir}/scene.frag ${shader_dir}/ids.frag ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding shaders" VERBATIM)
add_library(cw_render STATIC renderer.cpp model_upload.cpp lines.cpp ${embedded})
clearway_library(cw_render render)
target_include_directories(cw_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_render PUBLIC cw_gfx cw_assets glm::glm PRIVATE PkgConfig::EPOXY)
