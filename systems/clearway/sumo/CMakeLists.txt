# SUMO traffic over TraCI (libtraci from Debian's sumo package): a local or remote SUMO server's cars as
# entities, the ego written into SUMO, poses interpolated between SUMO's steps. Built when the TraCI
# client library and its headers are found (the top-level CMakeLists.txt sets CW_WITH_SUMO).
add_library(cw_sumo STATIC
  link.cpp
  server.cpp
  sumo_traffic.cpp
  grid_scenario.cpp
)
clearway_library(cw_sumo sumo)
target_include_directories(cw_sumo PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(cw_sumo SYSTEM PRIVATE ${CW_TRACI_INCLUDE_DIR})
target_link_libraries(cw_sumo PUBLIC cw_core cw_road cw_traffic glm::glm PRIVATE ${CW_TRACI_LIBRARY} pugixml::pugixml Threads::Threads)
