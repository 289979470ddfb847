// A traffic car's state as ECS components: where it is on its lane, how fast it goes, its lane change,
// its vehicle and its route. The embedded traffic (simulation.hpp) keeps every car's state here, on the
// car's own entity (the player's car carries them too, as the obstacle the AI sees), and declares the
// six pools one group, so rows [0, n) of each are the same cars in the same order: the simulation's
// passes walk contiguous arrays. What a step reads for every car is kept apart from what it seldom reads
// (Route), so that the arrays a pass walks stay small.
//
// The simulation owns these components: it adds them when a car is spawned, writes them every step and
// destroys the entity when the car is despawned. Others may read them (world.view<LanePlace,
// LaneSpeed>()), and must not add, remove or write them.
#pragma once

#include <cstdint>

namespace cw::traffic {

// Lane position, in two parts: the lane node the car is on, the node being left during a lane change
// (`from`) and the node before this one on its way (`prev_lane`, where its centre may still be), −1 for
// none; and u (m), the front bumper's distance along the node from where traffic enters it
// (simulation.hpp). u has a pool of its own, packed: the lane lists' searches and sorts read it for
// every car.
struct LanePlace {
  std::int32_t lane = -1, from = -1, prev_lane = -1;
};
struct LaneOffset {
  double u = 0;
};

// Speed (m/s) and the acceleration (m/s²) of the last step; v0 is the desired speed on this road.
struct LaneSpeed {
  double v = 0, acc = 0, v0 = 0;
};

// The lateral move of a lane change: offset (m, to the driver's left of the target lane's centre) now
// and at its start, the time into it (s, −1 when not changing) and the wait (s) before MOBIL may move the
// car again.
struct LaneChange {
  double t = -1, cooldown = 0, lat = 0, lat0 = 0;
};

// The vehicle: its length (m), its type (VehicleType) and the simulation's flags for it (alive, driven
// from outside, the ego), read for every car in every step.
struct Driver {
  double length = 0;
  std::uint8_t type = 0;
  std::uint8_t flags = 0;
};

// What the step seldom reads, apart from the rest: the route seed (junction choices), the driver's
// desired-speed factor, and the simulation's slot of the car (its CarId index).
struct Route {
  std::uint64_t seed = 0;
  double factor = 1;
  std::uint32_t slot = 0;
};

}  // namespace cw::traffic
