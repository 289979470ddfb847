// What each entry of the pipeline table (pipeline.hpp) registers in a road scene's schedule. The systems
// run over the World's components and take the state they share from its resources (scene_road.hpp); only
// the rendering parts, which the scene owns beside its World, are held here.
#pragma once

#include "clearway/ecs/entity.hpp"
#include "clearway/game/pipeline.hpp"
#include "clearway/platform/status.hpp"

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class Device;
class GlContext;
}  // namespace cw::gfx
namespace cw::render {
class Renderer;
}
namespace cw::spatial {
class SceneHierarchy;
class SpatialUpdate;
}  // namespace cw::spatial
namespace cw::visibility {
class Culler;
struct CullStats;
}  // namespace cw::visibility

namespace cw::game {

// The parts of a road scene its systems draw with, the culling overlay's too. They outlive the World's
// schedule.
struct SceneParts {
  ecs::World& world;
  gfx::GlContext& gl;
  gfx::Device& device;
  render::Renderer& renderer;
  visibility::Culler& culler;
  spatial::SceneHierarchy& hierarchy;
  spatial::SpatialUpdate& spatial_update;
  visibility::CullStats& cull_stats;
  double fog_m;                 // the scene's fog distance, for the culling view
  ecs::Entity camera, ego_car;  // the driver's camera and the car it rides in
};

// Registers every system of `pipeline_for(mode, order, with_traffic)`, in order. The first that cannot be
// registered fails the rest, and the Status names it.
Status add_scene_systems(const SceneParts& parts, DriveMode mode, PipelineOrder order, bool with_traffic);

}  // namespace cw::game
