// The smoke demo (`clearway --smoke`): an endless three-lane strip with cars at constant speed and no road
// network, all ECS entities moved by ordered systems and drawn by the render system
// (systems/clearway/render). The smallest path window/headless context → World → schedule → frame → PNG,
// which the headless context test drives.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clearway/platform/status.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class GlContext;
}
namespace cw::visibility {
struct CullStats;
}

namespace cw::game {

struct DemoOptions {
  std::uint32_t cars = 24;  // boxes driving on the road
  std::uint64_t seed = 1;   // car placement and speeds
  double ego_speed = 25.0;  // m/s of the camera car
  visibility::Algorithm algorithm = visibility::Algorithm::chcpp;
  render::Shading shading = render::Shading::per_vertex;
  std::string lod_cache_dir;  // empty: the user's cache folder (render::default_lod_cache_dir)
};

// Owns the demo's World (entities and systems) and its GL resources. Needs a current GL context.
class DemoScene {
 public:
  // Fails (unavailable) when the GL programs cannot be built. `gl` must outlive the scene.
  static Result<std::unique_ptr<DemoScene>> create(gfx::GlContext& gl, const DemoOptions& options);
  ~DemoScene();

  // Runs one frame of the schedule (simulation at the fixed rate, then the render phase) into the
  // context's target.
  void frame(std::int64_t frame_ns);
  ecs::World& world() { return *world_; }
  const visibility::CullStats& cull_stats() const;

 private:
  DemoScene() = default;
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  std::unique_ptr<ecs::World> world_;
  gfx::GlContext* gl_ = nullptr;
};

}  // namespace cw::game
