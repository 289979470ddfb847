# A moved or installed clearway finds its assets as an installed program does: the executable copied to
# PREFIX/bin with the assets in PREFIX/share/clearway, and again with them in assets/ beside it, drives
# the highway from there and not from the source tree.
#   -DEXE=clearway -DASSETS=source assets folder -DOUT=folder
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
