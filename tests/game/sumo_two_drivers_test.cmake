# The README's two drivers on one SUMO server, run as written there (README.md, "SUMO traffic"): the
# fenced block's `sumo ...` line and its two `build/game/clearway play ...` lines, started together
# (a pipeline, so they run side by side) with the port replaced by a random one, small windows and a few
# hundred frames. Each must exit 0 and no driver may report a SUMO failure. Run under xvfb-run, which gives
# both windows one display.
# Inputs: -DEXE=<clearway> -DREADME=<README.md> -DSRC=<source root> -DOUT=<scratch dir>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(READ "${README}" text)
string(REGEX MATCH "\n(sumo -c [^\n]*)\n(build/game/clearway play [^\n]*)\n(build/game/clearway play [^\n]*)\n" block "${text}")
if(NOT block)
  message(FATAL_ERROR "README.md shows no block of a `sumo` line and two `clearway play` lines")
endif()
set(server "${CMAKE_MATCH_1}")
set(driver1 "${CMAKE_MATCH_2}")
set(driver2 "${CMAKE_MATCH_3}")
string(RANDOM LENGTH 4 ALPHABET 0123456789 r)
math(EXPR port "20000 + ${r}")
foreach(v server driver1 driver2)
  string(REPLACE "8813" "${port}" ${v} "${${v}}")
  separate_arguments(${v} UNIX_COMMAND "${${v}}")
endforeach()
list(REMOVE_AT driver1 0)
list(REMOVE_AT driver2 0)
set(small --frames 300 --resolution 160x90)
set(ENV{XDG_CONFIG_HOME} "${OUT}/config")
if(NOT DEFINED ENV{SUMO_HOME} AND EXISTS /usr/share/sumo/data)
  set(ENV{SUMO_HOME} /usr/share/sumo)
endif()
message(STATUS "server: ${server}")
message(STATUS "driver 1: ${driver1}")
message(STATUS "driver 2: ${driver2}")
execute_process(COMMAND ${server}
                COMMAND "${EXE}" ${driver1} ${small}
                COMMAND "${EXE}" ${driver2} ${small}
                WORKING_DIRECTORY "${SRC}" RESULTS_VARIABLE rcs OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
file(WRITE "${OUT}/log.txt" "${rcs}\n${out}\n${err}")
list(GET rcs 1 rc1)
list(GET rcs 2 rc2)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "the two drivers did not both run (exit codes ${rcs}: server, driver 1, driver 2)\n${out}\n${err}")
endif()
if(err MATCHES "SUMO at [^\n]*")
  message(FATAL_ERROR "a driver reported a SUMO failure: ${CMAKE_MATCH_0}")
endif()
message(STATUS "two drivers on one SUMO server ran (exit codes ${rcs})")
