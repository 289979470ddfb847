# The reusable engine, which knows nothing of cars. Split so that a target links only what it uses:
#   cw_core  platform/ and ecs/: no GL, no windowing (systems that only compute link just this)
#   cw_gfx   gfx/: GL context (GLFW window or headless EGL), device and typed handles, queries, PNG I/O
#   cw_assets  assets/: meshes, glTF loading, generators (no GL)
#   cw_engine  everything above
add_library(cw_core STATIC
  platform/assert.cpp
  platform/log.cpp
  platform/json_text.cpp
  platform/malloc_tuning.cpp
  platform/process.cpp
  platform/user_files.cpp
  ecs/world.cpp
  ecs/schedule.cpp
  ecs/fixed_step.cpp
)
target_include_directories(cw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_core PUBLIC glm::glm nlohmann_json::nlohmann_json)
target_link_libraries(cw_core PUBLIC cw_options)

add_library(cw_gfx STATIC
  gfx/gl_context.cpp
  gfx/shader.cpp
  gfx/image_io.cpp
  gfx/device.cpp
  gfx/query_pool.cpp
  gfx/debug_output.cpp
)
target_link_libraries(cw_gfx PUBLIC cw_core glm::glm PRIVATE PkgConfig::EPOXY OpenGL::EGL glfw PkgConfig::STB)

# assets/: CPU-side meshes and their loaders and generators.
add_library(cw_assets STATIC
  assets/mesh_data.cpp
  assets/gltf.cpp
  assets/lod.cpp
)
target_link_libraries(cw_assets PUBLIC cw_core PRIVATE TinyGLTF::TinyGLTF OpenMeshCore OpenMeshTools)

add_library(cw_engine INTERFACE)
target_link_libraries(cw_engine INTERFACE cw_core cw_gfx cw_assets)
# OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside its own headers when
# optimising with sanitizers (a known false positive of value-initialised VectorT temporaries).
set_source_files_properties(assets/lod.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# input/: devices (keyboard, gamepad, steering wheels over hidapi) and force feedback, in its own folder.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/input/CMakeLists.txt)
  add_subdirectory(input)
endif()
