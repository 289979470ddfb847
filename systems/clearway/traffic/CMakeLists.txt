# Traffic AI: IDM car following and MOBIL lane changes on the road network's lane graph, spawning
# around the player, the ECS system that writes the AI cars' transforms, and the traffic benchmark.
add_library(cw_traffic STATIC
  idm.cpp
  mobil.cpp
  vehicle.cpp
  simulation.cpp
  simulation_step.cpp
  car_rows.cpp
  ring.cpp
  bench.cpp
  spawner.cpp
  traffic_system.cpp
)
clearway_library(cw_traffic traffic)
target_include_directories(cw_traffic PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_traffic PUBLIC cw_core cw_road glm::glm)
