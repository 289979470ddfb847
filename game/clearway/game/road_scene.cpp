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
#include "clearway/game/scene_road.hpp"
#include "clearway/game/scene_systems.hpp"
#include "clearway/game/traffic_source.hpp"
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
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/traffic_system.hpp"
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

// The scene's World, and what draws it. The state its systems share is in the World's resources
// (scene_road.hpp); the rest is entities.
struct RoadScene::Impl {
  gfx::GlContext* gl = nullptr;
  gfx::Device device;
  render::Renderer renderer{device};
  visibility::Culler culler{device, renderer};
  spatial::SceneHierarchy hierarchy;
  spatial::SpatialUpdate spatial_update{hierarchy};
  visibility::CullStats cull_stats;
  ecs::World world;
  ecs::Entity camera;
  ecs::Entity ego_car;  // the car the camera rides in: in the driver's view only its body, seen from inside
  std::unique_ptr<visibility::GroundTruth> truth;  // made by the first measure_truth()
  render::Lighting scene_lighting;                 // the scene's own lighting and fog
  std::string scene_name;
  double fog_m = 0.0;
  std::uint32_t tiles = 0, props = 0;
  PipelineOrder order = PipelineOrder::design;

  SceneRoad& road() { return world.resource<SceneRoad>(); }
  const SceneRoad& road() const { return world.resource<SceneRoad>(); }
  SceneTraffic& traffic() { return world.resource<SceneTraffic>(); }
  const SceneTraffic& traffic() const { return world.resource<SceneTraffic>(); }
  EgoDrive& drive() { return world.get<EgoDrive>(ego_car); }
  const EgoDrive& drive() const { return world.get<EgoDrive>(ego_car); }
  CameraRig& rig() { return world.get<CameraRig>(camera); }
  bool player() const { return world.has<physics::RigidCar>(ego_car); }
  DriveMode mode() const { return player() ? DriveMode::player : DriveMode::autopilot; }
  bool has_traffic() const { return traffic().backend != nullptr; }
  SceneParts parts() {
    return {world,          *gl,        device, renderer, culler, hierarchy,
            spatial_update, cull_stats, fog_m,  camera,   ego_car};
  }

  Status build(const SceneDesc& desc, const RoadSceneOptions& options);
  Status add_traffic(const SceneDesc& desc, const RoadSceneOptions& options, const TrafficModels& models);
  Status add_ego(const SceneDesc& desc, const RoadSceneOptions& options, const render::UploadOptions& up,
                 const road::LanePosition& start);
};

Result<std::unique_ptr<RoadScene>> RoadScene::create(gfx::GlContext& gl, const SceneDesc& desc,
                                                     const RoadSceneOptions& options) {
  std::unique_ptr<RoadScene> scene(new RoadScene());
  scene->impl_ = std::make_unique<Impl>();
  Impl& s = *scene->impl_;
  s.gl = &gl;
  s.scene_name = desc.name;
  if (Status st = s.build(desc, options); !st) return st;
  s.order = options.pipeline;
  if (Status st = add_scene_systems(s.parts(), s.mode(), s.order, s.has_traffic()); !st)
    return Status(st.code(), "scene '" + desc.name + "': " + st.message());
  SceneTraffic& t = s.traffic();
  if (t.backend) t.backend->follow(s.ego_car);

  if (t.embedded) {
    t.embedded->step(s.world, 0.0);  // the first fill, so that the scene starts with its traffic
    if (s.player()) {
      // Room for the player's car: at least the IDM equilibrium gap at its speed to the car ahead and
      // from the car behind, as traffic keeps for itself (idm.hpp), so the first throttle is no crash.
      const traffic::IdmParams& idm = t.embedded->sim().config().car.idm;
      const double speed = s.drive().speed;
      const double gap =
          std::min(traffic::idm_equilibrium_gap(idm, idm.v0, std::min(speed, 0.95 * idm.v0)), kMaxSpawnGapM);
      // Traffic places a car by its front bumper: the leader's must be the gap, its own length (a truck's
      // at most) and half the ego beyond the ego's centre; the follower's the gap and half the ego behind.
      const double half = 0.5 * t.embedded->sim().config().ego_length;
      t.embedded->clear_lane_around(s.world, s.drive().lane, half + gap + kLongestVehicleM, half + gap);
    }
  }
  return scene;
}

