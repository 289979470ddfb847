# The reusable engine, which knows nothing of cars. Split so that a target links only what it uses:
#   cw_core  platform/ and ecs/: no GL, no windowing (systems that only compute link just this)
#   cw_gfx   gfx/: GL context (GLFW window or headless EGL), shaders, PNG output
#   cw_engine  everything above
add_library(cw_core STATIC
  platform/assert.cpp
  platform/log.cpp
  platform/malloc_tuning.cpp
  ecs/world.cpp
  ecs/schedule.cpp
  ecs/fixed_step.cpp
)
target_include_directories(cw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_core PUBLIC cw_options)

add_library(cw_gfx STATIC
  gfx/gl_context.cpp
  gfx/shader.cpp
  gfx/image_io.cpp
)
target_link_libraries(cw_gfx PUBLIC cw_core PRIVATE PkgConfig::EPOXY OpenGL::EGL glfw PkgConfig::STB)

add_library(cw_engine INTERFACE)
target_link_libraries(cw_engine INTERFACE cw_core cw_gfx)
