// Laps on a scene's course: a LapRun component on the ego car and the laps system, which feeds the lap
// timer the car's lane position after every fixed step and, at the finish, puts the car back at the
// start for the next lap (in player mode as a physics reset, on autopilot as a move).
#pragma once

#include <optional>

#include "clearway/game/lap_timer.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/road/lane_graph.hpp"

namespace cw::ecs {
class World;
struct FrameTime;
}  // namespace cw::ecs

namespace cw::game {

struct EgoRoad;
struct SceneDesc;

struct LapRun {
  LapTimer timer;
  road::LanePosition restart;  // where the next lap starts after the finish (the scene's spawn place)
};

// The scene's course (its "laps" block) on `net`, restarting at `start`; nullopt when the scene has none.
// A failure (bad_value) names the scene and the road or the positions that do not fit it.
Result<std::optional<LapRun>> make_lap_run(const SceneDesc& desc, const road::RoadNetwork& net,
                                           const road::LanePosition& start);

// The laps system (simulation, after the ego's drive): over every entity with EgoDrive and LapRun.
void time_laps(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t);

}  // namespace cw::game