Status RoadScene::Impl::build(const SceneDesc& desc, const RoadSceneOptions& options) {
  constexpr double kPi = std::numbers::pi;
  SceneRoad& r = world.emplace_resource<SceneRoad>();
  if (Status st = road::load_xodr(desc.road, r.net); !st) return st;
  r.graph = std::make_unique<road::LaneGraph>(r.net);
  r.ego.net = &r.net;
  r.ego.graph = r.graph.get();
  world.emplace_resource<StepHooks>();
  world.emplace_resource<CullingOverlay>();
  world.emplace_resource<FrameCounts>();
  for (const std::string& name : desc.systems) {
    if (name != "traffic" && name != "spatial" && name != "visibility" && name != "render") {
      return {Errc::bad_value, desc.name + ": unknown system '" + name +
                                   "' in /systems; expected traffic, spatial, visibility or render"};
    }
  }
  if (Status st = renderer.init(); !st) return st;
  if (Status st = culler.init(gl->width(), gl->height()); !st) return st;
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

  if (Status st = build_static_scene(world, device, renderer, r.net, desc, tiles, props); !st) return st;
  if (const Status st = spatial::build_static_hierarchy(world, hierarchy); !st)
    return {st.code(), desc.road + ": " + st.message()};
  const render::UploadOptions up = vehicle_upload_options(options.lod_cache_dir);
  TrafficModels models;
  if (Status st = upload_traffic_models(device, renderer, desc, up, models,
                                        options.traffic_source == TrafficSource::sumo);
      !st)
    return st;
  road::LanePosition start;
  if (Status st = spawn_position(r.net, desc, start); !st) return st;
  if (options.traffic_source == TrafficSource::sumo && options.sumo_order > 1) {
    // Drivers sharing a SUMO server start one behind the other, 30 m apart along the lane, not inside
    // each other.
    start = road::walk(r.net, *r.graph, start, kDriverSpacingM * (options.sumo_order - 1), 0).position;
  }
  if (Status st = add_traffic(desc, options, models); !st) return st;
  return add_ego(desc, options, up, start);
}

// Traffic from the source the options name (traffic_source.hpp); each AI car is an entity with the sedan,
// van or truck model, whatever its source.
Status RoadScene::Impl::add_traffic(const SceneDesc& desc, const RoadSceneOptions& options,
                                    const TrafficModels& models) {
  SceneRoad& r = road();
  SceneTraffic& t = world.emplace_resource<SceneTraffic>();
  if (Status st = make_traffic(desc, options, r.net, *r.graph, world, t); !st) return st;
  if (t.backend) {
    // Each car gets the next paint of the palette, in the order they are spawned.
    t.backend->on_spawn([&rd = renderer, models, painted = std::uint32_t{0}](
                            ecs::World& w, ecs::Entity e, traffic::VehicleType type) mutable {
      dress_ai_car(w, e, type, models, rd, painted);
    });
  }
  r.ego.traffic = t.embedded;
  r.ego.leader_ahead = std::move(t.leader_ahead);  // EgoRoad is its only reader
  return Status::ok();
}

