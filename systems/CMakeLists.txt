# One folder per system, each over component arrays and depending only on engine/ (DESIGN.md §2).
foreach(system spatial render road visibility physics traffic)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${system}/CMakeLists.txt)
    add_subdirectory(${system})
  endif()
endforeach()
