// How the traffic simulation reaches its cars' state in the World's pools (car_state.hpp): slot → row,
// the ghosts of slots without an entity, and `u[c]`-style column access over both. Internal to the
// traffic system (sim_state.hpp).
#pragma once

#include <cstdint>
#include <tuple>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/traffic/car_state.hpp"

namespace cw::traffic {

// A slot (a CarId's index) maps to its entity's row in the group. A slot without an entity, a despawned
// car's or a spawn still being checked, keeps its values in `ghost`: spawns between two steps still meet
// a despawned car in the lane lists (the step tidies them) and read its last values there, as they did
// when the state was the simulation's own arrays; so every spawn decision, and with it every frame and
// recording, stays the same to the bit.
struct CarRow {
  LanePlace place;
  LaneOffset offset;
  LaneSpeed speed;
  LaneChange change;
  Driver driver;
  Route route;
};
// The C of a ghost.
template <class C>
C& part_of(CarRow& r) {
  return std::get<C&>(std::tie(r.place, r.offset, r.speed, r.change, r.driver, r.route));
}

constexpr std::uint32_t kGhostRow = 0x80000000u;

struct Rows {
  ecs::World* world = nullptr;
  // The group's arrays, re-read after every change of the pools' structure (refresh()).
  LanePlace* place = nullptr;
  LaneOffset* offset = nullptr;
  LaneSpeed* speed = nullptr;
  LaneChange* change = nullptr;
  Driver* driver = nullptr;
  Route* routes = nullptr;
  std::uint32_t count = 0;         // rows in the group
  std::vector<std::uint32_t> row;  // per slot: its entity's row, or kGhostRow
  std::vector<CarRow> ghost;       // per slot: the values of a slot without an entity

  // Slot c's entity, null for a ghost: the pool's own record of its rows' entities.
  ecs::Entity entity(std::uint32_t c) const {
    return (row[c] & kGhostRow) ? ecs::Entity{} : world->entities<Driver>()[row[c]];
  }

  // The array of C.
  template <class C>
  C* base() const {
    return std::get<C* const&>(std::tie(place, offset, speed, change, driver, routes));
  }

  void refresh() {
    place = world->components<LanePlace>().data();
    offset = world->components<LaneOffset>().data();
    speed = world->components<LaneSpeed>().data();
    change = world->components<LaneChange>().data();
    driver = world->components<Driver>().data();
    routes = world->components<Route>().data();
    count = static_cast<std::uint32_t>(world->components<Driver>().size());
  }
};

// One field of every slot, read and written as `u[c]`: through the slot's row, or (Checked) its ghost.
// Within a step only live cars are read, and each has its entity, so the step reads rows unchecked;
// spawn() and the queries between steps check for a ghost.
template <class C, auto Field, bool Checked>
struct Column {
  Rows* rows;
  auto& operator[](std::uint32_t c) const {
    const std::uint32_t r = rows->row[c];
    if constexpr (Checked) {
      if (r & kGhostRow) [[unlikely]]
        return part_of<C>(rows->ghost[c]).*Field;
    }
    return (rows->template base<C>()[r]).*Field;
  }
};

// One car's components, resolved once for a pass that reads several of its fields.
struct CarRef {
  LanePlace& place;
  LaneOffset& offset;
  LaneSpeed& speed;
  LaneChange& change;
  Driver& driver;
  Route& route;
};

// The lane lists hold entries: a car's row, or, for a slot whose entity went since the lists were last
// tidied, kGhostEntry | slot. A row entry is renamed when its row moves (TrafficSim::Impl::remove_entity),
// so it always names its car's current row; a ghost entry reads its slot as a slot always read: the
// ghost's values, or those of the car the slot was given to since.
constexpr std::uint32_t kGhostEntry = 0x80000000u;

template <bool Checked>
struct Columns {
  // The car an entry names. Unchecked (within a step) every entry is a row.
  CarRef at(std::uint32_t e) const {
    Rows& r = *u.rows;
    if constexpr (Checked) {
      if (e & kGhostEntry) [[unlikely]]
        return car(e & ~kGhostEntry);
    }
    return {r.place[e], r.offset[e], r.speed[e], r.change[e], r.driver[e], r.routes[e]};
  }
  std::uint32_t slot_of(std::uint32_t e) const {
    if constexpr (Checked) {
      if (e & kGhostEntry) [[unlikely]]
        return e & ~kGhostEntry;
    }
    return u.rows->routes[e].slot;
  }

  CarRef car(std::uint32_t c) const {
    Rows& r = *u.rows;
    const std::uint32_t k = r.row[c];
    if constexpr (Checked) {
      if (k & kGhostRow) [[unlikely]] {
        CarRow& g = r.ghost[c];
        return {g.place, g.offset, g.speed, g.change, g.driver, g.route};
      }
    }
    return {r.place[k], r.offset[k], r.speed[k], r.change[k], r.driver[k], r.routes[k]};
  }

  explicit Columns(Rows* r)
      : u{r},
        lane{r},
        from{r},
        prev_lane{r},
        v{r},
        acc{r},
        v0{r},
        lat{r},
        lat0{r},
        lc_t{r},
        cooldown{r},
        len{r},
        factor{r},
        route{r},
        type{r},
        flags{r} {}
  Column<LaneOffset, &LaneOffset::u, Checked> u;
  Column<LanePlace, &LanePlace::lane, Checked> lane;
  Column<LanePlace, &LanePlace::from, Checked> from;
  Column<LanePlace, &LanePlace::prev_lane, Checked> prev_lane;
  Column<LaneSpeed, &LaneSpeed::v, Checked> v;
  Column<LaneSpeed, &LaneSpeed::acc, Checked> acc;
  Column<LaneSpeed, &LaneSpeed::v0, Checked> v0;
  Column<LaneChange, &LaneChange::lat, Checked> lat;
  Column<LaneChange, &LaneChange::lat0, Checked> lat0;
  Column<LaneChange, &LaneChange::t, Checked> lc_t;
  Column<LaneChange, &LaneChange::cooldown, Checked> cooldown;
  Column<Driver, &Driver::length, Checked> len;
  Column<Route, &Route::factor, Checked> factor;
  Column<Route, &Route::seed, Checked> route;
  Column<Driver, &Driver::type, Checked> type;
  Column<Driver, &Driver::flags, Checked> flags;
};
using Checked = Columns<true>;
using Direct = Columns<false>;

}  // namespace cw::traffic
