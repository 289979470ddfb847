// The traffic cars' entities: a slot given its entity and state components when its car is accepted,
// and the entity destroyed, the state kept as the slot's ghost and the lane lists renamed, when it goes
// (car_rows.hpp).
#include "clearway/platform/assert.hpp"
#include "clearway/traffic/sim_state.hpp"

namespace cw::traffic {

bool TrafficSim::Impl::add_entity(std::uint32_t c, ecs::Entity e) {
  ecs::World& w = *rows.world;
  if (!w.alive(e) || w.has<Driver>(e)) e = w.create();
  if (e.is_null()) return false;
  const CarRow& g = rows.ghost[c];
  // The group places an entity that has all six at the end of its rows.
  [[maybe_unused]] const bool added = w.add<LanePlace>(e, g.place) && w.add<LaneOffset>(e, g.offset) &&
                                      w.add<LaneSpeed>(e, g.speed) && w.add<LaneChange>(e, g.change) &&
                                      w.add<Driver>(e, g.driver) && w.add<Route>(e, g.route);
  CW_ASSERT(added, "traffic: the car state is added to a live entity that has none");
  rows.refresh();
  rows.row[c] = rows.count - 1;
  CW_ASSERT(rows.routes[rows.row[c]].slot == c, "traffic: a new car's state is the group's last row");
  return true;
}

void TrafficSim::Impl::remove_entity(std::uint32_t c) {
  const std::uint32_t r = rows.row[c];
  if (r & kGhostRow) return;
  // The World moves the group's last row into r. In the lists, c's entries become ghost entries and the
  // moved car's are renamed: in every dirty list, where stale entries of either may stand (c's own lanes
  // were marked when its slot was freed), and in the moved car's lanes.
  const std::uint32_t last = rows.count - 1;
  const std::uint32_t moved = last != r ? rows.routes[last].slot : kNone;
  auto rename = [&](int n) {
    for (std::uint32_t& e : lists[static_cast<std::size_t>(n)]) {
      if (e == r)
        e = kGhostEntry | c;
      else if (e == last && moved != kNone)
        e = r;
    }
  };
  for (const int n : dirty_lanes) rename(n);
  if (moved != kNone)
    for (const int n : {rows.place[last].lane, rows.place[last].from})
      if (n >= 0 && !dirty[static_cast<std::size_t>(n)]) rename(n);
  const ecs::Entity e = rows.entity(c);
  rows.ghost[c] =
      CarRow{rows.place[r], rows.offset[r], rows.speed[r], rows.change[r], rows.driver[r], rows.routes[r]};
  rows.row[c] = kGhostRow;
  // Despawned cars only: the ego's slot is never freed.
  if (on_destroy) on_destroy(e);
  [[maybe_unused]] const bool destroyed = static_cast<bool>(rows.world->destroy(e));
  CW_ASSERT(destroyed, "traffic: a car's entity is destroyed with the car");
  rows.refresh();
  if (moved != kNone) {
    rows.row[moved] = r;
    CW_ASSERT(rows.routes[r].slot == moved, "traffic: the group's last row moved into the freed one");
  }
}

}  // namespace cw::traffic
