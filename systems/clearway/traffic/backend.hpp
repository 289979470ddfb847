// What the game asks of its AI traffic, whichever simulation runs it: Clearway's own IDM/MOBIL
// (TrafficSystem, traffic_system.hpp) or a SUMO server's (sumo::SumoTraffic, systems/clearway/sumo).
// Either way every AI car is an entity with a scene::Transform, an AiCar and whatever the spawn hook adds
// (a model, bounds for the dynamic tree), and one "traffic" system moves them in Phase::simulation, so
// the spatial hierarchy, the culler and the renderer never learn where a car came from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "clearway/ecs/world.hpp"
#include "clearway/traffic/vehicle.hpp"

namespace cw::traffic {

// Every AI car entity has one, whatever its source: the car's model type.
struct AiCar {
  VehicleType type = VehicleType::car;
};

class TrafficBackend {
 public:
  using SpawnHook = std::function<void(ecs::World&, ecs::Entity, VehicleType)>;
  using DespawnHook = std::function<void(ecs::World&, ecs::Entity)>;

  virtual ~TrafficBackend() = default;
  // "embedded" or "sumo".
  virtual const char* name() const = 0;
  // One line for the user: what runs the traffic and where.
  virtual std::string describe() const = 0;
  // Called for each new car after its Transform and AiCar are added, and before a car's entity goes.
  virtual void on_spawn(SpawnHook hook) = 0;
  virtual void on_despawn(DespawnHook hook) = 0;
  // Registers the "traffic" system in Phase::simulation.
  virtual ecs::Status add_system(ecs::World& world) = 0;
  // The ego car's entity. SUMO reads its pose itself and writes it into its world each step; the
  // embedded traffic keeps the ego's traffic state on it (name it before the ego first drives) and is
  // told where the ego is by the game's ego_to_traffic system.
  virtual void follow([[maybe_unused]] ecs::Entity ego) {}
  // A hash of the traffic's own state (beyond the entities' Transforms), for determinism checks.
  virtual std::uint64_t state_hash() const = 0;
  // What went wrong while driving (a server that died), empty while all is well.
  virtual std::string failure() const { return {}; }
  // The density to keep (cars/km/lane) from the next step; false where the source sets its own.
  virtual bool set_density([[maybe_unused]] double cars_per_km_per_lane) { return false; }
  virtual double density() const { return 0.0; }  // cars/km/lane kept, 0 where the source sets its own
};

}  // namespace cw::traffic