// The ego car, and the camera that rides in it. The driver's eye sits inside the car's box, so every
// frame exercises the culler's camera-inside-box case. In the driver's view the car is drawn as a
// cockpit (scene_build.hpp).
Status RoadScene::Impl::add_ego(const SceneDesc& desc, const RoadSceneOptions& options,
                                const render::UploadOptions& up, const road::LanePosition& start) {
  SceneRoad& r = road();
  const road::RoadNetwork& net = r.net;
  EgoDrive d;
  d.lane = start;
  d.speed = (options.ego_speed_kmh >= 0.0 ? options.ego_speed_kmh : desc.spawn_speed_kmh) / 3.6;
  d.set_speed = d.speed;
  d.ghost = options.autopilot_ghost;
  Result<std::optional<LapRun>> lap_run = make_lap_run(desc, net, start);
  if (!lap_run) return lap_run.status();

  EgoModels looks;
  if (Status st = upload_ego_models(device, renderer, options.player_vehicle, up, looks); !st) return st;
  const bool at_the_wheel = !options.player_vehicle.empty();
  traffic::TrafficSystem* embedded = traffic().embedded;
  ego_car = world.create();
  world.add<scene::Transform>(ego_car);
  world.add<render::Renderable>(ego_car, render::Renderable{looks.cockpit, content::kCarPaints[0]});
  world.add<scene::Visibility>(ego_car);
  world.add<spatial::LocalBounds>(ego_car, spatial::LocalBounds{renderer.model(looks.cockpit)->bounds});
  world.add<spatial::WorldBounds>(ego_car);
  world.add<spatial::Dynamic>(ego_car);
  world.add<EgoDrive>(ego_car, d);
  if (embedded) {
    embedded->follow(ego_car);  // the ego's traffic state rides on its own entity
    embedded->set_ego(front_bumper(r.ego, start), d.speed);
  }
  if (*lap_run) world.add<LapRun>(ego_car, std::move(**lap_run));
  place_on_lane(world, ego_car, net, start);
  if (at_the_wheel) {
    // The surface the tyres touch: the road network and the same terrain the tiles were meshed from.
    const road::SceneOptions so = tile_options(desc);
    r.locator = std::make_unique<road::RoadLocator>(net, 2.0, 3.0);
    if (desc.terrain) r.terrain = road::build_heightfield(net, so.terrain);
    r.physics = std::make_shared<physics::PhysicsScene>();
    r.physics->ground =
        std::make_shared<physics::RoadGround>(net, *r.locator, desc.terrain ? &r.terrain : nullptr);
    // The guardrails the tiles draw, as boxes the car cannot pass (physics/guardrails.hpp).
    r.physics->barriers = physics::BarrierSet(physics::guardrail_barriers(net, so.surface));
    r.ego.locator = r.locator.get();
    r.ego.ground = r.physics->ground.get();
    world.add<physics::RigidCar>(ego_car, physics::make_car(looks.physics_model));
    Handover::Setup hs{embedded, r.ego.ground, &renderer, &hierarchy, {}};
    if (Status st = load_traffic_physics(desc, hs.models); !st) return st;
    world.emplace_resource<Handover>(std::move(hs));
    world.add<physics::CarControls>(ego_car);
    reset_to_lane(world, ego_car, r.ego, start);
    physics::set_speed(world.get<physics::RigidCar>(ego_car), d.speed);
  }
  camera = world.create();
  world.add<scene::Transform>(camera);
  world.add<render::Camera>(
      camera, render::Camera{60.0f, 0.1f, static_cast<float>(std::max(2000.0, desc.fog_m * 1.2))});
  world.add<render::ActiveCamera>(camera);
  world.add<CameraRig>(camera, CameraRig{ego_car, CameraMode::driver, looks.full, looks.cockpit});
  update_camera_rigs(world, renderer);
  track_ego_motion(world, culler);
  return Status::ok();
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
  if (const auto& backend = impl_->traffic().backend) h += backend->state_hash();
  return h;
}
TrafficSource RoadScene::traffic_source() const {
  return impl_->traffic().source;
}
std::string RoadScene::traffic_description() const {
  const auto& backend = impl_->traffic().backend;
  return backend ? backend->describe() : std::string();
}
std::string RoadScene::traffic_failure() const {
  const auto& backend = impl_->traffic().backend;
  return backend ? backend->failure() : std::string();
}
traffic::TrafficSim* RoadScene::traffic_sim() {
  traffic::TrafficSystem* embedded = impl_->traffic().embedded;
  return embedded ? &embedded->sim() : nullptr;
}
bool RoadScene::set_traffic_density(double cars_per_km_per_lane) {
  const auto& backend = impl_->traffic().backend;
  return backend && backend->set_density(cars_per_km_per_lane);
}
double RoadScene::traffic_density() const {
  const auto& backend = impl_->traffic().backend;
  return backend ? backend->density() : 0.0;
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
  impl_->world.resource<StepHooks>() = std::move(hooks);
}
std::uint64_t RoadScene::steps() const {
  return impl_->world.schedule().fixed_step().steps();
}
bool RoadScene::player_mode() const {
  return impl_->player();
}
ecs::Entity RoadScene::player_car() const {
  return impl_->player() ? impl_->ego_car : ecs::Entity{};
}
bool RoadScene::driver_view(DriverView& out) const {
  const Impl& s = *impl_;
  if (!s.player()) return false;
  const physics::RigidCar& car = s.world.get<physics::RigidCar>(s.ego_car);
  out = DriverView{};
  out.position = physics::model_origin(car);
  out.forward = car.state.orientation * glm::dvec3(0, 0, 1);
  out.left = car.state.orientation * glm::dvec3(1, 0, 0);
  out.speed = physics::forward_speed(car);
  out.rpm = car.state.engine_rpm;
  out.gear = car.state.gear;
  road::LanePosition at;
  const SceneRoad& road = s.road();
  if (!driving_lane_at(road.ego, out.position, at)) return true;
  out.on_lane = true;
  out.road = at.road;
  out.lane = at.lane;
  out.section = at.section;
  out.s = at.s;
  // Driving lanes beside it: same sign of id (same direction), type driving.
  const road::Road& r = road.net.roads[static_cast<std::size_t>(at.road)];
  const road::LaneSection& sec = r.sections[static_cast<std::size_t>(at.section)];
  const int dir = at.lane < 0 ? -1 : 1;  // ids grow outwards: to the right for right lanes
  for (int id = at.lane + dir; sec.lane(id); id += dir)
    out.lanes_right += sec.lane(id)->type == road::LaneType::driving;
  for (int id = at.lane - dir; id != 0 && sec.lane(id); id -= dir)
    out.lanes_left += sec.lane(id)->type == road::LaneType::driving;
  // The nearest car ahead in the lane, as the autopilot finds its leader.
  leader_in_lane(road.ego, at, out.leader_gap, out.leader_speed);
  return true;
}
bool RoadScene::lane_target(const DriverView& view, double lookahead_m, double lateral_m,
                            glm::dvec3& out) const {
  const Impl& s = *impl_;
  if (!s.player() || !view.on_lane) return false;
  const SceneRoad& road = s.road();
  const road::LanePosition at{view.road, view.section, view.lane, view.s};
  // The lane centre ahead, shifted sideways in the lane's own frame.
  const road::WalkResult w = road::walk(road.net, *road.graph, at, std::max(0.0, lookahead_m), 0);
  glm::dvec3 pos;
  glm::quat rot;
  if (!lane_pose(road.net, w.position, 0.0, pos, rot, false)) return false;
  out = pos + lateral_m * glm::dvec3(rot * glm::vec3(1, 0, 0));
  return true;
}
bool RoadScene::surface_below(const glm::dvec3& p, double& surface_y) const {
  const std::shared_ptr<physics::PhysicsScene>& physics = impl_->road().physics;
  if (!impl_->player() || !physics || !physics->ground) return false;
  physics::GroundHit hit;
  if (!physics->ground->raycast(p + glm::dvec3(0, 100, 0), glm::dvec3(0, -1, 0), 1e4, hit)) return false;
  surface_y = hit.point.y;
  return true;
}
int RoadScene::player_gear() const {
  if (!impl_->player()) return 1;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.gear;
}
double RoadScene::player_rpm() const {
  if (!impl_->player()) return 0.0;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.engine_rpm;
}
double RoadScene::steering_torque_nm() const {
  if (!impl_->player()) return 0.0;
  return impl_->world.get<physics::RigidCar>(impl_->ego_car).state.steering_torque;
}
std::uint32_t RoadScene::resets() const {
  return impl_->drive().resets;
}
std::uint32_t RoadScene::handovers() const {
  const Handover* h = impl_->world.try_resource<Handover>();
  return h ? h->handovers() : 0;
}
std::uint32_t RoadScene::cars_on_physics() const {
  return impl_->world.count<Released>();
}
void RoadScene::set_camera(CameraMode m) {
  impl_->rig().mode = m;
}
void RoadScene::set_wireframe_boxes(bool on) {
  impl_->rig().boxes = on;
}
OverlayCounts RoadScene::overlay_counts() const {
  return impl_->world.resource<CullingOverlay>().counts();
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
  return impl_->world.resource<FrameCounts>().metrics;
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

Status RoadScene::measure_truth(visibility::FrameMetrics& m, bool colour) {
  Impl& s = *impl_;
  if (!s.truth) {
    s.truth = std::make_unique<visibility::GroundTruth>(s.device, s.renderer);
    if (Status st = s.truth->init(s.gl->width(), s.gl->height()); !st) {
      s.truth.reset();
      return st;
    }
    s.truth->set_reference_lighting(s.scene_lighting);
  }
  render::CameraView view;
  if (!s.renderer.camera_view(s.world, s.gl->width(), s.gl->height(), view))
    return {Errc::missing_component, "ground truth: the scene has no active camera"};
  s.gl->bind_target();
  s.truth->colour = colour;
  const std::vector<std::uint8_t> frame = colour ? s.gl->read_rgba() : std::vector<std::uint8_t>{};
  Status measured = s.truth->measure(s.world, view, frame, m);
  s.gl->bind_target();
  return measured;
}

}  // namespace cw::game
