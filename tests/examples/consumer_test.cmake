# Clearway as a package another project builds on (examples/consumer): install this build into a fresh
# prefix, configure and build the example against it with find_package(clearway CONFIG), and run it. The
# example registers a system of its own, drives a vehicle of its own for 120 headless frames and checks
# both. Also checks that the exported targets carry none of Clearway's warnings, -Werror or sanitizers.
# Inputs: -DBIN=<clearway build dir> -DSRC=<source dir> -DOUT=<scratch dir> -DGENERATOR=<cmake generator>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${OUT}")
set(prefix "${OUT}/prefix")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${BIN}" --prefix "${prefix}")
foreach(f include/clearway/ecs/world.hpp include/clearway/physics/car.hpp include/clearway/game/road_scene.hpp
          lib/cmake/clearway/clearwayConfig.cmake share/clearway/scenes/highway.json bin/clearway)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# Public headers live under include/clearway/ only: nothing else at the top of include/.
file(GLOB top RELATIVE "${prefix}/include" "${prefix}/include/*")
if(NOT top STREQUAL "clearway")
  message(FATAL_ERROR "include/ holds more than clearway/: ${top}")
endif()
file(GLOB target_files "${prefix}/lib/cmake/clearway/clearwayTargets*.cmake")
foreach(f ${target_files})
  file(READ "${f}" text)
  if(text MATCHES "-Werror|-Wall|-fsanitize|cw_options")
    message(FATAL_ERROR "${f} passes Clearway's own build options on to consumers: ${CMAKE_MATCH_0}")
  endif()
endforeach()

run("configuring the example" ${CMAKE_COMMAND} -S "${SRC}/examples/consumer" -B "${OUT}/build" -G "${GENERATOR}"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run("building the example" ${CMAKE_COMMAND} --build "${OUT}/build" -j2)
# Run from elsewhere, with no CLEARWAY_ASSETS: the package config tells the example where the assets are.
unset(ENV{CLEARWAY_ASSETS})
run("the example" "${OUT}/build/clearway_example")
message(STATUS "${run_output}")
if(NOT run_output MATCHES "example_odometer ran [0-9]+ times")
  message(FATAL_ERROR "the example did not report its system")
endif()
