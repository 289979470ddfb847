// A seeded churn of a traffic simulation: despawns, then spawns of every kind (most matching the traffic
// around them) anywhere on the driving lanes, an ego that jumps about, cars handed to physics and back,
// and 0 to 3 steps per round, so that spawns often meet cars despawned since the lists were last tidied.
// Returns a hash over the traffic's state after every round. It uses only TrafficSim's public calls, so
// that the same churn could be run on the simulation as it was before its state moved into the ECS. The
// steps run on `workers` when given.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "clearway/traffic/simulation.hpp"

namespace cw::traffic::test {

inline std::uint64_t churn_hash(TrafficSim& sim, std::uint64_t seed, int rounds,
                                platform::Workers* workers = nullptr) {
  std::mt19937_64 rng(seed);
  std::vector<int> nodes;
  for (int n = 0; n < static_cast<int>(sim.graph().size()); ++n)
    if (sim.is_driving(n)) nodes.push_back(n);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  auto place = [&] {
    const int n = nodes[rng() % nodes.size()];
    return sim.position_of(n, uniform() * sim.lane_length(n));
  };
  std::uint64_t h = 0;
  std::vector<CarId> ids;
  for (int round = 0; round < rounds; ++round) {
    sim.cars(ids);
    for (int k = static_cast<int>(rng() % 8); k > 0 && !ids.empty(); --k) {
      const std::size_t i = rng() % ids.size();
      sim.despawn(ids[i]);
      ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(i));
    }
    for (int k = static_cast<int>(rng() % 12); k > 0; --k) {
      const auto type = static_cast<VehicleType>(rng() % 3);
      const double speed = rng() % 4 ? kMatchTraffic : static_cast<double>(rng() % 30);
      if (const Result<CarId> id = sim.spawn(place(), type, speed)) ids.push_back(*id);
    }
    if (rng() % 3 == 0) sim.set_ego(place(), uniform() * 30.0);
    if (!ids.empty() && rng() % 4 == 0) {
      const CarId id = ids[rng() % ids.size()];
      CarState st;
      if (sim.state(id, st) && !st.external) {
        sim.release(id);
        sim.set_external(id, st.position, st.speed * 0.5);
      } else if (st.external) {
        sim.reclaim(id);
      }
    }
    for (int k = static_cast<int>(rng() % 4); k > 0; --k) sim.step(1.0 / 120.0, workers);
    h = h * 0x100000001b3ull ^ sim.state_hash();
  }
  return h;
}

}  // namespace cw::traffic::test
