cmake_minimum_required(VERSION 3.25)
project(clearway VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CW_WERROR "Treat warnings as errors" OFF)
option(CW_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(CW_FUZZ "Build the libFuzzer targets (clang; make fuzz sets the instrumentation flags)" OFF)
# Contract checks (CW_ASSERT): on in Debug builds by default, off in Release where the checked API
# reports errors as values instead (engine/platform/assert.hpp).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  option(CW_ASSERTS "Enable contract assertions" ON)
else()
  option(CW_ASSERTS "Enable contract assertions" OFF)
endif()

add_library(cw_options INTERFACE)
target_compile_options(cw_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -Wimplicit-fallthrough -Wmissing-declarations -Wformat=2)
if(CW_WERROR)
  target_compile_options(cw_options INTERFACE -Werror)
endif()
if(CW_ASSERTS)
  target_compile_definitions(cw_options INTERFACE CW_ASSERTS_ENABLED=1)
endif()
if(CW_SANITIZE)
  # GCC's `undefined` leaves out float-cast-overflow (a float converted to an integer it does not fit).
  target_compile_options(cw_options INTERFACE -fsanitize=address,undefined,float-cast-overflow
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  target_link_options(cw_options INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

enable_testing()
add_subdirectory(engine)
add_subdirectory(systems)
add_subdirectory(game)
add_subdirectory(tests)
