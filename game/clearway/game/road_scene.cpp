#include "clearway/game/road_scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <random>

#include "clearway/game/camera_rig.hpp"
#include "clearway/game/culling_overlay.hpp"
#include "clearway/game/lap_timer.hpp"
#include "clearway/assets/gltf.hpp"
#include "clearway/content/vehicle_def.hpp"
#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/lines.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/scene_tiles.hpp"
#include "clearway/road/surface.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/physics/collision.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/physics/car.hpp"
#include "clearway/physics/ground.hpp"
#include "clearway/physics/guardrails.hpp"
#include "clearway/physics/physics_system.hpp"
#include "clearway/platform/assert.hpp"
#include "clearway/road/terrain.hpp"
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/traffic/vehicle.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {
namespace {

constexpr double kPi = std::numbers::pi;
// The player's spawn gap is the IDM equilibrium gap, capped where it grows without bound near v0 (m).
constexpr double kMaxSpawnGapM = 150.0;
// m, bumper to bumper, at least any shipped vehicle's (the truck is about 12 m).
constexpr double kLongestVehicleM = 16.0;
constexpr double kReclaimClearanceM = 1.0;  // a released car goes back to the AI only this far from the player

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
  std::unique_ptr<traffic::TrafficSystem> traffic;  // null when the scene has no traffic
  road::LanePosition ego;
  double ego_speed = 0;
  double ego_set_speed = 0;  // m/s, the autopilot's desired speed
  mutable std::vector<traffic::CarId> cars_scratch;  // leader_in_lane's list, kept to spare an allocation
  // Player mode: the car is a physics::RigidCar on the road and terrain surface.
  bool player = false;
  std::shared_ptr<physics::PhysicsScene> physics_scene;
  road::Heightfield terrain_field;
  std::unique_ptr<road::RoadLocator> locator;
  PlayerControls controls;
  std::uint32_t reset_count = 0;
  bool ghost = false;     // RoadSceneOptions::autopilot_ghost
  double distance = 0.0;  // m driven by the ego car
  // For AI cars handed to physics, by traffic::VehicleType (car, van, truck; the truck only when the scene
  // has trucks).
  std::shared_ptr<const physics::CarModel> ai_models[traffic::kVehicleTypes];
  struct Released {
    ecs::Entity entity;
    double age_s, still_s;
  };
  std::vector<Released> released;
  std::uint32_t handovers = 0;
  std::uint32_t model_full = 0, model_cockpit = 0;
  bool have_heading = false;
  double last_heading = 0;  // rad, of the camera, for the ego yaw rate
  std::unique_ptr<visibility::GroundTruth> truth;
  render::Lighting scene_lighting;  // the scene's own lighting and fog
  ecs::Entity camera;
  ecs::Entity ego_car;  // the player's car: in the driver's view only its body, seen from inside
  std::uint32_t tiles = 0;
  std::uint32_t props = 0;
  std::mt19937 rng;
  std::uint32_t spawned = 0;  // AI cars spawned so far (their paint cycles through a palette)
  StepHooks hooks;
  std::string scene_name;
  std::unique_ptr<LapTimer> laps;  // null: the scene has no course
  CullingOverlay overlay;
  bool wireframe = false;
  double fog_m = 0.0;

  // The culling view and the wireframe boxes, after the frame was rendered from the driver's eye.
  void draw_overlays() {
    const bool top = rig().mode == CameraMode::culling;
    if (!top && !wireframe) return;
    overlay.draw({world, *gl, device, renderer, culler, hierarchy, cull_stats, fog_m, camera, ego_car}, top);
  }

  road::LanePosition spawn;  // where a lap starts again after the finish

  // After the ego's step: the lap timer learns where the car is; at the finish the car goes back to the
  // spawn point for the next lap.
  void time_lap(const ecs::FrameTime& t) {
    if (!laps) return;
    // The time at the end of this step: steps completed before it, plus this one.
    const LapTimer::Event e = laps->update(ego.road, ego.s, static_cast<double>(t.step + 1) * t.dt);
    if (e != LapTimer::Event::finished) return;
    if (player) {
      reset_player(spawn, false);
    } else {
      place(ego_car, spawn);
    }
    ego = spawn;
    laps->forget_position();
  }

  // World pose of a lane position, facing the direction of travel (right lanes run with s).
  bool pose(const road::LanePosition& p, double height, glm::dvec3& pos, glm::quat& rot,
            bool camera_rotation) const {
    const road::Road& r = net.roads[static_cast<std::size_t>(p.road)];
    double ti = 0, to = 0;
    if (!road::lane_edges(r, static_cast<std::size_t>(p.section), p.lane, p.s, ti, to)) return false;
    const road::Pose q = road::pose_at(r, p.s, 0.5 * (ti + to));
    pos = road::to_engine(q.position) + glm::dvec3(0.0, height, 0.0);
    // Inertial heading h (from +x towards +y) points the engine direction (cos h, 0, −sin h). A model's
    // front (+z) turns onto it about +y by h + π/2; a camera's view (−z) by h − π/2.
    double yaw = q.heading + (p.lane > 0 ? kPi : 0.0);
    const double pitch = p.lane > 0 ? -q.pitch : q.pitch;
    yaw += camera_rotation ? -0.5 * kPi : 0.5 * kPi;
    const glm::quat turn = glm::angleAxis(static_cast<float>(yaw), glm::vec3(0, 1, 0));
    // Climbing tilts the front up: about the local x axis, −pitch for a model (+z front), +pitch for a
    // camera (−z view).
    const float tilt = static_cast<float>(camera_rotation ? pitch : -pitch);
    rot = turn * glm::angleAxis(tilt, glm::vec3(1, 0, 0));
    return true;
  }

  bool place(ecs::Entity e, const road::LanePosition& p) {
    glm::dvec3 pos;
    glm::quat rot;
    if (!pose(p, 0.0, pos, rot, false)) return false;
    scene::Transform& t = world.get<scene::Transform>(e);
    t.position = pos;
    t.rotation = rot;
    return true;
  }

  // The nearest AI car ahead of `at` (a car's centre, in its lane): its bumper-to-bumper gap (m) and speed
  // (m/s), both left as they are when there is none. A car whose lane change is leaving this
  // lane still counts. The car's s is its front bumper, ours our centre; right lanes (id < 0) run with s.
  // A leader is a car whose front bumper is ahead of ours, the rule traffic uses for the ego too, so two
  // overlapping cars never both wait for each other.
  void leader_in_lane(const road::LanePosition& at, double& gap, double& speed) const {
    const double half = 0.5 * traffic->sim().config().ego_length;  // our centre to our front bumper
    traffic->sim().cars(cars_scratch);
    for (const traffic::CarId id : cars_scratch) {
      traffic::CarState c;
      if (!traffic->sim().state(id, c) || c.position.road != at.road ||
          (c.position.lane != at.lane && c.changing_from != at.lane))
        continue;
      const double ahead = at.lane < 0 ? c.position.s - at.s : at.s - c.position.s;
      const double g = ahead - c.length - half;
      if (ahead > half && g < gap) {
        gap = g;
        speed = c.speed;
      }
    }
  }

  // The ego car on autopilot: it keeps its lane at its set speed, and tells traffic where it is (a
  // leader or follower for the AI cars, and the centre of spawning).
  void step(const ecs::FrameTime& t) {
    if (traffic && !ghost) {
      // Car following with IDM towards the set speed (Treiber et al. 2000), so the autopilot never
      // drives into the car ahead in its lane; the set speed is the desired speed v0.
      const traffic::TrafficConfig& tcfg = traffic->sim().config();
      const traffic::IdmParams& idm = tcfg.car.idm;
      double gap = 1e9, leader_speed = ego_set_speed;
      leader_in_lane(ego, gap, leader_speed);
      const double a = gap < 500.0 ? traffic::idm_acceleration(idm, ego_set_speed, ego_speed,
                                                               std::max(gap, 0.1), ego_speed - leader_speed)
                                   : traffic::idm_acceleration(idm, ego_set_speed, ego_speed, 1e9, 0.0);
      ego_speed = std::max(0.0, ego_speed + a * t.dt);
    }
    road::WalkResult w = road::walk(net, *graph, ego, ego_speed * t.dt, 0);
    ego = w.position;
    distance += w.travelled;
    place(ego_car, ego);
    time_lap(t);
    if (traffic) traffic->set_ego(front_bumper(ego), ego_speed);
  }

  // Traffic positions a car by its front bumper; the ego's lane position is its centre (the model
  // origin), half the ego's length behind the bumper. Right lanes (id < 0) run with increasing s.
  road::LanePosition front_bumper(road::LanePosition p) const {
    const double len = net.roads[static_cast<std::size_t>(p.road)].length;
    const double half = traffic ? 0.5 * traffic->sim().config().ego_length : 0.0;
    p.s = std::clamp(p.s + (p.lane < 0 ? half : -half), 0.0, len);
    return p;
  }

  // The driving lane under a world point (within 0.5 m of the lanes), or false.
  bool lane_position_at(const glm::dvec3& p, road::LanePosition& out) const {
    road::LanePosition at;
    if (!road::locate_lane(*locator, net, p, 0.5, at)) return false;
    const road::Lane* lane =
        net.roads[static_cast<std::size_t>(at.road)].sections[static_cast<std::size_t>(at.section)].lane(
            at.lane);
    if (!lane || lane->type != road::LaneType::driving) return false;
    out = at;
    return true;
  }

  // Puts the player's car back at rest-ish on the centre of `lane`, facing the direction of travel.
  // `counted`: a collision or a reset request (resets()), not the start or a new lap.
  void reset_player(const road::LanePosition& lane, bool counted) {
    glm::dvec3 pos;
    glm::quat rot;
    if (!pose(lane, 0.0, pos, rot, false)) return;
    physics::RigidCar& car = world.get<physics::RigidCar>(ego_car);
    const double yaw = scene::heading_of(rot);
    const double speed = std::clamp(physics::forward_speed(car), 0.0, 10.0);
    if (physics::place_on_ground(car, *physics_scene->ground, pos + glm::dvec3(0, 0.3, 0), yaw)) {
      physics::set_speed(car, speed);
      car.state.steer_angle = 0.0;  // straight ahead, whatever the wheel was doing
    }
    world.get<scene::Transform>(ego_car) = physics::car_transform(car);
    if (counted) ++reset_count;
  }

  // Before physics: the player's controls onto the car (steer: input +1 is right, physics +1 is left).
  void player_controls() {
    physics::CarControls& c = world.get<physics::CarControls>(ego_car);
    const physics::RigidCar& car = world.get<physics::RigidCar>(ego_car);
    c.steer = -std::clamp(controls.steer, -1.0, 1.0);
    c.throttle = std::clamp(controls.throttle, 0.0, 1.0);
    c.brake = std::clamp(controls.brake, 0.0, 1.0);
    c.handbrake = std::clamp(controls.handbrake, 0.0, 1.0);
    c.automatic = true;
    const double v = physics::forward_speed(car);
    // Automatic gearbox: "down" at a standstill selects reverse, "up" selects drive again.
    if (controls.gear_down && std::abs(v) < 1.0) c.gear = -1;
    if (controls.gear_up && c.gear < 1) c.gear = 1;
    controls.gear_up = controls.gear_down = false;  // edges act once
  }

  // After physics: traffic learns where the player is; an AI car the player touches is handed to
  // physics, and the contact between the two plays out (collision.hpp); the reset key puts the player
  // back in its lane.
  void player_lane(const ecs::FrameTime& t) {
    const physics::RigidCar& car = world.get<physics::RigidCar>(ego_car);
    const glm::dvec3 origin = physics::model_origin(car);
    road::LanePosition at;
    if (lane_position_at(origin, at)) {
      ego = at;
      ego_speed = std::abs(physics::forward_speed(car));
      distance += ego_speed * t.dt;  // over one fixed step
      if (traffic) traffic->set_ego(front_bumper(ego), ego_speed);
    } else if (traffic) {
      traffic->set_centre(origin);
    }
    const bool reset = controls.reset;
    controls.reset = false;
    if (traffic) {
      const ecs::Entity struck = ai_car_touching(physics::car_box(car));
      if (!struck.is_null()) hand_to_physics(struck);
    }
    if (reset) reset_player(ego, true);
    time_lap(t);
    settle_released(t.dt);
  }

  // The switch from kinematic to full physics: an AI car the player hits becomes a
  // physics::RigidCar at its pose and speed, braking gently as a startled driver would; traffic keeps it
  // as an obstacle in its lane meanwhile (TrafficSystem::release). Once it has stood still for 3 s, or
  // after 20 s, it goes back to the AI where it is (TrafficSystem::reclaim).
  void hand_to_physics(ecs::Entity e) {
    const traffic::TrafficCar* tc = world.try_get<traffic::TrafficCar>(e);
    if (!tc || !ai_models[0] || world.has<physics::RigidCar>(e)) return;
    traffic::CarState st;
    const double speed = traffic->sim().state(tc->id, st) ? st.speed : 0.0;
    const scene::Transform t = world.get<scene::Transform>(e);
    const double yaw = scene::heading_of(t.rotation);
    const std::shared_ptr<const physics::CarModel>& model = ai_models[static_cast<int>(tc->type)];
    if (!model) return;
    physics::RigidCar car = physics::make_car(model);
    if (!physics::place_on_ground(car, *physics_scene->ground, t.position + glm::dvec3(0, 0.3, 0), yaw))
      return;
    if (!traffic->release(world, e)) return;
    physics::set_speed(car, speed);
    world.add<physics::RigidCar>(e, std::move(car));
    physics::CarControls c;
    c.brake = 0.3;
    world.add<physics::CarControls>(e, c);
    released.push_back(Released{e, 0.0, 0.0});
    ++handovers;
  }

  // The first AI car still driven by traffic whose box (its model's bounds at its pose) overlaps `box`,
  // or null.
  ecs::Entity ai_car_touching(const physics::Obb& box) {
    ecs::Entity found;
    world.view<traffic::TrafficCar, scene::Transform, render::Renderable>().each(
        [&](ecs::Entity e, const traffic::TrafficCar& tc, const scene::Transform& t,
            const render::Renderable& r) {
          if (!found.is_null() || tc.released || glm::length(t.position - box.centre) > 12.0) return;
          const render::RenderModel* m = renderer.model(r.model);
          if (!m || m->bounds.empty()) return;
          const physics::Obb other = physics::box_at_pose(t, m->bounds);
          physics::Contact contact;
          if (physics::obb_overlap(box, other, contact)) found = e;
        });
    return found;
  }

  // A released car is a dynamic body too: an AI car it runs into is handed to physics as well.
  void spread_contacts() {
    const std::size_t n = released.size();
    for (std::size_t i = 0; i < n; ++i) {
      const physics::RigidCar* car =
          world.alive(released[i].entity) ? world.try_get<physics::RigidCar>(released[i].entity) : nullptr;
      if (!car) continue;
      const physics::Obb mine = physics::car_box(*car);
      const ecs::Entity struck = ai_car_touching(mine);
      if (!struck.is_null()) hand_to_physics(struck);
    }
  }

  // Whether the car's box grown by `clearance` (m) overlaps the player's car (false outside player mode).
  bool near_player(const physics::RigidCar& car, double clearance) const {
    const physics::RigidCar* mine = player ? world.try_get<physics::RigidCar>(ego_car) : nullptr;
    physics::Contact c;
    return mine && physics::obb_overlap(physics::grown(physics::car_box(car), clearance), physics::car_box(*mine), c);
  }

  void settle_released(double step_s) {
    spread_contacts();
    for (std::size_t i = 0; i < released.size();) {
      Released& r = released[i];
      const physics::RigidCar* car =
          world.alive(r.entity) ? world.try_get<physics::RigidCar>(r.entity) : nullptr;
      if (!car) {
        released.erase(released.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      r.age_s += step_s;
      r.still_s = glm::length(car->state.velocity) < 0.3 ? r.still_s + step_s : 0.0;
      // Back to the AI once it has stood for 3 s or after 20 s, but never while it is within a metre of
      // the player's car: the AI puts it on its lane centre, and a car still pressed against the player
      // would be struck again at once. Traffic refuses it while it touches an AI car (reclaim()); it
      // stays a physics body then, and is tried again next step.
      if ((r.still_s > 3.0 || r.age_s > 20.0) && !near_player(*car, kReclaimClearanceM) &&
          traffic->reclaim(world, r.entity)) {
        const bool removed = static_cast<bool>(world.remove<physics::CarControls>(r.entity)) &&
                             static_cast<bool>(world.remove<physics::RigidCar>(r.entity));
        CW_ASSERT(removed, "a released car has its physics components");
        (void)removed;
        released.erase(released.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      ++i;
    }
  }

  CameraRig& rig() { return world.get<CameraRig>(camera); }

  // The ego car's motion for the adaptive culler: speed, and yaw rate from the heading change over one
  // 60 Hz frame (once per frame, after the camera rig).
  void track_ego_motion() {
    const double heading = scene::heading_of(world.get<scene::Transform>(ego_car).rotation);
    double yaw_rate = 0.0;
    if (have_heading) {
      double d = heading - last_heading;
      while (d > kPi) d -= 2.0 * kPi;
      while (d < -kPi) d += 2.0 * kPi;
      yaw_rate = d * 60.0;
    }
    last_heading = heading;
    have_heading = true;
    culler.set_motion(visibility::EgoMotion{ego_speed, yaw_rate});
  }
};

std::unique_ptr<RoadScene> RoadScene::create(gfx::GlContext& gl, const SceneDesc& desc,
                                             const RoadSceneOptions& options, std::string& error) {
  std::unique_ptr<RoadScene> scene(new RoadScene());
  scene->impl_ = std::make_unique<Impl>();
  Impl& s = *scene->impl_;
  s.gl = &gl;
  s.scene_name = desc.name;
  s.rng.seed(options.traffic_seed >= 0 ? static_cast<std::uint32_t>(options.traffic_seed)
                                       : desc.traffic_seed);
  if (!road::load_xodr(desc.road, s.net, error)) return nullptr;
  s.graph = std::make_unique<road::LaneGraph>(s.net);
  // A scene declares the systems it needs; without a list it gets them all.
  auto wants = [&desc](const char* system) {
    return desc.systems.empty() ||
           std::find(desc.systems.begin(), desc.systems.end(), system) != desc.systems.end();
  };
  for (const std::string& name : desc.systems) {
    if (name != "traffic" && name != "spatial" && name != "visibility" && name != "render") {
      error = desc.name + ": unknown system '" + name +
              "' in /systems; expected traffic, spatial, visibility or render";
      return nullptr;
    }
  }
  if (!s.renderer.init(error) || !s.culler.init(gl.width(), gl.height(), error)) return nullptr;
  s.culler.params().algorithm = wants("visibility") ? options.algorithm : visibility::Algorithm::none;
  render::Lighting& light = s.renderer.lighting();
  light.fog_distance_m = desc.fog_m;
  s.fog_m = desc.fog_m;
  s.culler.params().lookahead.d_max_m = desc.fog_m;
  // The sun climbs from 0° at 6 h to 60° at noon and sets at 18 h, from the south-east to the south-west.
  const double day = std::clamp((desc.time_of_day_h - 6.0) / 12.0, 0.02, 0.98);
  const double elevation = std::sin(day * kPi) * 60.0 * kPi / 180.0, azimuth = (day - 0.5) * kPi;
  light.sun_direction = glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                  std::cos(azimuth) * std::cos(elevation));
  s.scene_lighting = light;  // the reference's lighting (DESIGN.md §5), whatever a culler does later

  // Static tiles.
  road::SceneOptions so;
  so.terrain_enabled = desc.terrain;
  so.terrain.seed = desc.terrain_seed;
  so.terrain.amplitude = desc.terrain_amplitude_m;
  so.terrain.wavelength = desc.terrain_wavelength_m;
  const std::vector<road::Tile> tiles = road::build_scene_tiles(s.net, so);
  // The lane-marking atlas (road/surface.hpp): one 64-texel column per (inner, outer) marking pair.
  const std::vector<std::uint8_t> lanes_px = road::lane_marking_texture(64, 256);
  gfx::TextureDesc td;
  td.width = 64 * road::kMarkColumns;
  td.height = 256;
  td.rgba = lanes_px.data();
  const std::uint32_t mat_road =
      s.renderer.add_material({glm::vec4(1.0f), s.device.create_texture(td), false});
  const std::uint32_t mat_shoulder = s.renderer.add_material({{0.34f, 0.34f, 0.35f, 1.0f}, {}, false});
  const std::uint32_t mat_junction = s.renderer.add_material({{0.27f, 0.27f, 0.28f, 1.0f}, {}, false});
  const std::uint32_t mat_rail = s.renderer.add_material({{0.70f, 0.71f, 0.72f, 1.0f}, {}, false});
  const std::uint32_t mat_terrain = s.renderer.add_material({{0.33f, 0.50f, 0.24f, 1.0f}, {}, false});
  for (const road::Tile& tile : tiles) {
    if (tile.mesh.indices.empty()) continue;
    std::uint32_t material = mat_terrain;
    switch (tile.kind) {
      case road::TileKind::road:
        material = mat_road;
        break;
      case road::TileKind::shoulder:
        material = mat_shoulder;
        break;
      case road::TileKind::junction:
        material = mat_junction;
        break;
      case road::TileKind::guardrail:
        material = mat_rail;
        break;
      default:
        break;
    }
    // Level 0 and the terrain's coarser levels, chosen by the renderer from their projected deviation.
    render::RenderModel model;
    for (std::size_t l = 0; l <= tile.coarser.size(); ++l) {
      const assets::MeshData& m = l == 0 ? tile.mesh : tile.coarser[l - 1];
      const gfx::MeshId mesh = s.device.create_mesh(m.vertices, m.indices);
      if (!mesh.valid()) {
        error = desc.road + ": " + s.device.last_error();
        return nullptr;
      }
      model.lods.push_back({render::RenderPart{mesh, material, glm::mat4(1.0f)}});
    }
    if (!tile.coarser.empty()) {
      model.lod_error_m.assign(1, 0.0f);  // level 0
      model.lod_error_m.insert(model.lod_error_m.end(), tile.coarser_error_m.begin(),
                               tile.coarser_error_m.end());
    }
    const ecs::Entity e = s.world.create();
    s.world.add<scene::Transform>(e, scene::Transform{tile.origin, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    s.world.add<render::Renderable>(
        e, render::Renderable{s.renderer.add_model(std::move(model)), glm::vec4(1.0f)});
    s.world.add<scene::Visibility>(e);
    s.world.add<spatial::WorldBounds>(e, spatial::WorldBounds{tile.bounds});
    ++s.tiles;
  }
  // Props: static occluders beside the roads.
  if (!desc.props.empty()) {
    render::UploadOptions prop_upload;
    prop_upload.lod = false;
    const road::RoadLocator locator(s.net, 2.0, 3.0);
    for (const SceneDesc::PropRow& row : desc.props) {
      const assets::Model model = row.kind == "building" ? content::make_building()
                                  : row.kind == "tree"   ? content::make_tree()
                                                         : content::make_noise_barrier();
      const std::uint32_t id = render::upload_model(s.device, s.renderer, model, prop_upload, error);
      if (!id) return nullptr;
      const glm::vec3 half = 0.5f * model.bounds.extent();
      const double sink = row.kind == "building" ? 1.0 : 0.3;  // m into the ground, so slopes leave no gap
      for (const road::Road& r : s.net.roads) {
        if (r.junction >= 0) continue;
        for (double at = 0.5 * row.spacing_m; at < r.length - 0.5 * row.spacing_m; at += row.spacing_m) {
          double tmin = 0, tmax = 0;
          road::road_extent(r, at, tmin, tmax);
          for (int side : {-1, 1}) {
            const double t = side > 0 ? tmax + row.setback_m + half.z : tmin - row.setback_m - half.z;
            const road::Pose q = road::pose_at(r, at, t);
            // Keep clear of every road: the prop's centre and corners must all be off the lanes.
            bool clear = true;
            const double c = std::cos(q.heading), sn = std::sin(q.heading);
            for (const auto& [u, v] : {std::pair{0.0, 0.0},
                                       {half.x, half.z},
                                       {-half.x, half.z},
                                       {half.x, -half.z},
                                       {-half.x, -half.z}}) {
              road::RoadCoord rc;
              if (locator.project(q.position.x + c * u - sn * v, q.position.y + sn * u + c * v, rc))
                clear = false;
            }
            if (!clear) continue;
            const ecs::Entity e = s.world.create();
            const glm::quat rot = glm::angleAxis(static_cast<float>(q.heading), glm::vec3(0, 1, 0));
            scene::Transform tr{road::to_engine(q.position) - glm::dvec3(0.0, sink, 0.0), rot,
                                glm::vec3(1.0f)};
            const render::Renderable rend{id, glm::vec4(1.0f)};
            s.world.add<scene::Transform>(e, tr);
            s.world.add<render::Renderable>(e, rend);
            s.world.add<scene::Visibility>(e);
            s.world.add<spatial::WorldBounds>(
                e, spatial::WorldBounds{visibility::world_bounds_of(s.renderer, tr, rend)});
            ++s.props;
          }
        }
      }
    }
  }
  if (const spatial::SpatialStatus st = spatial::build_static_hierarchy(s.world, s.hierarchy); !st) {
    error = desc.road + ": " + st.message();
    return nullptr;
  }

  // Vehicles.
  render::UploadOptions up;
  up.cache_dir = options.lod_cache_dir;
  up.tinted_materials = {"paint"};
  // Two levels beyond the default three: on the highway most visible cars are 50–300 m away, where a
  // 1 px deviation is 8–50 cm, and the 10 % level (4 cm on the sedan's body) still cost 3.7k triangles
  // a car. At 4 % and 2 % the bodies deviate 3–12 cm and 6–18 cm (sedan, van, truck); each level is
  // still chosen only where its deviation projects to at most 1 px (assets::LodSelector).
  up.lod_options.ratios = {0.5f, 0.25f, 0.10f, 0.04f, 0.02f};
  const std::uint32_t sedan =
      render::upload_model(s.device, s.renderer, content::make_vehicle(content::sedan()), up, error);
  const std::uint32_t van =
      sedan ? render::upload_model(s.device, s.renderer, content::make_vehicle(content::van()), up, error)
            : 0;
  if (!sedan || !van) return nullptr;
  const std::uint32_t truck =
      desc.truck_fraction > 0.0
          ? render::upload_model(s.device, s.renderer, content::make_vehicle(content::truck()), up, error)
          : 0;
  if (desc.truck_fraction > 0.0 && !truck) return nullptr;

  // The ego car's lane.
  int spawn_road = desc.spawn_road.empty() ? -1 : s.net.road_index(desc.spawn_road);
  if (!desc.spawn_road.empty() && spawn_road < 0) {
    error = desc.road + ": the scene's spawn road '" + desc.spawn_road + "' is not in the network";
    return nullptr;
  }
  auto driving_lane_of = [&](int road_index, int preferred) -> int {
    const road::Road& r = s.net.roads[static_cast<std::size_t>(road_index)];
    if (r.sections.empty()) return 0;
    const road::Lane* l = r.sections[0].lane(preferred);
    if (l && l->type == road::LaneType::driving) return preferred;
    for (const road::Lane& x : r.sections[0].right) {
      if (x.type == road::LaneType::driving) return x.id;
    }
    for (const road::Lane& x : r.sections[0].left) {
      if (x.type == road::LaneType::driving) return x.id;
    }
    return 0;
  };
  if (spawn_road < 0) {
    for (std::size_t i = 0; i < s.net.roads.size() && spawn_road < 0; ++i) {
      if (s.net.roads[i].junction < 0 && driving_lane_of(static_cast<int>(i), desc.spawn_lane) != 0)
        spawn_road = static_cast<int>(i);
    }
  }
  const int spawn_lane = spawn_road >= 0 ? driving_lane_of(spawn_road, desc.spawn_lane) : 0;
  if (spawn_road < 0 || spawn_lane == 0) {
    error = desc.road + ": no road with a driving lane to start on";
    return nullptr;
  }
  const road::Road& sr = s.net.roads[static_cast<std::size_t>(spawn_road)];
  s.ego = road::LanePosition{spawn_road, 0, spawn_lane, std::clamp(desc.spawn_s_m, 0.0, sr.length)};
  s.ego_speed = (options.ego_speed_kmh >= 0.0 ? options.ego_speed_kmh : desc.spawn_speed_kmh) / 3.6;
  s.ego_set_speed = s.ego_speed;
  s.ghost = options.autopilot_ghost;
  s.spawn = s.ego;
  if (desc.laps.enabled) {
    const int lap_road = s.net.road_index(desc.laps.road);
    if (lap_road < 0) {
      error = desc.name + ": /laps/road: no road '" + desc.laps.road + "' in " + desc.road;
      return nullptr;
    }
    const double len = s.net.roads[static_cast<std::size_t>(lap_road)].length;
    if (std::max(desc.laps.start_s_m, desc.laps.finish_s_m) > len) {
      error = desc.name + ": /laps: start_s_m and finish_s_m must lie on road '" + desc.laps.road +
              "' (0 to " + std::to_string(len) + " m)";
      return nullptr;
    }
    s.laps = std::make_unique<LapTimer>(make_course(lap_road, desc.laps.lane, desc.laps.start_s_m,
                                                    desc.laps.finish_s_m, desc.laps.checkpoints));
  }

  // Traffic: IDM and MOBIL on the lane graph (systems/clearway/traffic), kept at the scene's density around the
  // player by spawning and despawning; each AI car is an entity with the sedan or van model.
  const std::uint32_t seed =
      options.traffic_seed >= 0 ? static_cast<std::uint32_t>(options.traffic_seed) : desc.traffic_seed;
  const double cars_per_km_per_lane =
      options.cars_per_km_per_lane >= 0.0 ? options.cars_per_km_per_lane : desc.cars_per_km_per_lane;
  if (wants("traffic") && cars_per_km_per_lane > 0) {
    traffic::TrafficConfig tc;
    tc.seed = seed;
    traffic::DensityOptions density;
    density.cars_per_km_per_lane = cars_per_km_per_lane;
    density.van_fraction = desc.van_fraction;
    density.truck_fraction = desc.truck_fraction;
    density.radius = desc.traffic_radius_m;
    density.seed = seed;
    s.traffic = traffic::TrafficSystem::create(s.net, *s.graph, tc, density, error);
    if (!s.traffic) {
      error = desc.name + ": traffic: " + error;
      return nullptr;
    }
    Impl* owner = &s;
    s.traffic->on_spawn(
        [owner, sedan, van, truck](ecs::World& w, ecs::Entity e, traffic::VehicleType type) {
          const glm::vec4 tint = content::kCarPaints[(owner->spawned++) % content::kCarPaints.size()];
          const std::uint32_t models[traffic::kVehicleTypes] = {sedan, van, truck};  // by VehicleType
          w.add<render::Renderable>(e, render::Renderable{models[static_cast<int>(type)], tint});
          w.add<scene::Visibility>(e);
          w.add<spatial::WorldBounds>(e);
          w.add<spatial::Dynamic>(e);
        });
    s.traffic->set_ego(s.front_bumper(s.ego), s.ego_speed);
  }

  // The player's car. The driver's eye sits inside its box, so every frame exercises the culler's
  // camera-inside-box case. In the driver's view it is drawn as a cockpit: the painted body without
  // wheels, lamps or glass (those are closed parts whose inner faces would face the eye; the body's
  // shell faces away from it and is culled as back faces, leaving the bonnet in view).
  {
    assets::Model full;
    content::VehicleDef def;
    std::shared_ptr<const physics::CarModel> car_model;
    if (!options.player_vehicle.empty()) {
      s.player = true;
      // A shipped name (assets/vehicles/NAME.json) or the path of a vehicle file of the user's own.
      const std::string path = content::vehicle_def_path(options.player_vehicle, assets_dir());
      if (!content::load_vehicle_def(path, def, error)) return nullptr;
      car_model = content::vehicle_model(def, error);
      if (!car_model) return nullptr;
      // The shipped vehicles are generated (their .glb files are build outputs, not in assets/); any other
      // file, whatever its name, draws the model it names.
      content::VehicleShape shape;
      std::error_code ec;
      if (def.model == "vehicles/" + def.name + ".glb" && content::default_vehicle_shape(def.name, shape) &&
          std::filesystem::equivalent(std::filesystem::path(path).parent_path(),
                                      std::filesystem::path(assets_dir()) / "vehicles", ec)) {
        full = content::make_vehicle(shape);
      } else {
        const std::filesystem::path mp = content::vehicle_model_path(def, path, assets_dir());
        if (!assets::load_gltf(mp.string(), assets::GltfOptions{}, full, error)) return nullptr;
        if (!content::check_vehicle_nodes(def, full, error)) return nullptr;
      }
    } else {
      full = content::make_vehicle(content::sedan());  // the autopilot drives a sedan
    }
    assets::Model cockpit = full;
    for (assets::ModelNode& n : cockpit.nodes) {
      bool wheel = n.name.rfind("wheel", 0) == 0;
      for (const content::WheelDef& w : def.wheels) wheel = wheel || n.name == w.node;
      if (wheel) n.mesh = -1;
    }
    const bool has_paint = std::any_of(cockpit.materials.begin(), cockpit.materials.end(),
                                       [](const assets::ModelMaterial& m) { return m.name == "paint"; });
    for (assets::ModelMesh& m : cockpit.meshes) {
      std::erase_if(m.primitives, [&](const assets::ModelPrimitive& p) {
        return has_paint &&
               (p.material < 0 || cockpit.materials[static_cast<std::size_t>(p.material)].name != "paint");
      });
    }
    // The cockpit is only drawn from the driver's eye (the camera rig), so only the faces towards it stay:
    // 1,919 of the sedan body's 16,420.
    assets::keep_faces_towards(cockpit, glm::vec3(0.0f, static_cast<float>(kDriverEyeM), 0.0f));
    render::UploadOptions cu = up;
    cu.lod = false;
    s.model_cockpit = render::upload_model(s.device, s.renderer, cockpit, cu, error);
    s.model_full = s.model_cockpit ? render::upload_model(s.device, s.renderer, full, up, error) : 0;
    if (!s.model_cockpit || !s.model_full) return nullptr;
    s.ego_car = s.world.create();
    s.world.add<scene::Transform>(s.ego_car);
    s.world.add<render::Renderable>(s.ego_car, render::Renderable{s.model_cockpit, content::kCarPaints[0]});
    s.world.add<scene::Visibility>(s.ego_car);
    s.world.add<spatial::WorldBounds>(s.ego_car);
    s.world.add<spatial::Dynamic>(s.ego_car);
    s.place(s.ego_car, s.ego);
    if (s.player) {
      // The surface the tyres touch: the road network and the same terrain the tiles were meshed from.
      s.locator = std::make_unique<road::RoadLocator>(s.net, 2.0, 3.0);
      if (desc.terrain) s.terrain_field = road::build_heightfield(s.net, so.terrain);
      s.physics_scene = std::make_shared<physics::PhysicsScene>();
      s.physics_scene->ground =
          std::make_shared<physics::RoadGround>(s.net, *s.locator, desc.terrain ? &s.terrain_field : nullptr);
      // The guardrails the tiles draw, as boxes the car cannot pass (physics/guardrails.hpp).
      s.physics_scene->barriers = physics::BarrierSet(physics::guardrail_barriers(s.net, so.surface));
      s.world.add<physics::RigidCar>(s.ego_car, physics::make_car(car_model));
      for (int i = 0; i < traffic::kVehicleTypes; ++i) {
        if (static_cast<traffic::VehicleType>(i) == traffic::VehicleType::truck &&
            !(desc.truck_fraction > 0.0))
          continue;
        content::VehicleDef ai;
        constexpr const char* kFiles[traffic::kVehicleTypes] = {"sedan.json", "van.json", "truck.json"};
        const std::string ai_path = (std::filesystem::path(assets_dir()) / "vehicles" / kFiles[i]).string();
        if (!content::load_vehicle_def(ai_path, ai, error)) return nullptr;
        s.ai_models[i] = content::vehicle_model(ai, error);
        if (!s.ai_models[i]) return nullptr;
      }
      s.world.add<physics::CarControls>(s.ego_car);
      s.reset_player(s.ego, false);
      physics::set_speed(s.world.get<physics::RigidCar>(s.ego_car), s.ego_speed);
    }
  }
  s.camera = s.world.create();
  s.world.add<scene::Transform>(s.camera);
  s.world.add<render::Camera>(
      s.camera, render::Camera{60.0f, 0.1f, static_cast<float>(std::max(2000.0, desc.fog_m * 1.2))});
  s.world.add<render::ActiveCamera>(s.camera);
  s.world.add<CameraRig>(s.camera, CameraRig{s.ego_car, CameraMode::driver, s.model_full, s.model_cockpit});
  update_camera_rigs(s.world, s.renderer);
  s.track_ego_motion();

  ecs::Schedule& sched = s.world.schedule();
  Impl* impl = &s;
  // The first system that cannot be registered fails the scene, naming it.
  ecs::Status registered;
  auto check = [&registered](ecs::Status st) { ecs::keep_first_failure(registered, std::move(st)); };
  // The step hooks frame every fixed step: step_begin runs first, step_end last (after traffic).
  check(sched.add("step_begin", ecs::Phase::simulation, [impl](ecs::World&, const ecs::FrameTime& t) {
    if (impl->hooks.before) impl->hooks.before(t.step);
  }));
  if (s.player) {
    // Order within the fixed step: controls, physics, then traffic learns the player's lane.
    check(sched.add("player_controls", ecs::Phase::simulation,
                    [impl](ecs::World&, const ecs::FrameTime&) { impl->player_controls(); }));
    check(physics::add_physics_system(s.world, s.physics_scene));
    check(sched.add("player_lane", ecs::Phase::simulation,
                    [impl](ecs::World&, const ecs::FrameTime& t) { impl->player_lane(t); }));
  } else {
    check(sched.add("ego_autopilot", ecs::Phase::simulation,
                    [impl](ecs::World&, const ecs::FrameTime& t) { impl->step(t); }));
  }
  if (s.traffic) {
    check(traffic::add_traffic_system(s.world, *s.traffic));
    s.traffic->step(s.world, 0.0);  // the first fill, so that the scene starts with its traffic
    if (s.player) {
      // Room for the player's car: at least the IDM equilibrium gap at its speed to the car ahead and
      // from the car behind, as traffic keeps for itself (idm.hpp), so the first throttle is no crash.
      const traffic::IdmParams& idm = s.traffic->sim().config().car.idm;
      const double gap = std::min(traffic::idm_equilibrium_gap(idm, idm.v0, std::min(s.ego_speed, 0.95 * idm.v0)),
                                  kMaxSpawnGapM);
      // Traffic places a car by its front bumper: the leader's must be the gap, its own length (a truck's
      // at most) and half the ego beyond the ego's centre; the follower's the gap and half the ego behind.
      const double half = 0.5 * s.traffic->sim().config().ego_length;
      s.traffic->clear_lane_around(s.world, s.ego, half + gap + kLongestVehicleM, half + gap);
    }
  }
  check(sched.add("step_end", ecs::Phase::simulation, [impl](ecs::World&, const ecs::FrameTime& t) {
    if (impl->hooks.after) impl->hooks.after(t.step);
  }));
  check(add_camera_rig_system(s.world, s.renderer));
  check(sched.add<render::ActiveCamera>("ego_motion", ecs::Phase::late_update, [impl](ecs::World&, const ecs::FrameTime&) {
    impl->track_ego_motion();
  }));
  gfx::GlContext* context = &gl;
  check(visibility::add_visibility_systems(s.world, s.culler, s.renderer, s.hierarchy, s.spatial_update,
                                           gl.width(), gl.height(), [context] { context->bind_target(); },
                                           s.cull_stats));
  check(render::add_render_system(s.world, s.renderer, gl.width(), gl.height(), /*clear=*/false));
  check(sched.add("overlays", ecs::Phase::render,
                  [impl](ecs::World&, const ecs::FrameTime&) { impl->draw_overlays(); }));
  if (!registered) {
    error = "scene '" + desc.name + "': " + registered.message();
    return nullptr;
  }
  return scene;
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
  return static_cast<std::uint32_t>(impl_->world.count<traffic::TrafficCar>());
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
  PlayerControls& mine = impl_->controls;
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
  if (impl_->traffic) h += impl_->traffic->sim().state_hash();
  return h;
}
traffic::TrafficSim* RoadScene::traffic_sim() {
  return impl_->traffic ? &impl_->traffic->sim() : nullptr;
}
bool RoadScene::set_traffic_density(double cars_per_km_per_lane) {
  if (!impl_->traffic) return false;
  impl_->traffic->set_density(cars_per_km_per_lane);
  return true;
}
double RoadScene::traffic_density() const {
  return impl_->traffic ? impl_->traffic->spawner().options().cars_per_km_per_lane : 0.0;
}
const LapTimer* RoadScene::laps() const {
  return impl_->laps.get();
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
  if (!s.lane_position_at(out.position, at)) return true;
  out.on_lane = true;
  out.road = at.road;
  out.lane = at.lane;
  out.section = at.section;
  out.s = at.s;
  // Driving lanes beside it: same sign of id (same direction), type driving.
  const road::Road& r = s.net.roads[static_cast<std::size_t>(at.road)];
  const road::LaneSection& sec = r.sections[static_cast<std::size_t>(at.section)];
  const int dir = at.lane < 0 ? -1 : 1;  // ids grow outwards: to the right for right lanes
  for (int id = at.lane + dir; sec.lane(id); id += dir) out.lanes_right += sec.lane(id)->type == road::LaneType::driving;
  for (int id = at.lane - dir; id != 0 && sec.lane(id); id -= dir) out.lanes_left += sec.lane(id)->type == road::LaneType::driving;
  // The nearest car ahead in the lane, as the autopilot finds its leader.
  if (s.traffic) s.leader_in_lane(at, out.leader_gap, out.leader_speed);
  return true;
}
bool RoadScene::lane_target(const DriverView& view, double lookahead_m, double lateral_m, glm::dvec3& out) const {
  const Impl& s = *impl_;
  if (!s.player || !view.on_lane) return false;
  const road::LanePosition at{view.road, view.section, view.lane, view.s};
  // The lane centre ahead, shifted sideways in the lane's own frame.
  const road::WalkResult w = road::walk(s.net, *s.graph, at, std::max(0.0, lookahead_m), 0);
  glm::dvec3 pos;
  glm::quat rot;
  if (!s.pose(w.position, 0.0, pos, rot, false)) return false;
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
  return impl_->reset_count;
}
std::uint32_t RoadScene::handovers() const {
  return impl_->handovers;
}
std::uint32_t RoadScene::cars_on_physics() const {
  return static_cast<std::uint32_t>(impl_->released.size());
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
  return impl_->distance;
}
double RoadScene::ego_speed_kmh() const {
  return impl_->ego_speed * 3.6;
}

visibility::FrameMetrics RoadScene::metrics() const {
  visibility::FrameMetrics m;
  visibility::add_cull_stats(impl_->cull_stats, m);
  m.rendered_triangles = impl_->renderer.last_stats().drawn_triangles;
  impl_->world.view<traffic::TrafficCar, scene::Visibility>().each(
      [&](const traffic::TrafficCar&, const scene::Visibility& v) { m.rendered_cars += v.visible ? 1 : 0; });
  return m;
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
