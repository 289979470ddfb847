#include "clearway/game/road_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/game/camera_rig.hpp"
#include "clearway/game/culling_overlay.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/game/handover.hpp"
#include "clearway/game/lap_timer.hpp"
#include "clearway/game/laps.hpp"
#include "clearway/game/pipeline.hpp"
#include "clearway/game/scene_build.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/physics/ground.hpp"
#include "clearway/physics/guardrails.hpp"
#include "clearway/physics/physics_system.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/terrain.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/spatial/world_bounds.hpp"
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/game/traffic_source.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {
namespace {

// The player's spawn gap is the IDM equilibrium gap, capped where it grows without bound near v0 (m).
constexpr double kMaxSpawnGapM = 150.0;
// m, bumper to bumper, at least any shipped vehicle's (the truck is about 12 m).
constexpr double kLongestVehicleM = 16.0;
// m along the lane between the start places of drivers sharing a SUMO server.
constexpr double kDriverSpacingM = 30.0;

}  // namespace

struct RoadScene::Impl {
  gfx::GlContext* gl = nullptr;
  gfx::Device device;
  render::Renderer renderer{device};
  visibility::Culler culler{device, renderer};
  spatial::SceneHierarchy hierarchy;
  spatial::SpatialUpdate spatial_update{hierarchy};
  visibility::CullStats cull_stats;
  ecs::World world;
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  // The AI traffic, null when the scene has none; and the same back end when it is the embedded one, for
  // what only it does (the hand-over to physics, the lane index, the first fill).
  std::unique_ptr<traffic::TrafficBackend> backend;
  traffic::TrafficSystem* traffic = nullptr;
  TrafficSource source = TrafficSource::embedded;
  // Player mode: the car is a physics::RigidCar on the road and terrain surface.
  bool player = false;
  std::shared_ptr<physics::PhysicsScene> physics_scene;
  road::Heightfield terrain_field;
  std::unique_ptr<road::RoadLocator> locator;
  EgoRoad road;                        // what the ego systems read
  std::unique_ptr<Handover> handover;  // player mode
  ecs::Entity camera;
  ecs::Entity ego_car;  // the car the camera rides in: in the driver's view only its body, seen from inside
  std::unique_ptr<visibility::GroundTruth> truth;
  render::Lighting scene_lighting;  // the scene's own lighting and fog
  std::uint32_t tiles = 0;
  std::uint32_t props = 0;
  std::uint32_t spawned = 0;  // AI cars spawned so far (their paint cycles through a palette)
  StepHooks hooks;
  std::string scene_name;
  CullingOverlay overlay;
  bool wireframe = false;
  double fog_m = 0.0;
  PipelineOrder order = PipelineOrder::design;

  EgoDrive& drive() { return world.get<EgoDrive>(ego_car); }
  const EgoDrive& drive() const { return world.get<EgoDrive>(ego_car); }
  CameraRig& rig() { return world.get<CameraRig>(camera); }

  // The culling view and the wireframe boxes, after the frame was rendered from the driver's eye.
  void draw_overlays() {
    const bool top = rig().mode == CameraMode::culling;
    if (!top && !wireframe) return;
    overlay.draw({world, *gl, device, renderer, culler, hierarchy, cull_stats, fog_m, camera, ego_car}, top);
  }

  void track_ego_motion() { game::track_ego_motion(world, culler); }

  bool build(const SceneDesc& desc, const RoadSceneOptions& options, std::string& error);
  bool has_traffic() const { return backend != nullptr; }
  bool add_traffic(const SceneDesc& desc, const RoadSceneOptions& options, const TrafficModels& models,
                   std::string& error);
  bool add_ego(const SceneDesc& desc, const RoadSceneOptions& options, const render::UploadOptions& up,
               const road::LanePosition& start, std::string& error);
  DriveMode mode() const { return player ? DriveMode::player : DriveMode::autopilot; }
  ecs::Status add_system(const PipelineEntry& p);
  ecs::Status add_systems();

  // The stats system: the frame's counts, once everything is drawn.
  void count_frame() {
    visibility::FrameMetrics m;
    visibility::add_cull_stats(cull_stats, m);
    m.rendered_triangles = renderer.last_stats().drawn_triangles;
    world.view<traffic::AiCar, scene::Visibility>().each(
        [&](const traffic::AiCar&, const scene::Visibility& v) { m.rendered_cars += v.visible ? 1 : 0; });
    frame_counts = m;
  }
  visibility::FrameMetrics frame_counts;  // the latest frame's, by the stats system
};

std::unique_ptr<RoadScene> RoadScene::create(gfx::GlContext& gl, const SceneDesc& desc,
                                             const RoadSceneOptions& options, std::string& error) {
  std::unique_ptr<RoadScene> scene(new RoadScene());
  scene->impl_ = std::make_unique<Impl>();
  Impl& s = *scene->impl_;
  s.gl = &gl;
  s.scene_name = desc.name;
  if (!s.build(desc, options, error)) return nullptr;
  s.order = options.pipeline;
  if (const ecs::Status registered = s.add_systems(); !registered) {
    error = "scene '" + desc.name + "': " + registered.message();
    return nullptr;
  }
  if (s.backend) s.backend->follow(s.ego_car);

  if (s.traffic) {
    s.traffic->step(s.world, 0.0);  // the first fill, so that the scene starts with its traffic
    if (s.player) {
      // Room for the player's car: at least the IDM equilibrium gap at its speed to the car ahead and
      // from the car behind, as traffic keeps for itself (idm.hpp), so the first throttle is no crash.
      const traffic::IdmParams& idm = s.traffic->sim().config().car.idm;
      const double speed = s.drive().speed;
      const double gap =
          std::min(traffic::idm_equilibrium_gap(idm, idm.v0, std::min(speed, 0.95 * idm.v0)), kMaxSpawnGapM);
      // Traffic places a car by its front bumper: the leader's must be the gap, its own length (a truck's
      // at most) and half the ego beyond the ego's centre; the follower's the gap and half the ego behind.
      const double half = 0.5 * s.traffic->sim().config().ego_length;
      s.traffic->clear_lane_around(s.world, s.drive().lane, half + gap + kLongestVehicleM, half + gap);
    }
  }
  return scene;
}

bool RoadScene::Impl::build(const SceneDesc& desc, const RoadSceneOptions& options, std::string& error) {
  constexpr double kPi = std::numbers::pi;
  if (!road::load_xodr(desc.road, net, error)) return false;
  graph = std::make_unique<road::LaneGraph>(net);
  road.net = &net;
  road.graph = graph.get();
  for (const std::string& name : desc.systems) {
    if (name != "traffic" && name != "spatial" && name != "visibility" && name != "render") {
      error = desc.name + ": unknown system '" + name +
              "' in /systems; expected traffic, spatial, visibility or render";
      return false;
    }
  }
  if (!renderer.init(error) || !culler.init(gl->width(), gl->height(), error)) return false;
  culler.params().algorithm = desc.wants("visibility") ? options.algorithm : visibility::Algorithm::none;
  render::Lighting& light = renderer.lighting();
  light.fog_distance_m = desc.fog_m;
  fog_m = desc.fog_m;
  culler.params().lookahead.d_max_m = desc.fog_m;
  // The sun climbs from 0° at 6 h to 60° at noon and sets at 18 h, from the south-east to the south-west.
  const double day = std::clamp((desc.time_of_day_h - 6.0) / 12.0, 0.02, 0.98);
  const double elevation = std::sin(day * kPi) * 60.0 * kPi / 180.0, azimuth = (day - 0.5) * kPi;
  light.sun_direction = glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                  std::cos(azimuth) * std::cos(elevation));
  scene_lighting = light;  // the reference's lighting (DESIGN.md §5), whatever a culler does later

  if (!build_static_scene(world, device, renderer, net, desc, tiles, props, error)) return false;
  if (const cw::Status st = spatial::build_static_hierarchy(world, hierarchy); !st) {
    error = desc.road + ": " + st.message();
    return false;
  }
  const render::UploadOptions up = vehicle_upload_options(options.lod_cache_dir);
  TrafficModels models;
  if (!upload_traffic_models(device, renderer, desc, up, models, error,
                             options.traffic_source == TrafficSource::sumo))
    return false;
  road::LanePosition start;
  if (!spawn_position(net, desc, start, error)) return false;
  if (options.traffic_source == TrafficSource::sumo && options.sumo_order > 1) {
    // Drivers sharing a SUMO server start one behind the other, 30 m apart along the lane, not inside
    // each other.
    start = road::walk(net, *graph, start, kDriverSpacingM * (options.sumo_order - 1), 0).position;
  }
  if (!add_traffic(desc, options, models, error)) return false;
  return add_ego(desc, options, up, start, error);
}

