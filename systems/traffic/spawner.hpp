// Keeping traffic around the player: spawning and despawning AI cars so that every driving lane within a
// radius carries the scene's density (cars per km per lane), wherever the player drives.
//
// Each driving lane is sampled every `sample_step` m along u into engine-space points (lane centre, road
// elevation included). A lane's length inside the radius is the number of its samples within `radius`
// of the centre (straight-line distance in 3-D, so traffic behind a hill or a bend is kept too) times the
// sample step; its target count is density × that length. Every update:
//   - AI cars farther than radius × despawn_factor are despawned (released cars are left to physics),
//     and so are cars beyond the spawn band of a lane holding more than one car over its target (lanes
//     fed by traffic from outside the radius fill up otherwise);
//   - each lane short of its target gets cars, at most max_spawns_per_lane per update after the first
//     fill, placed at a random sample in the outer band of the radius (beyond spawn_band × radius) so
//     that cars appear far from the player, at the speed that suits the gap ahead (TrafficSim::spawn with
//     kMatchTraffic, which also refuses places where the car behind would brake harder than b_safe).
// The first update fills the whole radius uniformly. All draws come from the seed: deterministic.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

#include "traffic/simulation.hpp"

namespace cw::traffic {

struct DensityOptions {
  double cars_per_km_per_lane = 25.0;
  double van_fraction = 0.3;  // share of spawned vehicles that are vans, [0, 1]
  double radius = 2500.0;     // m around the player
  std::uint64_t seed = 1;
  double despawn_factor = 1.1;  // despawn beyond radius × this (hysteresis against spawn/despawn flicker)
  double spawn_band = 0.8;      // spawn beyond radius × this, once the first fill is done
  int max_spawns_per_lane = 3;  // per update, after the first fill
  double sample_step = 20.0;    // m between lane samples
};

bool validate(const DensityOptions& o, std::string& error);

class Spawner {
 public:
  // Samples every driving lane of the simulation's network. The simulation must outlive the spawner.
  Spawner(const TrafficSim& sim, const DensityOptions& options);

  // Despawns and spawns around `centre` (engine frame, m); the ids are appended to the two lists.
  void update(TrafficSim& sim, const glm::dvec3& centre, std::vector<CarId>& spawned,
              std::vector<CarId>& despawned);

  // Length of driving lanes within the radius of `centre` (m), and the AI cars there (from lane samples).
  double lane_length_within(const glm::dvec3& centre) const;
  std::size_t cars_within(const TrafficSim& sim, const glm::dvec3& centre) const;
  const DensityOptions& options() const { return options_; }

 private:
  // The engine-space sample of lane `node` nearest to u.
  const glm::dvec3& sample_at(int node, double u) const;
  double next_random();
  bool try_spawn(TrafficSim& sim, int node, double u, std::vector<CarId>& spawned);

  DensityOptions options_;
  std::vector<std::uint32_t> first_;  // per lane node: first sample (size nodes + 1; empty for non-driving)
  std::vector<glm::dvec3> samples_;
  std::vector<double> sample_u_;
  std::vector<int> counts_;                 // scratch: cars per lane node within the radius
  std::vector<int> targets_;                // scratch: cars wanted per lane node
  std::vector<std::pair<int, CarId>> far_;  // scratch: (lane node, car) beyond the spawn band
  std::vector<CarId> scratch_;              // scratch: live cars
  std::vector<std::uint32_t> band_;
  std::uint64_t rng_;
  bool filled_ = false;
};

}  // namespace cw::traffic
