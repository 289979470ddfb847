// The traffic system of a World: the simulation (simulation.hpp) plus the spawner (spawner.hpp), with
// one entity per AI car.
//
// Wiring in the game (DESIGN.md §3: input → traffic AI → physics → …):
//   auto made = TrafficSystem::create(net, graph, config, density, world);  // if (!made) made.message()
//   std::unique_ptr<TrafficSystem> traffic = std::move(*made);
//   traffic->on_spawn([&](ecs::World& w, ecs::Entity e, VehicleType t) {
//     w.add<render::Renderable>(e, ...t == VehicleType::van ? van : sedan...); w.add<scene::Visibility>(e);
//     w.add<spatial::WorldBounds>(e); w.add<spatial::Dynamic>(e);
//   });
//   traffic->on_despawn([&](ecs::World& w, ecs::Entity e) { ... });               // before destroy
//   traffic->follow(player_car);          // before the first set_ego: it carries the ego's state
//   add_traffic_system(world, *traffic);   // "traffic", Phase::simulation
//   each frame, before run_frame: traffic->set_ego(ego_lane_position, ego_speed) (or set_centre()).
// Each step the system (1) every `spawn_interval` s despawns far cars and spawns new ones around the
// ego, calling the hooks (spawned entities get scene::Transform and TrafficCar first), (2) re-locates
// released cars from their scene::Transform onto the lanes, so that they stay obstacles, (3) steps the
// simulation and (4) writes the Transform of every AI car in place (lane centre + lateral offset, heading
// and pitch from the road, elevation from the road's profile), over several threads when there are many.
//
// Hand-over to physics. AI cars are kinematic. On a contact with the player or another dynamic body,
// the physics side calls release(world, e): traffic stops writing that car's Transform and driving it,
// and from then on reads its Transform every step, projects it onto the road (road::RoadLocator) and
// keeps it in its lane's list as an obstacle (off the road it is nobody's leader), at the speed its
// Transform moves along its heading. reclaim(e) gives it back to the AI where it is, at that speed;
// released cars are never despawned by the spawner.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/traffic/backend.hpp"
#include "clearway/traffic/components.hpp"
#include "clearway/traffic/simulation.hpp"
#include "clearway/traffic/spawner.hpp"

namespace cw::road {
class RoadLocator;
}
namespace cw::platform {
class Workers;
}

namespace cw::traffic {

// The embedded traffic back end (backend.hpp).
class TrafficSystem final : public TrafficBackend {
 public:
  // The cars' entities and their state live in `world` (TrafficSim::create), which must outlive the
  // system and be the World it runs in. Fails as TrafficSim::create does, or with bad_value on bad
  // density options.
  static Result<std::unique_ptr<TrafficSystem>> create(const road::RoadNetwork& net,
                                                       const road::LaneGraph& graph,
                                                       const TrafficConfig& config,
                                                       const DensityOptions& density, ecs::World& world);
  ~TrafficSystem() override;

  const char* name() const override { return "embedded"; }
  std::string describe() const override { return "Clearway's IDM/MOBIL"; }
  void on_spawn(SpawnHook hook) override { on_spawn_ = std::move(hook); }
  void on_despawn(DespawnHook hook) override { on_despawn_ = std::move(hook); }
  ecs::Status add_system(ecs::World& world) override;
  // The player's car, which carries the ego's traffic state: named before the first set_ego(), and
  // only that car after it (a contract).
  void follow(ecs::Entity ego) override;
  std::uint64_t state_hash() const override { return sim_->state_hash(); }
  bool set_density(double cars_per_km_per_lane) override {
    spawner_->set_cars_per_km_per_lane(cars_per_km_per_lane);
    return true;
  }
  double density() const override { return spawner_->options().cars_per_km_per_lane; }

  // The player's car for this step: a leader/follower to the AI and the centre of spawning. False (and
  // no ego obstacle; the centre stays where it was) for a position off the driving lanes.
  bool set_ego(const road::LanePosition& at, double speed);
  // The spawning centre alone (engine frame, m), e.g. for a free camera.
  void set_centre(const glm::dvec3& centre) { centre_ = centre; }
  const glm::dvec3& centre() const { return centre_; }

  // One step: spawn/despawn (every spawn_interval s), released cars, simulation, transforms.
  void step(ecs::World& world, double dt);

  bool release(ecs::World& world, ecs::Entity e);
  bool reclaim(ecs::World& world, ecs::Entity e);

  // Despawns every car (calling the despawn hook) and forgets the first fill.
  void clear(ecs::World& world);
  // Despawns the AI cars on `at`'s road and lane whose front bumper lies from `behind_m` behind to
  // `ahead_m` ahead of at.s (m along the direction of travel): room for a car placed there. Returns how
  // many it despawned.
  std::size_t clear_lane_around(ecs::World& world, const road::LanePosition& at, double ahead_m,
                                double behind_m);

  TrafficSim& sim() { return *sim_; }
  const TrafficSim& sim() const { return *sim_; }
  const Spawner& spawner() const { return *spawner_; }
  ecs::Entity entity_of(CarId id) const;
  double spawn_interval = 0.5;  // s between two spawner updates
  // Threads for the step's per-car passes and the AI cars' poses once there are kStepCarsPerThread,
  // kPosesPerThread cars per thread (0: one per core). The bits are the same on any number.
  unsigned pose_threads = 0;

 private:
  TrafficSystem() = default;
  void apply_spawns(ecs::World& world);

  std::unique_ptr<TrafficSim> sim_;
  std::unique_ptr<Spawner> spawner_;
  std::unique_ptr<road::RoadLocator> locator_;
  SpawnHook on_spawn_;
  DespawnHook on_despawn_;
  struct Released {
    ecs::Entity entity;
    glm::dvec3 last_position{0.0};  // its Transform's at the previous step, for its speed
    bool moved = false;             // last_position is set
  };
  std::vector<Released> released_;
  // spawned_: the spawner's new cars, dressed by apply_spawns(); despawned_: the cars it removed, whose
  // entities the simulation has destroyed already.
  std::vector<CarId> spawned_, despawned_, cars_;
  std::vector<PoseTarget> pose_targets_;
  std::unique_ptr<platform::Workers> workers_;  // made when the cars first need more than one thread
  glm::dvec3 centre_{0.0};
  double since_spawn_ = 1e9;
};

// Registers `traffic` in Phase::simulation, running system.step(world, dt) each fixed step.
ecs::Status add_traffic_system(ecs::World& world, TrafficSystem& system);

}  // namespace cw::traffic