// Traffic from the source the options name (traffic_source.hpp); each AI car is an entity with the sedan,
// van or truck model, whatever its source.
bool RoadScene::Impl::add_traffic(const SceneDesc& desc, const RoadSceneOptions& options,
                                  const TrafficModels& models, std::string& error) {
  source = options.traffic_source;
  SceneTraffic made;
  if (!make_traffic(desc, options, net, *graph, world, made, error)) return false;
  backend = std::move(made.backend);
  if (backend) {
    backend->on_spawn([this, models](ecs::World& w, ecs::Entity e, traffic::VehicleType type) {
      dress_ai_car(w, e, type, models, renderer, spawned);
    });
  }
  traffic = made.embedded;
  road.traffic = traffic;
  road.leader_ahead = std::move(made.leader_ahead);
  return true;
}

// The ego car, and the camera that rides in it. The driver's eye sits inside the car's box, so every
// frame exercises the culler's camera-inside-box case. In the driver's view the car is drawn as a
// cockpit (scene_build.hpp).
bool RoadScene::Impl::add_ego(const SceneDesc& desc, const RoadSceneOptions& options,
                              const render::UploadOptions& up, const road::LanePosition& start,
                              std::string& error) {
  EgoDrive d;
  d.lane = start;
  d.speed = (options.ego_speed_kmh >= 0.0 ? options.ego_speed_kmh : desc.spawn_speed_kmh) / 3.6;
  d.set_speed = d.speed;
  d.ghost = options.autopilot_ghost;
  std::unique_ptr<LapRun> lap_run;
  if (desc.laps.enabled) {
    const int lap_road = net.road_index(desc.laps.road);
    if (lap_road < 0) {
      error = desc.name + ": /laps/road: no road '" + desc.laps.road + "' in " + desc.road;
      return false;
    }
    const double len = net.roads[static_cast<std::size_t>(lap_road)].length;
    if (std::max(desc.laps.start_s_m, desc.laps.finish_s_m) > len) {
      error = desc.name + ": /laps: start_s_m and finish_s_m must lie on road '" + desc.laps.road +
              "' (0 to " + std::to_string(len) + " m)";
      return false;
    }
    lap_run =
        std::make_unique<LapRun>(LapRun{LapTimer(make_course(lap_road, desc.laps.lane, desc.laps.start_s_m,
                                                             desc.laps.finish_s_m, desc.laps.checkpoints)),
                                        start});
  }

  EgoModels looks;
  if (!upload_ego_models(device, renderer, options.player_vehicle, up, looks, error)) return false;
  player = !options.player_vehicle.empty();
  ego_car = world.create();
  world.add<scene::Transform>(ego_car);
  world.add<render::Renderable>(ego_car, render::Renderable{looks.cockpit, content::kCarPaints[0]});
  world.add<scene::Visibility>(ego_car);
  world.add<spatial::LocalBounds>(ego_car, spatial::LocalBounds{renderer.model(looks.cockpit)->bounds});
  world.add<spatial::WorldBounds>(ego_car);
  world.add<spatial::Dynamic>(ego_car);
  world.add<EgoDrive>(ego_car, d);
  if (traffic) {
    traffic->follow(ego_car);  // the ego's traffic state rides on its own entity
    traffic->set_ego(front_bumper(road, start), d.speed);
  }
  if (lap_run) world.add<LapRun>(ego_car, std::move(*lap_run));
  place_on_lane(world, ego_car, net, start);
  if (player) {
    // The surface the tyres touch: the road network and the same terrain the tiles were meshed from.
    const road::SceneOptions so = tile_options(desc);
    locator = std::make_unique<road::RoadLocator>(net, 2.0, 3.0);
    if (desc.terrain) terrain_field = road::build_heightfield(net, so.terrain);
    physics_scene = std::make_shared<physics::PhysicsScene>();
    physics_scene->ground =
        std::make_shared<physics::RoadGround>(net, *locator, desc.terrain ? &terrain_field : nullptr);
    // The guardrails the tiles draw, as boxes the car cannot pass (physics/guardrails.hpp).
    physics_scene->barriers = physics::BarrierSet(physics::guardrail_barriers(net, so.surface));
    road.locator = locator.get();
    road.ground = physics_scene->ground.get();
    world.add<physics::RigidCar>(ego_car, physics::make_car(looks.physics_model));
    Handover::Setup hs{traffic, road.ground, &renderer, &hierarchy, {}};
    if (!load_traffic_physics(desc, hs.models, error)) return false;
    handover = std::make_unique<Handover>(std::move(hs));
    world.add<physics::CarControls>(ego_car);
    reset_to_lane(world, ego_car, road, start);
    physics::set_speed(world.get<physics::RigidCar>(ego_car), d.speed);
  }
  camera = world.create();
  world.add<scene::Transform>(camera);
  world.add<render::Camera>(
      camera, render::Camera{60.0f, 0.1f, static_cast<float>(std::max(2000.0, desc.fog_m * 1.2))});
  world.add<render::ActiveCamera>(camera);
  world.add<CameraRig>(camera, CameraRig{ego_car, CameraMode::driver, looks.full, looks.cockpit});
  update_camera_rigs(world, renderer);
  track_ego_motion();
  return true;
}

