# The driving game's HUD and pause menu (Dear ImGui 1.86 from Debian, with its GLFW and OpenGL 3 back
# ends) and the settings file (settings.json in the user's config directory). Headers: "hud/xxx.hpp".
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(cw_hud STATIC hud.cpp settings.cpp)
target_include_directories(cw_hud PUBLIC ${PROJECT_SOURCE_DIR}/game)
# ImGui's OpenGL 3 renderer loads GL through dlopen("libGL.so.1"): hence the dl libraries.
target_link_libraries(cw_hud PUBLIC cw_core
                      PRIVATE glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json PkgConfig::EPOXY ${CMAKE_DL_LIBS})
