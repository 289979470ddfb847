# The driving game's HUD and pause menu (Dear ImGui 1.86 from Debian, with its GLFW and OpenGL 3 back
# ends) and the settings file (settings.json in the user's config directory). Headers:
# <clearway/hud/xxx.hpp>.
add_library(cw_hud STATIC hud.cpp settings.cpp)
clearway_library(cw_hud hud)
target_include_directories(cw_hud PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/game>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# ImGui's OpenGL 3 renderer loads GL through dlopen("libGL.so.1"): hence the dl libraries.
target_link_libraries(cw_hud PUBLIC cw_core
                      PRIVATE glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json PkgConfig::EPOXY ${CMAKE_DL_LIBS})
