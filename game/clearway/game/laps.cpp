#include "clearway/game/laps.hpp"

#include "clearway/ecs/world.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/physics/components.hpp"

namespace cw::game {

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
