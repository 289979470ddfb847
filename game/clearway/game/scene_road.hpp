// The state a road scene's systems share, kept as World resources (ecs::World::resource<T>()) rather than
// in the scene object: each system takes what it reads when it runs.
//
//   SceneRoad     the road network, lane graph and, in player mode, the surface the tyres touch
//   SceneTraffic  the traffic back end (traffic_source.hpp)
//   Handover      AI cars handed to physics by a contact with the player (handover.hpp), player mode
//   StepHooks     the caller's hooks around each fixed step (road_scene.hpp)
//   CullingOverlay the culling view and the wireframe boxes (culling_overlay.hpp)
//   FrameCounts   the latest frame's counts, from the stats system
#pragma once

#include <memory>

#include "clearway/game/ego.hpp"
#include "clearway/physics/physics_system.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/network.hpp"
#include "clearway/road/terrain.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {

struct SceneRoad {
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  std::unique_ptr<road::RoadLocator> locator;      // player mode
  road::Heightfield terrain;                       // player mode, in a scene with terrain
  std::shared_ptr<physics::PhysicsScene> physics;  // player mode: the ground and the guardrails
  EgoRoad ego;  // what the ego systems read: pointers into the above and to the traffic
};

struct FrameCounts {
  visibility::FrameMetrics metrics;
};

}  // namespace cw::game
