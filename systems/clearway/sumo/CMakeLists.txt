# SUMO traffic over TraCI (libtraci from Debian's sumo package): a local or remote SUMO server's cars as
# entities, the ego written into SUMO, poses interpolated between SUMO's steps. Built when the TraCI
# client library and its headers are found (the top-level CMakeLists.txt sets CW_WITH_SUMO).
add_library(cw_sumo STATIC
  link.cpp
  libsumo_loader.cpp
  server.cpp
  sumo_traffic.cpp
  grid_scenario.cpp
)
clearway_library(cw_sumo sumo)
target_include_directories(cw_sumo PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(cw_sumo SYSTEM PRIVATE ${CW_TRACI_INCLUDE_DIR})
target_link_libraries(cw_sumo PUBLIC cw_core cw_road cw_traffic glm::glm PRIVATE ${CW_TRACI_LIBRARY} pugixml::pugixml Threads::Threads ${CMAKE_DL_LIBS})

# SUMO in this process (--traffic libsumo): libsumo (Debian's libsumocpp, the same API as libtraci) in a
# module that the program loads only when asked to, so that its ~220 libraries are not loaded by every
# run and its TraCI types never meet libtraci's in one symbol scope. Built beside the game's program.
find_library(CW_LIBSUMO_LIBRARY sumocpp)
if(CW_LIBSUMO_LIBRARY)
  add_library(clearway_libsumo MODULE libsumo_session.cpp)
  target_include_directories(clearway_libsumo PRIVATE ${PROJECT_SOURCE_DIR}/systems ${PROJECT_SOURCE_DIR}/engine)
  target_include_directories(clearway_libsumo SYSTEM PRIVATE ${CW_TRACI_INCLUDE_DIR})
  target_link_libraries(clearway_libsumo PRIVATE ${CW_LIBSUMO_LIBRARY} $<BUILD_INTERFACE:cw_options>)
  set_target_properties(clearway_libsumo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/game)
  target_compile_definitions(cw_sumo PRIVATE
    CW_LIBSUMO_MODULE_BUILT="$<TARGET_FILE:clearway_libsumo>"
    CW_LIBSUMO_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/clearway/libclearway_libsumo.so")
  add_dependencies(cw_sumo clearway_libsumo)
  if(CLEARWAY_INSTALL)
    install(TARGETS clearway_libsumo LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/clearway)
  endif()
else()
  message(STATUS "SUMO in process: off (no libsumocpp: Debian package 'sumo')")
endif()
