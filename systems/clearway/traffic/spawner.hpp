// Keeping traffic around the player: spawning and despawning AI cars so that every driving lane within a
// radius carries the scene's density (cars per km per lane), wherever the player drives.
//
// Each driving lane is sampled every `sample_step` m along u into engine-space points (lane centre, road
// elevation included). A lane's length inside the radius is the number of its samples within `radius`
// of the centre (straight-line distance in 3-D, so traffic behind a hill or a bend is kept too) times the
// sample step. Lanes are grouped into corridors (joined by successor links and by same-direction
// neighbour lanes of a section), and each corridor's target is density × its lanes' length inside the
// radius: traffic flows from lane to lane and changes lanes, so per-lane targets starve the lanes it
// leaves. Every update:
//   - AI cars farther than radius × despawn_factor are despawned (released cars are left to physics),
//     and so are the most crowded cars of the spawn band of a corridor holding more than one car over
//     its target (corridors fed by traffic from outside the radius fill up otherwise);
//   - each corridor short of its target gets cars, at most max_spawns_per_lane per lane per update, into
//     the widest gaps of the outer band (beyond spawn_band × radius, ahead and behind) and, only where
//     the band has no gap of half the spacing, the widest gaps beyond inner_spawn × radius. At 25
//     cars/km/lane IDM traffic is near capacity: where it leaves the radius into empty road it discharges
//     to ~15 cars/km/lane, and the band alone cannot make up for that. A new car gets the speed of the
//     traffic around it (its leader's, its follower's, between, or free), whichever asks least braking;
//     a place where it or the car behind would brake harder than b_safe is refused.
// The first update fills the whole radius uniformly. All draws come from the seed: deterministic.
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "clearway/traffic/simulation.hpp"

namespace cw::traffic {

struct DensityOptions {
  double cars_per_km_per_lane = 25.0;
  double van_fraction = 0.3;    // share of spawned vehicles that are vans, [0, 1]
  double truck_fraction = 0.0;  // share that are trucks; van_fraction + truck_fraction ≤ 1
  double radius = 2500.0;       // m around the player
  std::uint64_t seed = 1;
  double despawn_factor = 1.1;  // despawn beyond radius × this (hysteresis against spawn/despawn flicker)
  double spawn_band = 0.8;      // spawn beyond radius × this, once the first fill is done
  double inner_spawn = 0.5;     // where the band has no room: the widest gaps beyond radius × this
  int max_spawns_per_lane = 3;  // per update, after the first fill
  double sample_step = 20.0;    // m between lane samples
};

// Errc::bad_value, with the ranges expected, unless every option is in range.
Status validate(const DensityOptions& o);

// What the spawner did since it was created (for tests and diagnostics).
struct SpawnStats {
  std::uint64_t spawned = 0;
  std::uint64_t refused_overlap = 0;  // the place overlapped a car (gap below s0 + 1 m)
  std::uint64_t refused_brake = 0;    // the car behind would have braked harder than b_safe
  std::uint64_t refused_other = 0;
  std::uint64_t despawned_far = 0;     // beyond radius × despawn_factor
  std::uint64_t despawned_excess = 0;  // surplus in an overfull lane
};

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
  // The same within any radius (m).
  double lane_length_within_radius(const glm::dvec3& centre, double radius) const;
  std::size_t cars_within_radius(const TrafficSim& sim, const glm::dvec3& centre, double radius) const;
  const DensityOptions& options() const { return options_; }
  // Changes the density from the next update (clamped to validate()'s 0..200 cars/km/lane): a higher one
  // spawns in the band around the player; a lower one despawns the surplus beyond radius × inner_spawn,
  // and the nearer cars keep driving until they leave the radius.
  void set_cars_per_km_per_lane(double density);
  const SpawnStats& stats() const { return stats_; }

 private:
  struct Entry {     // a car on a lane node, for the gap search
    double u = 0;    // front bumper
    double len = 0;  // m
    double v = 0;    // m/s
    CarId id;
    VehicleType type = VehicleType::car;
  };
  struct Near {         // the car (or lane end) ahead of / behind a place
    double gap = 0;     // m, bumper to bumper
    double v = 0;       // m/s
    bool car = false;   // false: no car (a free road ahead, or a dead end with v = 0)
    bool wall = false;  // a dead end
    VehicleType type = VehicleType::car;
  };
  // The engine-space sample of lane `node` nearest to u.
  const glm::dvec3& sample_at(int node, double u) const;
  double next_random();
  // The type for a uniform draw r in [0, 1): van below van_fraction, then truck, else car (one draw per
  // spawn whatever the mix, so a scene without trucks spawns exactly as before they existed).
  VehicleType pick_type(double r) const {
    return r < options_.van_fraction                             ? VehicleType::van
           : r < options_.van_fraction + options_.truck_fraction ? VehicleType::truck
                                                                 : VehicleType::car;
  }
  bool try_spawn(TrafficSim& sim, int node, double u, VehicleType type, double speed,
                 std::vector<CarId>& spawned);
  // The car ahead of and behind a car of length `len` with its front bumper at u on `node`, from the cars
  // of this update (following the first successor / predecessor across a lane's end).
  Near ahead(int node, double u) const;
  Near behind(int node, double u, double len) const;
  double room(int node, double u, double len) const {
    return std::min(ahead(node, u).gap, behind(node, u, len).gap);
  }
  void insert(int node, const Entry& e);
  // A speed for a new car at u that neither it nor the car behind must brake harder than b_safe for,
  // or −1 where there is none.
  double spawn_speed(const TrafficSim& sim, int node, double u, VehicleType type) const;

  DensityOptions options_;
  std::vector<std::uint32_t> first_;  // per lane node: first sample (size nodes + 1; empty for non-driving)
  std::vector<glm::dvec3> samples_;
  std::vector<double> sample_u_;
  // Corridors: lane nodes joined by successor links and by same-direction neighbour lanes of a section
  // (a car changing lanes or driving on stays in its corridor). Counts and targets are per corridor.
  std::vector<int> group_;  // per lane node, −1 for non-driving lanes
  int groups_ = 0;
  std::vector<double> group_length_;    // scratch: lane length inside the radius per group (m)
  std::vector<int> group_count_;        // scratch: AI cars inside the radius per group
  std::vector<std::vector<Entry>> on_;  // scratch: per lane node, the cars on it sorted by u
  struct Candidate {
    int node = -1;
    double u = 0;
    double d2 = 0;    // squared distance of the sample from the centre
    double room = 0;  // min(gap ahead, gap behind) for a car placed here
  };
  std::vector<std::vector<Candidate>> candidates_;  // scratch: per group, spawn places
  struct Far {
    double room = 0;
    int node = -1;
    Entry car;
  };
  std::vector<std::vector<Far>> surplus_;  // scratch: per group, AI cars in the spawn band
  std::vector<CarId> scratch_;             // scratch: live cars
  std::uint64_t rng_;
  const TrafficSim* sim_;
  bool filled_ = false;
  bool thinning_ = false;  // the density was lowered and some corridor still has a surplus
  SpawnStats stats_;
};

}  // namespace cw::traffic
