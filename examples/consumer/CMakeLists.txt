# A project of its own that uses Clearway as an installed package:
#   cmake --install <clearway build> --prefix <prefix>
#   cmake -S examples/consumer -B <dir> -DCMAKE_PREFIX_PATH=<prefix> && cmake --build <dir> && <dir>/clearway_example
cmake_minimum_required(VERSION 3.25)
project(clearway_example LANGUAGES CXX)

find_package(clearway 0.1 CONFIG REQUIRED)

add_executable(clearway_example main.cpp)
target_link_libraries(clearway_example PRIVATE clearway::game)
# The example's own vehicle (a JSON and the glTF beside it), outside Clearway's assets; and where the
# package installed those assets (scenes, roads, the shipped vehicles).
target_compile_definitions(clearway_example PRIVATE
  EXAMPLE_VEHICLE="${CMAKE_CURRENT_SOURCE_DIR}/vehicles/pickup.json"
  CLEARWAY_ASSETS_DIR="${clearway_ASSETS_DIR}")
