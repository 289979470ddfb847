// A driving scene on an OpenDRIVE road network: the shipped scenes (assets/scenes/*.json: highway, hills,
// town) or any .xodr file with default settings. Road, shoulder, junction, guardrail and terrain tiles
// become static entities in the scene hierarchy; traffic cars follow the lane graph at constant speed;
// the ego car drives its lane on autopilot with the driver's camera; the visibility system culls and the
// renderer shades what is visible.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "visibility/algorithm.hpp"

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class GlContext;
}
namespace cw::visibility {
struct CullStats;
struct CullParams;
struct FrameMetrics;
}  // namespace cw::visibility

namespace cw::game {

// What a scene file says (assets/scenes/<name>.json). Units: m, km/h, hours.
struct SceneDesc {
  std::string name;
  std::string description;
  std::string road;  // .xodr, relative to the assets folder or absolute
  bool terrain = true;
  std::uint32_t terrain_seed = 1;
  double terrain_amplitude_m = 12.0;
  double terrain_wavelength_m = 300.0;
  double cars_per_km_per_lane = 20.0;
  double van_fraction = 0.3;
  double traffic_radius_m = 2000.0;
  std::uint32_t traffic_seed = 1;
  std::string spawn_road;  // road id; empty: the first road with a driving lane
  double spawn_s_m = 0.0;
  int spawn_lane = -1;
  double spawn_speed_kmh = 80.0;
  double time_of_day_h = 12.0;
  double fog_m = 1200.0;
  std::vector<std::string> systems;
  // Rows of props beside every road outside junctions: a building, tree or noise_barrier every
  // `spacing_m` along s, `setback_m` beyond the outermost lane edge on both sides. Props that would
  // stand within 3 m of any road's lanes are left out.
  struct PropRow {
    std::string kind;
    double spacing_m = 30.0;
    double setback_m = 12.0;
  };
  std::vector<PropRow> props;
};

// Reads and validates a scene file. Errors name the file, the JSON path and what was expected.
bool load_scene_desc(const std::string& path, SceneDesc& out, std::string& error);

// The folder holding scenes/, roads/ and vehicles/: $CLEARWAY_ASSETS, else the source tree's assets/.
std::string assets_dir();

// Resolves --scene NAME (a shipped scene) or a path to a .json file, or builds a default description
// for a bare .xodr file.
bool resolve_scene(const std::string& scene_or_file, SceneDesc& out, std::string& error);

struct RoadSceneOptions {
  visibility::Algorithm algorithm = visibility::Algorithm::chc;
  std::string lod_cache_dir;
  double ego_speed_kmh = -1.0;  // the autopilot's speed; < 0: the scene's spawn speed
  long long traffic_seed = -1;  // < 0: the scene's seed
};

class RoadScene {
 public:
  static std::unique_ptr<RoadScene> create(gfx::GlContext& gl, const SceneDesc& desc,
                                           const RoadSceneOptions& options, std::string& error);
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
  // Forgets the culler's temporal coherence (every node starts as visible again).
  void reset_coherence();
  // Tells the budget controller how long the previous frame took (ms).
  void report_frame_ms(double ms);
  // The latest frame's counts and culler timings (frame_ms and gpu_ms are the caller's to fill).
  visibility::FrameMetrics metrics() const;
  // Renders the `none` frame of the latest frame's state off the clock and fills the error fields of `m`
  // (DESIGN.md §5). Call after frame() and before presenting; rebinds the default target afterwards.
  // With `colour` off only the object ids are compared (pixel_error stays 0), at about half the cost.
  bool measure_truth(visibility::FrameMetrics& m, std::string& error, bool colour = true);
  double ego_speed_kmh() const;

 private:
  RoadScene() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::game
