#include "clearway/game/laps.hpp"

#include <algorithm>
#include <string>

#include "clearway/ecs/world.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/road/network.hpp"

namespace cw::game {

Result<std::optional<LapRun>> make_lap_run(const SceneDesc& desc, const road::RoadNetwork& net,
                                           const road::LanePosition& start) {
  if (!desc.laps.enabled) return std::optional<LapRun>{};
  const int lap_road = net.road_index(desc.laps.road);
  if (lap_road < 0)
    return Status(Errc::bad_value,
                  desc.name + ": /laps/road: no road '" + desc.laps.road + "' in " + desc.road);
  const double len = net.roads[static_cast<std::size_t>(lap_road)].length;
  if (std::max(desc.laps.start_s_m, desc.laps.finish_s_m) > len) {
    return Status(Errc::bad_value, desc.name + ": /laps: start_s_m and finish_s_m must lie on road '" +
                                       desc.laps.road + "' (0 to " + std::to_string(len) + " m)");
  }
  return std::optional<LapRun>(LapRun{LapTimer(make_course(lap_road, desc.laps.lane, desc.laps.start_s_m,
                                                           desc.laps.finish_s_m, desc.laps.checkpoints)),
                                      start});
}

void time_laps(ecs::World& world, const EgoRoad& road, const ecs::FrameTime& t) {
  world.view<EgoDrive, LapRun>().each([&](ecs::Entity e, EgoDrive& d, LapRun& run) {
    // The time at the end of this step: the steps completed before it, plus this one.
    const LapTimer::Event ev =
        run.timer.update(d.lane.road, d.lane.s, static_cast<double>(t.step + 1) * t.dt);
    if (ev != LapTimer::Event::finished) return;
    if (world.has<physics::RigidCar>(e)) {
      reset_to_lane(world, e, road, run.restart);
    } else {
      place_on_lane(world, e, *road.net, run.restart);
    }
    d.lane = run.restart;
    run.timer.forget_position();
  });
}

}  // namespace cw::game
