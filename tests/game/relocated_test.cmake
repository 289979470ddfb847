# A moved or installed clearway finds its assets as an installed program does: the executable copied to
# PREFIX/bin with the assets in PREFIX/share/clearway, again with them in assets/ beside it, and what
# `cmake --install` puts in a prefix each drive the highway from there and not from the source tree.
#   -DEXE=clearway -DASSETS=source assets folder -DBUILD=build folder -DOUT=folder
foreach(layout share beside)
  set(prefix ${OUT}/${layout})
  file(REMOVE_RECURSE ${prefix})
  file(MAKE_DIRECTORY ${prefix}/bin)
  file(COPY ${EXE} DESTINATION ${prefix}/bin)
  if(layout STREQUAL "share")
    set(data ${prefix}/share/clearway)
  else()
    set(data ${prefix}/bin/assets)
  endif()
  file(MAKE_DIRECTORY ${data})
  file(COPY ${ASSETS}/ DESTINATION ${data})
  get_filename_component(name ${EXE} NAME)
  execute_process(COMMAND ${prefix}/bin/${name} demo --headless --frames 2 --resolution 160x90 --out ${prefix}/out
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "scene 'highway' \\(${data}/roads/highway.xodr\\)")
    message(FATAL_ERROR "${layout}: exit ${rc}, expected the scene read from ${data}; got: ${out}${err}")
  endif()
  message("${layout}: read the scene from ${data}")
endforeach()

set(prefix ${OUT}/installed)
file(REMOVE_RECURSE ${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${prefix}: exit ${rc}: ${err}")
endif()
execute_process(COMMAND ${prefix}/bin/clearway demo --headless --frames 2 --resolution 160x90 --out ${prefix}/out
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "scene 'highway' \\(${prefix}/share/clearway/roads/highway.xodr\\)")
  message(FATAL_ERROR "installed: exit ${rc}, expected the scene read from ${prefix}/share/clearway; got: ${out}${err}")
endif()
message("installed: read the scene from ${prefix}/share/clearway")