ecs::Status RoadScene::Impl::add_system(const PipelineEntry& p) {
  ecs::Schedule& sched = world.schedule();
  const EgoRoad* r = &road;
  Handover* h = handover.get();
  using ecs::FrameTime;
  using ecs::World;
  switch (p.id) {
    case SystemId::camera_view:
      return sched.add<CameraRig>(p.name, p.phase,
                                  [this](World& w, const FrameTime&) { select_rig_models(w, renderer); });
    case SystemId::step_begin:
      return sched.add(p.name, p.phase, [this](World&, const FrameTime& t) {
        if (hooks.before) hooks.before(t.step);
      });
    case SystemId::player_controls:
      return sched.add<EgoDrive, physics::CarControls>(p.name, p.phase,
                                                       [](World& w, const FrameTime&) { player_controls(w); });
    case SystemId::traffic:
      return backend->add_system(world);
    case SystemId::ego_autopilot:
      return sched.add<EgoDrive>(p.name, p.phase, [r](World& w, const FrameTime& t) { ego_autopilot(w, *r, t); });
    case SystemId::physics:
      return physics::add_physics_system(world, physics_scene);
    case SystemId::ego_follow:
      return sched.add<EgoDrive, physics::RigidCar>(p.name, p.phase,
                                                    [r](World& w, const FrameTime& t) { ego_follow(w, *r, t); });
    case SystemId::ego_to_traffic:
      return sched.add<EgoDrive>(p.name, p.phase, [r](World& w, const FrameTime&) { ego_to_traffic(w, *r); });
    case SystemId::player_contacts:
      return sched.add<EgoDrive, physics::RigidCar>(p.name, p.phase,
                                                    [h](World& w, const FrameTime&) { h->player_contacts(w); });
    case SystemId::ego_reset:
      return sched.add<EgoDrive, physics::RigidCar>(p.name, p.phase,
                                                    [r](World& w, const FrameTime&) { ego_reset(w, *r); });
    case SystemId::laps:
      return sched.add<EgoDrive, LapRun>(p.name, p.phase, [r](World& w, const FrameTime& t) { time_laps(w, *r, t); });
    case SystemId::handover:
      return sched.add<Released>(p.name, p.phase, [h](World& w, const FrameTime& t) { h->settle(w, t); });
    case SystemId::step_end:
      return sched.add(p.name, p.phase, [this](World&, const FrameTime& t) {
        if (hooks.after) hooks.after(t.step);
      });
    case SystemId::world_bounds:
      return spatial::add_world_bounds_system(world);
    case SystemId::spatial_update:
      return spatial::add_spatial_update_system(world, spatial_update);
    case SystemId::camera_rig:
      return sched.add<CameraRig, scene::Transform>(
          p.name, p.phase, [this](World& w, const FrameTime&) { place_camera_rigs(w, renderer); });
    case SystemId::ego_motion:
      return sched.add<render::ActiveCamera>(p.name, p.phase, [this](World&, const FrameTime&) { track_ego_motion(); });
    case SystemId::visibility: {
      gfx::GlContext* context = gl;
      return visibility::add_visibility_system(world, culler, renderer, hierarchy, gl->width(), gl->height(),
                                               [context] { context->bind_target(); }, cull_stats);
    }
    case SystemId::render:
      return render::add_render_system(world, renderer, gl->width(), gl->height(), /*clear=*/false,
                                       &culler.visible_list());
    case SystemId::overlays:
      return sched.add(p.name, p.phase, [this](World&, const FrameTime&) { draw_overlays(); });
    case SystemId::stats:
      return sched.add(p.name, p.phase, [this](World&, const FrameTime&) { count_frame(); });
  }
  return ecs::Status(ecs::Errc::unknown_system, std::string("no such system in the pipeline: ") + p.name);
}

