# `clearway demo --driver scripted`: the scripted driver takes the wheel of the player's car headless,
# prints its phase every second and writes a frame every second. -DEXE=clearway -DOUT=folder
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} demo --headless --driver scripted --scene highway --seconds 8
                        --resolution 160x90 --camera chase --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo --driver scripted exited with ${rc}: ${err}")
endif()
# It brakes to a standstill first, then launches: both phases show in the per-second lines, with the
# speed falling and then rising.
if(NOT out MATCHES "t +1 s +brake +[0-9.]+ km/h")
  message(FATAL_ERROR "no 'brake' phase at t = 1 s")
endif()
if(NOT out MATCHES "t +8 s +launch +[0-9.]+ km/h")
  message(FATAL_ERROR "no 'launch' phase at t = 8 s")
endif()
string(REGEX MATCH "t +8 s +launch +([0-9.]+) km/h" m "${out}")
if(CMAKE_MATCH_1 LESS 20)
  message(FATAL_ERROR "8 s in, the car is at ${CMAKE_MATCH_1} km/h: the launch did not accelerate it")
endif()
foreach(k RANGE 1 8)
  string(LENGTH "000${k}" n)
  math(EXPR start "${n} - 4")
  string(SUBSTRING "000${k}" ${start} 4 name)
  if(NOT EXISTS ${OUT}/second_${name}.png)
    message(FATAL_ERROR "no frame ${OUT}/second_${name}.png")
  endif()
endforeach()
