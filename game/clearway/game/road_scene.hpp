// A driving scene on an OpenDRIVE road network: the shipped scenes (assets/scenes/*.json: highway, hills,
// town) or any .xodr file with default settings. RoadScene owns the World, the renderer and the culler.
// The state the systems share (the road network, traffic, the physics surface) is in the World's
// resources (scene_road.hpp); the rest is entities and systems, registered from the pipeline table
// (pipeline.hpp, scene_systems.hpp): static tiles and props (scene_build.hpp) in
// the scene hierarchy, AI cars driven by traffic, the ego car's drive (ego.hpp) on autopilot or at the
// player's wheel, hand-over of hit cars (handover.hpp), laps (laps.hpp), the camera rig
// (camera_rig.hpp), visibility, and the renderer shading what is visible.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "clearway/ecs/entity.hpp"
#include "clearway/game/camera_rig.hpp"
#include "clearway/game/culling_overlay.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/game/pipeline.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class GlContext;
}
namespace cw::render {
class Renderer;
}
namespace cw::traffic {
class TrafficSim;
}
namespace cw::visibility {
class Culler;
class GroundTruth;
struct CullStats;
struct CullParams;
struct FrameMetrics;
}  // namespace cw::visibility

namespace cw::game {

class LapTimer;

// Where the AI traffic comes from: Clearway's own IDM/MOBIL (systems/clearway/traffic), or a SUMO
// server over TraCI (systems/clearway/sumo). The rest of the scene treats their cars alike.
enum class TrafficSource { embedded, sumo };

struct RoadSceneOptions {
  visibility::Algorithm algorithm = visibility::Algorithm::chcpp;
  std::string lod_cache_dir;
  double ego_speed_kmh = -1.0;  // the autopilot's speed; < 0: the scene's spawn speed
  long long traffic_seed = -1;  // < 0: the scene's seed
  // Empty: the ego car drives on autopilot (kinematic, IDM towards ego_speed_kmh along its lane). Else the
  // player drives this vehicle (assets/vehicles/<name>.json) with full physics (systems/clearway/physics).
  std::string player_vehicle;
  // The autopilot holds ego_speed_kmh exactly and drives through other cars instead of following them:
  // for benchmarks and tests that need a drive of known speed and length (the thesis's camera paths).
  bool autopilot_ghost = false;
  double cars_per_km_per_lane = -1.0;  // traffic density; < 0: the scene's
  // Where traffic runs in the fixed step (pipeline.hpp): the design order, except for replays of
  // recordings made before it.
  PipelineOrder pipeline = PipelineOrder::design;
  TrafficSource traffic_source = TrafficSource::embedded;
  std::string sumo_config;   // SUMO: a .sumocfg; empty: the scene's ("sumo" in the scene file)
  std::string sumo_address;  // SUMO: "sumo://HOST:PORT" of a running server; empty: start one here
  int sumo_clients = 1;      // SUMO: drivers sharing the server (a local one waits for them all)
  int sumo_order = 1;        // SUMO: this driver's order, 1..sumo_clients
  std::string sumo_log;      // SUMO: where a local server's messages go (empty: the temporary folder)
  bool sumo_in_process = false;  // SUMO: in this process (libsumo) on sumo_config, not a server
};

// Called around every fixed simulation step with its 0-based index: `before` first of all (a replay sets
// the player's controls here), `after` last, once traffic has moved (a recorder hashes the state here).
struct StepHooks {
  std::function<void(std::uint64_t step)> before;
  std::function<void(std::uint64_t step)> after;
};

class RoadScene {
 public:
  // A failure names the scene, or the file or part of it that is wrong.
  static Result<std::unique_ptr<RoadScene>> create(gfx::GlContext& gl, const SceneDesc& desc,
                                                   const RoadSceneOptions& options);
  ~RoadScene();

  void frame(std::int64_t frame_ns);
  ecs::World& world();
  const visibility::CullStats& cull_stats() const;
  std::uint32_t cars() const;
  std::uint32_t tiles() const;
  std::uint32_t props() const;
  std::uint64_t drawn_triangles() const;

  // The culler's parameters (algorithm, thresholds, adaptive parts); changes apply from the next frame.
  visibility::CullParams& cull_params();
  // The scene's culler and renderer, for tools and tests that need more than the parameters (the
  // metrics' fault injection, the renderer's lighting).
  visibility::Culler& culler();
  render::Renderer& renderer();
  // Forgets the culler's temporal coherence (every node starts as visible again).
  void reset_coherence();
  // Tells the budget controller how long the previous frame took (ms).
  void report_frame_ms(double ms);
  // The latest frame's counts and culler timings, from the stats system (frame_ms and gpu_ms are the
  // caller's to fill).
  visibility::FrameMetrics metrics() const;
  // The scene's systems in order, after a header, one line each: stage (pipeline.hpp), phase, name, what
  // happened on the latest frame (ran, skipped), and mean and max time over the last 120 runs.
  std::string describe_schedule() const;
  PipelineOrder pipeline_order() const;
  // Renders the `none` frame of the latest frame's state off the clock and fills the error fields of `m`
  // (DESIGN.md §5). Call after frame() and before presenting; rebinds the default target afterwards.
  // With `colour` off only the object ids are compared (pixel_error stays 0), at about half the cost.
  Status measure_truth(visibility::FrameMetrics& m, bool colour = true);
  // The ground truth of the latest measure_truth(), or null before the first.
  const visibility::GroundTruth* ground_truth() const;
  double ego_speed_kmh() const;
  double distance_m() const;  // driven by the ego car since the start