ecs::Status RoadScene::Impl::add_systems() {
  // Every system from the pipeline table, in its order; the first that cannot be registered fails the
  // scene, naming it.
  ecs::Status registered;
  for (const PipelineEntry* p : pipeline_for(mode(), order, has_traffic()))
    ecs::keep_first_failure(registered, add_system(*p));
  return registered;
}

RoadScene::~RoadScene() = default;

void RoadScene::frame(std::int64_t frame_ns) {
  impl_->gl->bind_target();
  impl_->world.run_frame_ns(frame_ns);
}

ecs::World& RoadScene::world() {
  return impl_->world;
}
const visibility::CullStats& RoadScene::cull_stats() const {
  return impl_->cull_stats;
}
std::uint32_t RoadScene::cars() const {
  return static_cast<std::uint32_t>(impl_->world.count<traffic::AiCar>());
}
std::uint32_t RoadScene::tiles() const {
  return impl_->tiles;
}
std::uint32_t RoadScene::props() const {
  return impl_->props;
}
std::uint64_t RoadScene::drawn_triangles() const {
  return impl_->renderer.last_stats().drawn_triangles;
}

void RoadScene::set_player_controls(const PlayerControls& c) {
  // Edges (gear, reset) are kept until a step has used them.
  PlayerControls& mine = impl_->drive().controls;
  const bool up = mine.gear_up || c.gear_up, down = mine.gear_down || c.gear_down,
             reset = mine.reset || c.reset;
  mine = c;
  mine.gear_up = up;
  mine.gear_down = down;
  mine.reset = reset;
}
void RoadScene::set_lod(bool on) {
  impl_->renderer.set_lod_enabled(on);
}
void RoadScene::set_shading(render::Shading s) {
  impl_->renderer.set_shading(s);
}
std::uint64_t RoadScene::state_hash() const {
  // Every pose but the free camera's, the player's and released cars' motion down to wheel spin, gear
  // and engine speed (physics::hash_append), and every AI car's lane, position, speed and lane change.
  const ecs::World& w = impl_->world;
  std::uint64_t h = w.state_hash<scene::Transform, physics::RigidCar>() -
                    w.state_hash_term<scene::Transform>(impl_->camera);
  if (impl_->backend) h += impl_->backend->state_hash();
  return h;
}
TrafficSource RoadScene::traffic_source() const {
  return impl_->source;
}
std::string RoadScene::traffic_description() const {
  return impl_->backend ? impl_->backend->describe() : std::string();
}
std::string RoadScene::traffic_failure() const {
  return impl_->backend ? impl_->backend->failure() : std::string();
}
traffic::TrafficSim* RoadScene::traffic_sim() {
  return impl_->traffic ? &impl_->traffic->sim() : nullptr;
}
bool RoadScene::set_traffic_density(double cars_per_km_per_lane) {
  return impl_->backend && impl_->backend->set_density(cars_per_km_per_lane);
}
double RoadScene::traffic_density() const {
  return impl_->backend ? impl_->backend->density() : 0.0;
}
const LapTimer* RoadScene::laps() const {
  const LapRun* run = impl_->world.try_get<LapRun>(impl_->ego_car);
  return run ? &run->timer : nullptr;
}
double RoadScene::sim_time_s() const {
  return impl_->world.schedule().fixed_step().sim_time();
}
const std::string& RoadScene::scene_name() const {
  return impl_->scene_name;
}
void RoadScene::set_step_hooks(StepHooks hooks) {
  impl_->hooks = std::move(hooks);
}
std::uint64_t RoadScene::steps() const {
  return impl_->world.schedule().fixed_step().steps();
}
bool RoadScene::player_mode() const {
  return impl_->player;
}
ecs::Entity RoadScene::player_car() const {
  return impl_->player ? impl_->ego_car : ecs::Entity{};
}
bool RoadScene::driver_view(DriverView& out) const {
  const Impl& s = *impl_;
  if (!s.player) return false;
  const physics::RigidCar& car = s.world.get<physics::RigidCar>(s.ego_car);
  out = DriverView{};
  out.position = physics::model_origin(car);
  out.forward = car.state.orientation * glm::dvec3(0, 0, 1);
  out.left = car.state.orientation * glm::dvec3(1, 0, 0);
  out.speed = physics::forward_speed(car);
  out.rpm = car.state.engine_rpm;
  out.gear = car.state.gear;
  road::LanePosition at;
  if (!driving_lane_at(s.road, out.position, at)) return true;
  out.on_lane = true;
  out.road = at.road;
  out.lane = at.lane;
  out.section = at.section;
  out.s = at.s;
  // Driving lanes beside it: same sign of id (same direction), type driving.
  const road::Road& r = s.net.roads[static_cast<std::size_t>(at.road)];
  const road::LaneSection& sec = r.sections[static_cast<std::size_t>(at.section)];
  const int dir = at.lane < 0 ? -1 : 1;  // ids grow outwards: to the right for right lanes
  for (int id = at.lane + dir; sec.lane(id); id += dir)
    out.lanes_right += sec.lane(id)->type == road::LaneType::driving;
  for (int id = at.lane - dir; id != 0 && sec.lane(id); id -= dir)
    out.lanes_left += sec.lane(id)->type == road::LaneType::driving;
  // The nearest car ahead in the lane, as the autopilot finds its leader.
  leader_in_lane(s.road, at, out.leader_gap, out.leader_speed);
  return true;
}
bool RoadScene::lane_target(const DriverView& view, double lookahead_m, double lateral_m,
                            glm::dvec3& out) const {
  const Impl& s = *impl_;
  if (!s.player || !view.on_lane) return false;
  const road::LanePosition at{view.road, view.section, view.lane, view.s};
  // The lane centre ahead, shifted sideways in the lane's own frame.
  const road::WalkResult w = road::walk(s.net, *s.graph, at, std::max(0.0, lookahead_m), 0);
  glm::dvec3 pos;
  glm::quat rot;
  if (!lane_pose(s.net, w.position, 0.0, pos, rot, false)) return false;
  out = pos + lateral_m * glm::dvec3(rot * glm::vec3(1, 0, 0));
  return true;
}
bool RoadScene::surface_below(const glm::dvec3& p, double& surface_y) const {
  if (!impl_->player || !impl_->physics_scene || !impl_->physics_scene->ground) return false;
  physics::GroundHit hit;
  if (!impl_->physics_scene->ground->raycast(p + glm::dvec3(0, 100, 0), glm::dvec3(0, -1, 0), 1e4, hit))
    return false;
  surface_y = hit.point.y;
  return true;
}
int RoadScene::player_gear() const {
  if (!impl_->player) return 1;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.gear;
}
double RoadScene::player_rpm() const {
  if (!impl_->player) return 0.0;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.engine_rpm;
}
double RoadScene::steering_torque_nm() const {
  if (!impl_->player) return 0.0;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.steering_torque;
}
std::uint32_t RoadScene::resets() const {
  return impl_->drive().resets;
}
std::uint32_t RoadScene::handovers() const {
  return impl_->handover ? impl_->handover->handovers() : 0;
}
std::uint32_t RoadScene::cars_on_physics() const {
  return impl_->world.count<Released>();
}
void RoadScene::set_camera(CameraMode m) {
  impl_->rig().mode = m;
}
void RoadScene::set_wireframe_boxes(bool on) {
  impl_->wireframe = on;
}
OverlayCounts RoadScene::overlay_counts() const {
  return impl_->overlay.counts();
}
CameraMode RoadScene::camera() const {
  return impl_->world.get<CameraRig>(impl_->camera).mode;
}
void RoadScene::set_free_camera(const glm::dvec3& position, double yaw, double pitch) {
  CameraRig& rig = impl_->rig();
  rig.free_position = position;
  rig.free_yaw = yaw;
  rig.free_pitch = pitch;
}

