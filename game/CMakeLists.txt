# The driving game: its libraries (the vehicle content, the HUD and the game itself: scenes, the frame
# loop, replay and the benchmarks, as clearway::content, clearway::hud and clearway::game), and, with
# CLEARWAY_BUILD_GAME, the clearway executable and its generated assets.
set(game_include $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(cw_content STATIC clearway/content/vehicle_shapes.cpp clearway/content/vehicle_def.cpp)
clearway_library(cw_content content)
target_include_directories(cw_content PUBLIC ${game_include})
target_link_libraries(cw_content PUBLIC cw_assets cw_physics glm::glm PRIVATE nlohmann_json::nlohmann_json)

# Its build folder is hud/: game/clearway in the build tree is the executable.
add_subdirectory(clearway/hud hud)

# The build id (cmake/build_id.cmake): checked at every build, rewritten only when the sources changed.
set(build_id_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp)
add_custom_target(cw_build_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${build_id_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${build_id_cpp}
  COMMENT "Checking the build id")

set(game_sources pipeline scene_systems scene_desc scene_build traffic_source ego handover laps culling_overlay camera_rig demo_scene road_scene bench_culling bench_report bench_targets replay frame_loop play_loop lap_timer scripted_driver soak)
list(TRANSFORM game_sources PREPEND clearway/game/)
list(TRANSFORM game_sources APPEND .cpp)
add_library(cw_game STATIC ${game_sources} ${build_id_cpp})
clearway_library(cw_game game)
add_dependencies(cw_game cw_build_id)
target_include_directories(cw_game PUBLIC ${game_include})
target_link_libraries(cw_game PUBLIC cw_engine cw_render cw_visibility cw_road cw_traffic cw_content cw_input
                      cw_hud glm::glm PRIVATE nlohmann_json::nlohmann_json glfw)
# Where shipped scenes and roads are found (assets_dir(), after the folders beside the executable and
# CLEARWAY_ASSETS): the install prefix's share/clearway, then this source tree.
if(CW_HAVE_SUMO)
  target_sources(cw_game PRIVATE clearway/game/bench_sumo.cpp)
  target_link_libraries(cw_game PUBLIC cw_sumo)
  target_compile_definitions(cw_game PUBLIC CW_WITH_SUMO=1)
endif()
target_compile_definitions(cw_game PRIVATE CW_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets"
                           CW_INSTALL_ASSETS="${CMAKE_INSTALL_FULL_DATADIR}/clearway"
                           CW_VERSION="${PROJECT_VERSION}")

if(CLEARWAY_BUILD_GAME)
  # Default vehicles and props are generated at build time into build/assets/ (not committed).
  add_executable(clearway-assetgen tools/assetgen.cpp)
  target_link_libraries(clearway-assetgen PRIVATE cw_content cw_options)
  set(generated_assets ${CMAKE_BINARY_DIR}/assets/vehicles/sedan.glb ${CMAKE_BINARY_DIR}/assets/vehicles/van.glb
      ${CMAKE_BINARY_DIR}/assets/vehicles/truck.glb
      ${CMAKE_BINARY_DIR}/assets/props/tree.glb ${CMAKE_BINARY_DIR}/assets/props/noise_barrier.glb
      ${CMAKE_BINARY_DIR}/assets/props/building.glb)
  add_custom_command(OUTPUT ${generated_assets}
    COMMAND clearway-assetgen --out ${CMAKE_BINARY_DIR}/assets
    DEPENDS clearway-assetgen
    COMMENT "Generating default vehicles and props")
  add_custom_target(default_assets ALL DEPENDS ${generated_assets})

  # The command line of every command (cli.hpp), with CLI11 (header-only).
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(clearway main.cpp cli.cpp cli_options.cpp)
  target_link_libraries(clearway PRIVATE cw_game cw_engine cw_traffic cw_physics cw_input cw_hud cw_options
                        CLI11::CLI11)
  add_dependencies(clearway default_assets)
endif()
