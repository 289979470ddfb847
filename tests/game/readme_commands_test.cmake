# Every clearway command the README shows runs: each `build/game/clearway ...` (and `xvfb-run -a
# build/game/clearway ...`) span in README.md, in the order written, with options appended that make it
# small (few frames, small sizes, a scratch output folder; the command line takes the last value of an
# option given twice). Each must exit 0. A documented command that does not parse or does not run fails
# the suite. `make ...` lines are not run here: make test is this suite, and CI runs make fuzz.
# Inputs: -DEXE=<clearway> -DREADME=<README.md> -DOUT=<scratch dir>
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(READ "${README}" text)
string(REGEX MATCHALL "`(xvfb-run -a )?build/game/clearway[^`]*`" spans "${text}")
list(LENGTH spans n)
if(n LESS 8)
  message(FATAL_ERROR "README.md shows ${n} clearway commands; expected the table's (at least 8)")
endif()
find_program(XVFB_RUN xvfb-run)
set(ENV{XDG_CONFIG_HOME} "${OUT}/config")  # play reads and writes its settings here, not in the user's
set(i 0)
foreach(span ${spans})
  math(EXPR i "${i} + 1")
  string(REGEX REPLACE "^`|`$" "" command "${span}")
  separate_arguments(args UNIX_COMMAND "${command}")
  set(prefix)
  list(GET args 0 first)
  if(first STREQUAL "xvfb-run")
    if(NOT XVFB_RUN)
      message(FATAL_ERROR "README command ${i} needs xvfb-run, which is not installed (make test installs it): ${command}")
    endif()
    set(prefix ${XVFB_RUN} -a -e "${OUT}/xvfb_${i}.log")
    list(REMOVE_AT args 0 1)
  endif()
  list(REMOVE_AT args 0)  # build/game/clearway
  # The recording the README names lives in the scratch folder.
  list(TRANSFORM args REPLACE "^drive\\.cwrec$" "${OUT}/drive.cwrec")
  set(dir "${OUT}/run_${i}")
  set(small)
  list(LENGTH args nargs)
  set(sub "")
  if(nargs GREATER 0)
    list(GET args 0 sub)
  endif()
  if(sub STREQUAL "bench")
    list(GET args 1 what)
    if(what STREQUAL "culling")
      set(small --frames 2 --warmup 1 --speeds 60 --algorithms none,chc++,adaptive --resolution 160x90
                --truth-every 1 --no-plots --out ${dir})
    elseif(what STREQUAL "traffic")
      # The SUMO options (--warmup-steps, --frames, --rounds, --resolution) serve --backend sumo and are
      # accepted without it.
      set(small --sizes 200 --steps 5 --hour-seconds 2 --hour-cars 50 --warmup-steps 2 --frames 3 --rounds 1
                --resolution 160x90 --out ${dir})
    elseif(what STREQUAL "physics")
      set(small --quick --out ${dir})
    endif()
  elseif(sub STREQUAL "play")
    # At the wheel in a window the simulation keeps wall-clock time, and a small window can run at several
    # hundred frames a second: 600 frames are at least two seconds (a state hash each) for the replay.
    set(small --frames 600 --resolution 160x90)
  elseif(sub STREQUAL "replay")
    set(small --resolution 160x90)
  else()  # demo or the bare command: a few frames
    set(small --frames 3 --resolution 160x90 --out ${dir})
  endif()
  message(STATUS "README command ${i}: ${command}")
  execute_process(COMMAND ${prefix} "${EXE}" ${args} ${small} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 300)
  file(WRITE "${OUT}/command_${i}.log" "${command}\nexit ${rc}\n${out}\n${err}")
  # xvfb-run -a can lose a race for a display number to another test's server starting at the same time;
  # that is the virtual display failing, not the command: start it once more.
  if(NOT rc EQUAL 0 AND prefix AND EXISTS "${OUT}/xvfb_${i}.log")
    file(READ "${OUT}/xvfb_${i}.log" xvfb_log)
    if(xvfb_log MATCHES "[Ss]erver is already active|could not open|Xvfb failed to start")
      message(STATUS "README command ${i}: the virtual display did not start (${xvfb_log}); once more")
      execute_process(COMMAND ${prefix} "${EXE}" ${args} ${small} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                      ERROR_VARIABLE err TIMEOUT 300)
    endif()
  endif()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "README command ${i} failed (exit ${rc}): ${command}\n  run as: ${EXE} ${args} ${small}\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "all ${n} clearway commands in README.md ran")