  // Level of detail for vehicles (on by default).
  void set_lod(bool on);
  // Where lighting is evaluated (render::Shading; per vertex by default).
  void set_shading(render::Shading s);
  // A hash of the simulation's state: every entity's pose (scene::Transform) but the camera's, which
  // follows frames rather than steps; each physics car's velocities, wheel spins and slips, gear and
  // engine speed; each AI car's lane, position, speed and lane change. Equal drives give equal hashes
  // after equal steps, however their frames were sliced (record and replay compare it).
  std::uint64_t state_hash() const;
  // The traffic simulation, or null when the scene has none (or its traffic comes from SUMO).
  traffic::TrafficSim* traffic_sim();
  TrafficSource traffic_source() const;
  // What runs the traffic, in a line ("SUMO at 127.0.0.1:40123 (started here on …)"); empty without.
  std::string traffic_description() const;
  // What went wrong with the traffic source while driving (a SUMO server that died), empty if nothing.
  std::string traffic_failure() const;
  void set_step_hooks(StepHooks hooks);
  // The traffic density from the next step (cars/km/lane). False when the scene has no traffic system
  // (it started with none): a restart with the density is needed then.
  bool set_traffic_density(double cars_per_km_per_lane);
  double traffic_density() const;  // cars/km/lane in effect (0 without traffic)
  const std::string& scene_name() const;
  // The scene's lap timer, or null when the scene has no course.
  const LapTimer* laps() const;
  double sim_time_s() const;    // steps() / 120
  std::uint64_t steps() const;  // fixed steps run so far

  // Player mode (options.player_vehicle): the controls for the next steps.
  void set_player_controls(const PlayerControls& c);
  bool player_mode() const;
  int player_gear() const;  // −1 reverse, 0 neutral, 1.. forward
  double player_rpm() const;
  double steering_torque_nm() const;  // front tyres' aligning torque, for force feedback
  std::uint32_t resets() const;       // collisions and reset requests so far (each puts the car back in lane)
  std::uint32_t handovers() const;    // AI cars switched to full physics by a contact with the player
  std::uint32_t cars_on_physics() const;  // of those, the ones not yet handed back to the AI
  // The player's car entity (null outside player mode).
  ecs::Entity player_car() const;
  // What a driver at the wheel reads off the road (player mode), for scripted drivers and tests.
  struct DriverView {
    glm::dvec3 position{0.0};                                // the car's origin (world, m)
    glm::dvec3 forward{0.0, 0.0, 1.0}, left{1.0, 0.0, 0.0};  // its heading and left, unit
    double speed = 0.0;  // m/s along its heading (negative when reversing)
    double rpm = 0.0;
    int gear = 0;
    bool on_lane = false;       // the car is on a driving lane; the rest is meaningful only then
    int road = -1, lane = 0;    // which (RoadNetwork road index, OpenDRIVE lane id)
    int section = 0;            // lane section index on the road
    double s = 0.0;             // m along the road
    double leader_gap = 1e9;    // m, bumper to bumper, to the nearest car ahead in the lane (1e9: none)
    double leader_speed = 0.0;  // m/s
    int lanes_left = 0, lanes_right = 0;  // driving lanes beside it in its direction of travel
  };
  bool driver_view(DriverView& out) const;
  // The driver's aim point (world, m): the lane centre `lookahead_m` ahead of the place `view` found
  // (driver_view's lane position, so the car is not projected again), `lateral_m` to the lane's left.
  // False off the driving lanes (or outside player mode).
  bool lane_target(const DriverView& view, double lookahead_m, double lateral_m, glm::dvec3& out) const;
  // Player mode: the height (y, m) of the surface the tyres drive on under `p` (the first surface below
  // a point 100 m above it); false when there is none (or outside player mode).
  bool surface_below(const glm::dvec3& p, double& surface_y) const;
  void set_camera(CameraMode m);
  // The HUD's "wireframe boxes": the hierarchy's traversal front drawn over the driver's view.
  void set_wireframe_boxes(bool on);
  // The culling view's last picture: segments drawn by kind (for tests).
  OverlayCounts overlay_counts() const;
  CameraMode camera() const;
  // The free camera's pose (used when camera() == free): world position and yaw/pitch in rad.
  void set_free_camera(const glm::dvec3& position, double yaw, double pitch);

 private:
  RoadScene() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::game
