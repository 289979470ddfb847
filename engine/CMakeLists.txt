# cw_engine: the reusable core. It knows nothing of cars.
add_library(cw_engine STATIC
  platform/assert.cpp
  platform/log.cpp
  platform/malloc_tuning.cpp
  ecs/world.cpp
  ecs/schedule.cpp
  ecs/fixed_step.cpp
  gfx/gl_context.cpp
  gfx/shader.cpp
  gfx/image_io.cpp
)
target_include_directories(cw_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_engine
  PUBLIC cw_options
  PRIVATE PkgConfig::EPOXY OpenGL::EGL glfw PkgConfig::STB)