visibility::CullParams& RoadScene::cull_params() {
  return impl_->culler.params();
}
visibility::Culler& RoadScene::culler() {
  return impl_->culler;
}
render::Renderer& RoadScene::renderer() {
  return impl_->renderer;
}
void RoadScene::reset_coherence() {
  impl_->culler.reset_coherence();
}
void RoadScene::report_frame_ms(double ms) {
  impl_->culler.report_frame_ms(ms);
}
double RoadScene::distance_m() const {
  return impl_->drive().distance;
}
double RoadScene::ego_speed_kmh() const {
  return impl_->drive().speed * 3.6;
}

visibility::FrameMetrics RoadScene::metrics() const {
  return impl_->frame_counts;
}

std::string RoadScene::describe_schedule() const {
  return game::describe_schedule(impl_->world.schedule(), impl_->mode(), impl_->order, impl_->has_traffic());
}

PipelineOrder RoadScene::pipeline_order() const {
  return impl_->order;
}

const visibility::GroundTruth* RoadScene::ground_truth() const {
  return impl_->truth.get();
}

bool RoadScene::measure_truth(visibility::FrameMetrics& m, std::string& error, bool colour) {
  Impl& s = *impl_;
  if (!s.truth) {
    s.truth = std::make_unique<visibility::GroundTruth>(s.device, s.renderer);
    if (!s.truth->init(s.gl->width(), s.gl->height(), error)) {
      s.truth.reset();
      return false;
    }
    s.truth->set_reference_lighting(s.scene_lighting);
  }
  render::CameraView view;
  if (!s.renderer.camera_view(s.world, s.gl->width(), s.gl->height(), view)) {
    error = "ground truth: the scene has no active camera";
    return false;
  }
  s.gl->bind_target();
  s.truth->colour = colour;
  const std::vector<std::uint8_t> frame = colour ? s.gl->read_rgba() : std::vector<std::uint8_t>{};
  const bool ok = s.truth->measure(s.world, view, frame, m, error);
  s.gl->bind_target();
  return ok;
}

}  // namespace cw::game
