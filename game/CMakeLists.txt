# The driving game and its command line.
add_library(cw_game STATIC demo_scene.cpp)
target_include_directories(cw_game PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cw_game PUBLIC cw_engine cw_render glm::glm)

add_executable(clearway main.cpp)
target_link_libraries(clearway PRIVATE cw_game cw_engine)
