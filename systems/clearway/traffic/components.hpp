// The component every AI car entity carries: its handle in the traffic simulation and its type.
#pragma once

#include "clearway/traffic/simulation.hpp"

namespace cw::traffic {

struct TrafficCar {
  CarId id;
  VehicleType type = VehicleType::car;
  bool released = false;  // handed to physics (TrafficSystem::release): traffic no longer writes its pose
};

}  // namespace cw::traffic
