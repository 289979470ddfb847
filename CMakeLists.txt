cmake_minimum_required(VERSION 3.25)
project(clearway VERSION 0.1.0 LANGUAGES CXX)

# Clearway is a driving simulator and the engine module beneath it. At the top level it builds everything;
# as a subproject (add_subdirectory) it builds only its libraries, with its own warnings and sanitizers kept
# to its own targets. `cmake --install` installs the libraries, their headers under include/clearway/, a
# package config for find_package(clearway CONFIG), and the game with its assets.
option(CLEARWAY_BUILD_GAME "Build the clearway executable and its generated assets" ${PROJECT_IS_TOP_LEVEL})
option(CLEARWAY_BUILD_TESTS "Build the tests and benchmarks (needs the game)" ${PROJECT_IS_TOP_LEVEL})
option(CLEARWAY_INSTALL "Generate install rules and the package config" ${PROJECT_IS_TOP_LEVEL})
option(CW_WERROR "Treat warnings as errors" OFF)
option(CW_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(CW_FUZZ "Build the libFuzzer targets (clang; make fuzz sets the instrumentation flags)" OFF)

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()
# Contract checks (CW_ASSERT): on in Debug builds by default, off in Release where the checked API
# reports errors as values instead (engine/clearway/platform/assert.hpp).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  option(CW_ASSERTS "Enable contract assertions" ON)
else()
  option(CW_ASSERTS "Enable contract assertions" OFF)
endif()

# Clearway's own compile options: linked PRIVATE (clearway_library below, and each executable), so a
# project that uses Clearway never inherits its warnings, -Werror or sanitizers.
add_library(cw_options INTERFACE)
target_compile_options(cw_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -Wimplicit-fallthrough -Wmissing-declarations -Wformat=2)
if(CW_WERROR)
  target_compile_options(cw_options INTERFACE -Werror)
endif()
if(CW_SANITIZE)
  # GCC's `undefined` leaves out float-cast-overflow (a float converted to an integer it does not fit).
  target_compile_options(cw_options INTERFACE -fsanitize=address,undefined,float-cast-overflow
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  target_link_options(cw_options INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()

include(GNUInstallDirs)
# clearway_library(TARGET NAME): TARGET becomes clearway::NAME, inside this tree (an ALIAS) and for
# consumers of the installed package (its export name). Clearway's options stay private to it.
function(clearway_library target name)
  add_library(clearway::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:cw_options>)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set_property(GLOBAL APPEND PROPERTY CLEARWAY_LIBRARIES ${target})
endfunction()

find_package(PkgConfig REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(pugixml REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(Threads REQUIRED)

# SUMO traffic (systems/clearway/sumo) needs the TraCI client of Debian's sumo package, which ships no
# CMake or pkg-config files: the header and the library are looked for directly.
option(CLEARWAY_WITH_SUMO "Build the SUMO traffic back end when libtracicpp is found" ON)
set(CW_HAVE_SUMO OFF)
if(CLEARWAY_WITH_SUMO)
  find_path(CW_TRACI_INCLUDE_DIR libsumo/libtraci.h)
  find_library(CW_TRACI_LIBRARY tracicpp)
  if(CW_TRACI_INCLUDE_DIR AND CW_TRACI_LIBRARY)
    set(CW_HAVE_SUMO ON)
  else()
    message(STATUS "SUMO traffic: off (no libsumo/libtraci.h or libtracicpp: Debian package 'sumo')")
  endif()
endif()

add_subdirectory(engine)
add_subdirectory(systems)
add_subdirectory(game)

if(CLEARWAY_BUILD_TESTS)
  if(NOT CLEARWAY_BUILD_GAME)
    message(FATAL_ERROR "CLEARWAY_BUILD_TESTS needs CLEARWAY_BUILD_GAME: the tests drive the game")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()

if(CLEARWAY_INSTALL)
  include(cmake/install.cmake)
endif()
