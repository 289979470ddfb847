# The reusable engine, which knows nothing of cars. Headers are included as <clearway/ecs/world.hpp> and
# so on. Split so that a target links only what it uses:
#   clearway::core    platform/, ecs/, math/, scene/: no GL, no windowing (systems that only compute link
#                     just this)
#   clearway::gfx     gfx/: GL context (GLFW window or headless EGL), device and typed handles, queries,
#                     PNG I/O
#   clearway::assets  assets/: meshes, glTF loading, generators (no GL)
#   clearway::input   input/: keyboard, gamepad and steering wheels, force feedback, recordings
#   clearway::engine  all of the above
add_library(cw_core STATIC
  clearway/platform/assert.cpp
  clearway/platform/log.cpp
  clearway/platform/json_text.cpp
  clearway/platform/malloc_tuning.cpp
  clearway/platform/process.cpp
  clearway/platform/status.cpp
  clearway/platform/user_files.cpp
  clearway/platform/workers.cpp
  clearway/ecs/world.cpp
  clearway/ecs/schedule.cpp
  clearway/ecs/fixed_step.cpp
)
clearway_library(cw_core core)
target_include_directories(cw_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(cw_core PUBLIC cxx_std_20)
target_link_libraries(cw_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads)
# Headers change with the contract checks (engine/clearway/platform/assert.hpp), so whoever includes them
# must see the same setting.
if(CW_ASSERTS)
  target_compile_definitions(cw_core PUBLIC CW_ASSERTS_ENABLED=1)
endif()

add_library(cw_gfx STATIC
  clearway/gfx/gl_context.cpp
  clearway/gfx/shader.cpp
  clearway/gfx/image_io.cpp
  clearway/gfx/device.cpp
  clearway/gfx/query_pool.cpp
  clearway/gfx/debug_output.cpp
)
clearway_library(cw_gfx gfx)
target_link_libraries(cw_gfx PUBLIC cw_core glm::glm PRIVATE PkgConfig::EPOXY OpenGL::EGL glfw PkgConfig::STB)

# assets/: CPU-side meshes and their loaders and generators.
add_library(cw_assets STATIC
  clearway/assets/mesh_data.cpp
  clearway/assets/gltf.cpp
  clearway/assets/lod.cpp
)
clearway_library(cw_assets assets)
target_link_libraries(cw_assets PUBLIC cw_core PRIVATE TinyGLTF::TinyGLTF OpenMeshCore OpenMeshTools)

add_library(cw_engine INTERFACE)
clearway_library(cw_engine engine)
# OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside its own headers when
# optimising with sanitizers (a known false positive of value-initialised VectorT temporaries).
set_source_files_properties(clearway/assets/lod.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# input/: devices (keyboard, gamepad, steering wheels over hidapi) and force feedback, in its own folder.
add_subdirectory(clearway/input)
target_link_libraries(cw_engine INTERFACE cw_core cw_gfx cw_assets cw_input)
