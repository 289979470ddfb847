#include "clearway/traffic/traffic_system.hpp"

#include <algorithm>

#include "clearway/platform/assert.hpp"
#include "clearway/platform/workers.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/scene/components.hpp"

namespace cw::traffic {

Result<std::unique_ptr<TrafficSystem>> TrafficSystem::create(const road::RoadNetwork& net,
                                                             const road::LaneGraph& graph,
                                                             const TrafficConfig& config,
                                                             const DensityOptions& density,
                                                             ecs::World& world) {
  if (Status st = validate(density); !st) return st;
  std::unique_ptr<TrafficSystem> s(new TrafficSystem());
  Result<std::unique_ptr<TrafficSim>> sim = TrafficSim::create(net, graph, config, world);
  if (!sim) return sim.status();
  s->sim_ = std::move(*sim);
  TrafficSystem* self = s.get();
  s->sim_->on_destroy([self](ecs::Entity e) {
    if (self->on_despawn_) self->on_despawn_(self->sim_->world(), e);
  });
  s->spawner_ = std::make_unique<Spawner>(*s->sim_, density);
  s->locator_ = std::make_unique<road::RoadLocator>(net);
  return s;
}

TrafficSystem::~TrafficSystem() = default;

bool TrafficSystem::set_ego(const road::LanePosition& at, double speed) {
  if (!sim_->set_ego(at, speed)) return false;
  int node = -1;
  double u = 0;
  if (sim_->locate(at, node, u)) {
    const road::Road& r = sim_->network().roads[static_cast<std::size_t>(at.road)];
    double ti = 0, to = 0;
    road::lane_edges(r, static_cast<std::size_t>(at.section), at.lane, at.s, ti, to);
    centre_ = road::to_engine(road::pose_at(r, at.s, 0.5 * (ti + to)).position);
  }
  return true;
}

ecs::Entity TrafficSystem::entity_of(CarId id) const {
  return sim_->entity(id);
}

void TrafficSystem::follow(ecs::Entity ego) {
  [[maybe_unused]] const bool named = sim_->set_ego_entity(ego);
  CW_ASSERT(named,
            "traffic: follow() names the player's car before the ego first drives, and no other after");
}

// The simulation made each new car's entity and destroyed each despawned car's (calling the despawn
// hook first); a new car gets its Transform, TrafficCar and AiCar here, then the spawn hook's components.
void TrafficSystem::apply_spawns(ecs::World& world) {
  CW_ASSERT(&world == &sim_->world(), "traffic: one World for the cars' state and their entities");
  CarState st;
  for (const CarId id : spawned_) {
    if (!sim_->state(id, st)) continue;
    const ecs::Entity e = sim_->entity(id);
    CarPose p;
    if (!sim_->pose(id, p)) {  // a car with no pose on the road cannot be shown, so it does not drive
      sim_->despawn(id);
      continue;
    }
    world.add<scene::Transform>(e, scene::Transform{p.position, p.rotation, glm::vec3(1.0f)});
    world.add<TrafficCar>(e, TrafficCar{id, st.type, false});
    world.add<AiCar>(e, AiCar{st.type});
    if (on_spawn_) on_spawn_(world, e, st.type);
  }
  spawned_.clear();
}

void TrafficSystem::step(ecs::World& world, double dt) {
  since_spawn_ += dt;
  if (since_spawn_ >= spawn_interval) {
    since_spawn_ = 0.0;
    spawner_->update(*sim_, centre_, spawned_, despawned_);
    despawned_.clear();  // their entities went with them
    apply_spawns(world);
  }
  // Released cars: where physics put them, as obstacles in the lane they are on, at the speed they
  // move along their heading (so that a car handed back to the AI goes on at its own speed, not at
  // the one it had when it was released).
  for (std::size_t i = 0; i < released_.size();) {
    Released& r = released_[i];
    const TrafficCar* tc = world.try_get<TrafficCar>(r.entity);
    const scene::Transform* tf = world.try_get<scene::Transform>(r.entity);
    if (!tc || !tf || !tc->released || !sim_->alive(tc->id)) {
      released_[i] = released_.back();
      released_.pop_back();
      continue;
    }
    road::LanePosition at;  // road −1: off the road
    if (!road::locate_lane(*locator_, sim_->network(), tf->position, 0.0, at)) at = road::LanePosition{};
    CarState st;
    double speed = sim_->state(tc->id, st) ? st.speed : 0.0;
    if (r.moved && dt > 0.0) {
      const glm::dvec3 heading(tf->rotation * glm::vec3(0, 0, 1));
      speed = std::max(0.0, glm::dot(tf->position - r.last_position, heading) / dt);
    }
    r.last_position = tf->position;
    r.moved = true;
    sim_->set_external(tc->id, at, speed);  // false only off the road: then it is nobody's obstacle
    ++i;
  }
  if (!workers_ && sim_->car_count() >= 2 * std::min(kPosesPerThread, kStepCarsPerThread))
    workers_ = std::make_unique<platform::Workers>(pose_threads);
  sim_->step(dt, workers_.get());
  // Each AI car's Transform is written in place from its TrafficCar's handle. The view walks the two
  // pools; no structural change happens until the poses are written.
  pose_targets_.clear();
  world.view<TrafficCar, scene::Transform>().each([this](const TrafficCar& tc, scene::Transform& tf) {
    if (!tc.released) pose_targets_.push_back(PoseTarget{tc.id, &tf.position, &tf.rotation});
  });
  sim_->write_poses(pose_targets_, workers_.get());
}

bool TrafficSystem::release(ecs::World& world, ecs::Entity e) {
  TrafficCar* tc = world.try_get<TrafficCar>(e);
  if (!tc || tc->released || !sim_->release(tc->id)) return false;
  tc->released = true;
  released_.push_back(Released{e});
  return true;
}

std::size_t TrafficSystem::clear_lane_around([[maybe_unused]] ecs::World& world, const road::LanePosition& at,
                                             double ahead_m, double behind_m) {
  // The simulation destroys each despawned car's entity (after the despawn hook).
  CW_ASSERT(&world == &sim_->world(), "traffic: one World for the cars' state and their entities");
  sim_->cars(cars_);
  // s grows along the road; a lane with a negative id drives with it (OpenDRIVE right-hand lanes).
  const double dir = at.lane < 0 ? 1.0 : -1.0;
  std::size_t n = 0;
  for (const CarId id : cars_) {
    CarState st;
    if (!sim_->state(id, st) || st.external || st.position.road != at.road || st.position.lane != at.lane)
      continue;
    const double ahead = dir * (st.position.s - at.s);
    if (ahead > ahead_m || ahead < -behind_m) continue;
    if (sim_->despawn(id)) ++n;
  }
  return n;
}

bool TrafficSystem::reclaim(ecs::World& world, ecs::Entity e) {
  TrafficCar* tc = world.try_get<TrafficCar>(e);
  if (!tc || !tc->released || !sim_->reclaim(tc->id)) return false;
  tc->released = false;
  return true;
}

void TrafficSystem::clear([[maybe_unused]] ecs::World& world) {
  CW_ASSERT(&world == &sim_->world(), "traffic: one World for the cars' state and their entities");
  sim_->cars(cars_);
  for (const CarId id : cars_) sim_->despawn(id);  // each entity goes with its car, after the hook
  released_.clear();
  spawner_ = std::make_unique<Spawner>(*sim_, spawner_->options());
  since_spawn_ = 1e9;
}

ecs::Status TrafficSystem::add_system(ecs::World& world) {
  return add_traffic_system(world, *this);
}

ecs::Status add_traffic_system(ecs::World& world, TrafficSystem& system) {
  TrafficSystem* s = &system;
  return world.schedule().add("traffic", ecs::Phase::simulation,
                              [s](ecs::World& w, const ecs::FrameTime& t) { s->step(w, t.dt); });
}

}  // namespace cw::traffic
