# Vehicle physics: 6-DOF rigid-body cars on ray-cast spring/damper suspensions, Pacejka tyres
# with transient slip, drivetrain, brakes, aerodynamics, box collisions and the ECS "physics" system.
add_library(cw_physics STATIC
  vehicle_params.cpp
  pacejka.cpp
  ground.cpp
  drivetrain.cpp
  car.cpp
  rk4.cpp
  collision.cpp
  barriers.cpp
  guardrails.cpp
  physics_system.cpp
  manoeuvres.cpp
  bench.cpp
)
clearway_library(cw_physics physics)
target_include_directories(cw_physics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/systems> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cw_physics PUBLIC cw_core cw_road glm::glm)
