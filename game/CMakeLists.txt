# The driving game, its content generators and its command line.
add_library(cw_content STATIC content/vehicle_shapes.cpp content/vehicle_def.cpp)
target_include_directories(cw_content PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_content PUBLIC cw_assets cw_physics glm::glm PRIVATE nlohmann_json::nlohmann_json)

add_subdirectory(hud)

# Default vehicles and props are generated at build time into build/assets/ (not committed).
add_executable(clearway-assetgen tools/assetgen.cpp)
target_link_libraries(clearway-assetgen PRIVATE cw_content)
set(generated_assets ${CMAKE_BINARY_DIR}/assets/vehicles/sedan.glb ${CMAKE_BINARY_DIR}/assets/vehicles/van.glb
    ${CMAKE_BINARY_DIR}/assets/vehicles/truck.glb
    ${CMAKE_BINARY_DIR}/assets/props/tree.glb ${CMAKE_BINARY_DIR}/assets/props/noise_barrier.glb
    ${CMAKE_BINARY_DIR}/assets/props/building.glb)
add_custom_command(OUTPUT ${generated_assets}
  COMMAND clearway-assetgen --out ${CMAKE_BINARY_DIR}/assets
  DEPENDS clearway-assetgen
  COMMENT "Generating default vehicles and props")
add_custom_target(default_assets ALL DEPENDS ${generated_assets})

# The build id (cmake/build_id.cmake): checked at every build, rewritten only when the sources changed.
set(build_id_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp)
add_custom_target(cw_build_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${build_id_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${build_id_cpp}
  COMMENT "Checking the build id")

add_library(cw_game STATIC demo_scene.cpp road_scene.cpp bench_culling.cpp bench_targets.cpp replay.cpp
  play_loop.cpp lap_timer.cpp scripted_driver.cpp soak.cpp ${build_id_cpp})
add_dependencies(cw_game cw_build_id)
target_include_directories(cw_game PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_game PUBLIC cw_engine cw_render cw_visibility cw_road cw_traffic cw_content cw_input
                      cw_hud glm::glm PRIVATE nlohmann_json::nlohmann_json glfw)
# Where shipped scenes and roads are found when CLEARWAY_ASSETS is not set.
target_compile_definitions(cw_game PRIVATE CW_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets"
                           CW_VERSION="${PROJECT_VERSION}")

add_executable(clearway main.cpp)
target_link_libraries(clearway PRIVATE cw_game cw_engine cw_traffic cw_physics cw_input cw_hud)
add_dependencies(clearway default_assets)

# cmake --install: the game in bin/ and its assets in share/clearway/, where assets_dir() looks first for
# an installed program (the vehicles' and props' models are generated in memory, so assets/ is all it needs).
include(GNUInstallDirs)
install(TARGETS clearway RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/clearway)
