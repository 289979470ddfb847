// Building a road scene's entities from its description (scene_desc.hpp): the static tiles (road,
// shoulder, junction, guardrail, terrain) and props beside the roads, the traffic cars' models, the
// place the ego car starts, and the ego car's two models (the whole car, and the cockpit seen from the
// driver's seat). Each function reports a failure in `error`, naming the file or the scene field.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "clearway/ecs/entity.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/scene_tiles.hpp"
#include "clearway/traffic/vehicle.hpp"

namespace cw::ecs {
class World;
}
namespace cw::gfx {
class Device;
}
namespace cw::physics {
struct CarModel;
}
namespace cw::render {
class Renderer;
struct UploadOptions;
}  // namespace cw::render

namespace cw::game {

struct SceneDesc;

// The tile and prop options of a scene (its terrain, and the defaults for the rest).
road::SceneOptions tile_options(const SceneDesc& desc);

// Static tiles and props, as entities with Transform, Renderable, Visibility and WorldBounds (no Dynamic:
// the static part of the hierarchy is built from them). `tiles` and `props` are set to the counts made.
Status build_static_scene(ecs::World& world, gfx::Device& device, render::Renderer& renderer,
                          const road::RoadNetwork& net, const SceneDesc& desc, std::uint32_t& tiles,
                          std::uint32_t& props);

// The upload options of every vehicle model; `lod_cache_dir` keeps simplified levels between runs.
render::UploadOptions vehicle_upload_options(const std::string& lod_cache_dir);

// The renderer's model of each traffic::VehicleType (car, van, truck); the truck only when the scene has
// trucks (else 0).
struct TrafficModels {
  std::uint32_t ids[3] = {0, 0, 0};
};
// The truck only where the scene has trucks, or `trucks` asks for it (a source that brings its own, SUMO).
Status upload_traffic_models(gfx::Device& device, render::Renderer& renderer, const SceneDesc& desc,
                             const render::UploadOptions& up, TrafficModels& out, bool trucks = false);
// What every AI car entity gets, whatever its source: its type's model, the next paint of the palette
// (`painted` counts the cars painted so far), and what the spatial hierarchy and the culler need.
void dress_ai_car(ecs::World& world, ecs::Entity e, traffic::VehicleType type, const TrafficModels& models,
                  const render::Renderer& renderer, std::uint32_t& painted);

// Where the ego car starts: the scene's spawn road and lane, or else the first road with a driving lane.
Status spawn_position(const road::RoadNetwork& net, const SceneDesc& desc, road::LanePosition& out);

// The ego car's models: a shipped vehicle name or a vehicle file of the user's own (`vehicle`, with its
// physics model in `physics_model`), or the autopilot's sedan when `vehicle` is empty (physics_model
// stays null).
struct EgoModels {
  std::uint32_t full = 0;     // the car seen from outside
  std::uint32_t cockpit = 0;  // from the driver's seat: the painted body's faces towards the eye only
  std::shared_ptr<const physics::CarModel> physics_model;
};
Status upload_ego_models(gfx::Device& device, render::Renderer& renderer, const std::string& vehicle,
                         const render::UploadOptions& up, EgoModels& out);

// The physics model of each traffic::VehicleType, from assets/vehicles (the truck only with trucks).
Status load_traffic_physics(const SceneDesc& desc, std::shared_ptr<const physics::CarModel> (&out)[3]);

}  // namespace cw::game
