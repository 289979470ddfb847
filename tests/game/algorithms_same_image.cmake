# Runs scene SCENE headless for FRAMES frames once per visibility algorithm and checks that every final frame is the same
# file, byte for byte, as the frame drawn with `none` (llvmpipe renders deterministically; the
# conservative algorithms and the oracle draw every visible car, and only those are visible).
foreach(algorithm none vfc stop-and-wait chc chc++ oracle)
  set(dir ${OUT}/${algorithm})
  file(REMOVE_RECURSE ${dir})
  execute_process(COMMAND ${EXE} --headless --frames ${FRAMES} --resolution 320x180 --scene ${SCENE}
                          --algorithm ${algorithm} --out ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "clearway --algorithm ${algorithm} exited with ${rc}")
  endif()
  if(NOT algorithm STREQUAL "none")
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/none/smoke.png ${dir}/smoke.png RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      message(FATAL_ERROR "the ${algorithm} frame differs from the none frame")
    endif()
  endif()
endforeach()
