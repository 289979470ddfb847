// The scene's AI traffic, from the source the options name (RoadSceneOptions::traffic_source): Clearway's
// IDM/MOBIL on the scene's lane graph, kept at the scene's density around the player, or a SUMO server's
// cars around the ego (systems/clearway/sumo). Either comes back as a traffic::TrafficBackend; the
// embedded one also by its type, for what only it does.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "clearway/game/road_scene.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/traffic/backend.hpp"

namespace cw::road {
struct RoadNetwork;
class LaneGraph;
}  // namespace cw::road
namespace cw::scene {
struct Transform;
}
namespace cw::traffic {
class TrafficSystem;
}

namespace cw::game {

// A World resource of the scene (scene_road.hpp).
struct SceneTraffic {
  TrafficSource source = TrafficSource::embedded;
  std::unique_ptr<traffic::TrafficBackend> backend;  // null: the scene has no traffic
  traffic::TrafficSystem* embedded = nullptr;        // the same back end when it is the embedded one
  // SUMO: the nearest car ahead of a pose, for the autopilot (EgoRoad::leader_ahead); empty otherwise.
  std::function<bool(const scene::Transform& ego, double& gap, double& speed)> leader_ahead;
};

// A failure names the scene and what is wrong (a SUMO server that cannot start or be reached, a scene
// without a SUMO configuration, a build without SUMO). The embedded traffic keeps its cars' entities and
// state in `world`.
Status make_traffic(const SceneDesc& desc, const RoadSceneOptions& options, const road::RoadNetwork& net,
                    const road::LaneGraph& graph, ecs::World& world, SceneTraffic& out);

}  // namespace cw::game
