// The traffic simulation's state (the cars' components in the World, car_rows.hpp; the lane lists and
// slot bookkeeping here; simulation.hpp describes the layout), and what its parts share: simulation.cpp
// (creation, spawning, queries, the ego and released cars), car_rows.cpp (the cars' entities) and
// simulation_step.cpp (one step: IDM accelerations, MOBIL lane changes, integration). Internal to the
// traffic system: include simulation.hpp instead.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/road/query.hpp"
#include "clearway/traffic/car_rows.hpp"
#include "clearway/traffic/idm.hpp"
#include "clearway/traffic/mobil.hpp"
#include "clearway/traffic/search.hpp"
#include "clearway/traffic/simulation.hpp"

namespace cw::traffic::sim_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint8_t kAlive = 1, kExternal = 2, kEgo = 4;
// A car that has just finished a lane change waits this long (s) before MOBIL may move it again.
constexpr double kLaneChangeCooldown = 2.0;
// Least bumper gap (m) to any car in its lane for a released car to be taken back (spawn()'s default).
constexpr double kReclaimGap = 0.5;
// The least bumper gap (m) MOBIL accepts on either side of a lane change, whatever IDM says.
constexpr double kMinChangeGap = 1.0;

inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Quintic smoothstep and its derivative: the lateral profile of a lane change.
inline double smooth5(double x) {
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}
inline double smooth5_rate(double x) {
  return 30.0 * x * x * (1.0 - x) * (1.0 - x);
}

struct LaneInfo {
  int road = -1, section = -1, lane = 0;
  double s0 = 0, s1 = 0, length = 0;
  int dir = 1;  // +1: u grows with s (right lanes); −1: left lanes
  bool driving = false;
  int left = -1, right = -1;    // driving neighbours in the same direction, on the driver's left/right
  std::vector<int> next, prev;  // driving successors / predecessors
  // The centre's t when the lane's edges are the same at every s (road::lane_edges_constant): centre_t()
  // then returns it, the value the profiles would give, without evaluating them.
  bool fixed_centre = false;
  double centre = 0;
};

struct Leader {
  double gap = kInf;  // m, bumper to bumper
  double speed = 0;   // m/s
};

// What a leader or follower search read of a lane list: the span of u of the entries it looked at, or
// that it went past the list's end into other lanes' lists.
struct ListRead {
  double lo = kInf, hi = -kInf;
  bool far = false;
  void saw(double u) {
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
};

struct Follower {
  std::uint32_t car = kNone;
  double gap = kInf;
};

}  // namespace cw::traffic::sim_detail

namespace cw::traffic {

using namespace sim_detail;  // NOLINT(google-build-using-namespace): this header's two includers only

struct TrafficSim::Impl : Checked {
  const road::RoadNetwork* net = nullptr;
  const road::LaneGraph* graph = nullptr;
  TrafficConfig config;
  VehicleParams params[kVehicleTypes];
  double idm_root[kVehicleTypes] = {};  // 2·√(a·b) of each type's IDM parameters (set with params)
  std::vector<LaneInfo> lanes;
  std::vector<double> road_limit;  // m/s per road

  std::unique_ptr<ecs::World> own_world;  // when created without a World
  Rows rows;
  Direct direct{&rows};  // the step's access (the Impl itself is the checked one)
  Impl() : Checked(&rows) {}
  // Slot bookkeeping: generation, free slots (reused last in, first out). A slot's flags (kAlive,
  // kExternal, kEgo) are its Driver's, or its ghost's.
  std::vector<std::uint32_t> gen;
  std::vector<std::uint32_t> free_slots;
  std::uint32_t ego = kNone;
  ecs::Entity ego_entity;  // the entity given for the ego (TrafficSim::set_ego_entity), else null
  std::function<void(ecs::Entity)> on_destroy;

  std::uint32_t slots() const { return static_cast<std::uint32_t>(rows.row.size()); }

  std::vector<std::vector<std::uint32_t>> lists;  // per lane node, sorted by u
  std::vector<std::uint8_t> dirty;
  std::vector<int> dirty_lanes;
  std::vector<std::uint64_t> seen;     // per row: the epoch of the last list that kept its car
  std::vector<std::uint32_t> passing;  // integrate(): the slots passing into their next lane
  // A pass split over the workers (simulation_step.cpp) leaves what is done after it, in chunk order
  // and so in the order one thread would have produced it, at each chunk's own items' places in these
  // buffers, with its counts here.
  struct ChunkCounts {
    std::size_t seconds = 0, ended = 0, passing = 0;
  };
  std::vector<ChunkCounts> split_counts;
  std::vector<std::pair<std::uint32_t, double>> second_buf;  // accelerations(): (row, a) in a `from` list
  std::vector<int> ended_buf;                                // integrate(): lanes left by finished changes
  std::vector<std::uint32_t> passing_buf;                    // integrate(): slots past their lane's end
  std::vector<std::uint32_t> lane_index;  // per row: its index in its lane's list in accelerations()
  // Per row and side (left, right): the entry next to where its last MOBIL decision looked in that
  // neighbour's list, where the next decision starts looking (written only for the deciding car's own
  // row, so decisions on several threads never write the same element).
  mutable std::vector<std::uint32_t> side_hint[2];
  std::vector<std::size_t> list_start;  // accelerations(): each list's first entry in all lists' entries
  std::uint64_t epoch = 0;

  std::uint64_t rng_state = 0;
  std::uint64_t steps = 0;
  std::uint64_t changes = 0;
  std::size_t live = 0;

  std::uint64_t next_bits() {
    rng_state = splitmix(rng_state);
    return rng_state;
  }
  double next_random() {  // uniform in [0, 1)
    return static_cast<double>(next_bits() >> 11) * 0x1.0p-53;
  }

  bool is_live(std::uint32_t c) const { return flags[c] & kAlive; }
  bool is_ai(std::uint32_t c) const { return (flags[c] & (kAlive | kExternal)) == kAlive; }
  static bool is_ai(const CarRef& o) { return (o.driver.flags & (kAlive | kExternal)) == kAlive; }
  template <class K>
  const VehicleParams& par(const K& k, std::uint32_t c) const {
    return params[k.type[c]];
  }
  // The list entry that stands for slot c: its row, or the slot marked when it has no entity.
  std::uint32_t entry_of(std::uint32_t c) const {
    const std::uint32_t r = rows.row[c];
    return (r & kGhostRow) ? (kGhostEntry | c) : r;
  }

  void mark(int n) {
    if (n < 0) return;
    if (!dirty[static_cast<std::size_t>(n)]) {
      dirty[static_cast<std::size_t>(n)] = 1;
      dirty_lanes.push_back(n);
    }
  }

  // The lane after n on the route with this seed.
  int route_next(std::uint64_t seed, int n) const {
    const std::vector<int>& nx = lanes[static_cast<std::size_t>(n)].next;
    if (nx.empty()) return -1;
    if (nx.size() == 1) return nx[0];
    const std::uint64_t h = splitmix(seed ^ (static_cast<std::uint64_t>(n) * 0x9e3779b97f4a7c15ull));
    return nx[static_cast<std::size_t>(h % nx.size())];
  }

  template <class K>
  void update_v0(const K& k, std::uint32_t c) {
    const double limit =
        road_limit[static_cast<std::size_t>(lanes[static_cast<std::size_t>(k.lane[c])].road)];
    k.v0[c] = std::min(par(k, c).idm.v0, limit) * k.factor[c];
  }

  double idm(const CarRef& o, const Leader& l) const {
    return idm_acceleration(params[o.driver.type].idm, o.speed.v0, o.speed.v, l.gap, o.speed.v - l.speed,
                            idm_root[o.driver.type]);
  }
  // IDM of an external car (the ego) standing in as a follower: car parameters at its own speed.
  double idm_external(const CarRef& o, const Leader& l) const {
    return idm_acceleration(params[0].idm, std::max(o.speed.v, 1.0), o.speed.v, l.gap, o.speed.v - l.speed,
                            idm_root[0]);
  }

  // The leader of the car with list entry `self` at position u_from on lane n, whose list entries from
  // index `ahead` on lie ahead of it; past the lane's end along its route, up to the look-ahead distance.
  // `read`, when given, notes the entry found, or that the search went past lane n's list.
  template <class K>
  [[gnu::always_inline]] Leader find_leader(const K& k, std::uint32_t self, int n, std::size_t ahead,
                                            double u_from, ListRead* read = nullptr) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    for (std::size_t j = ahead; j < ln.size(); ++j) {
      const std::uint32_t l = ln[j];
      if (l == self) continue;
      const CarRef o = k.at(l);
      if (read) read->saw(o.offset.u);
      return {o.offset.u - o.driver.length - u_from, o.speed.v};
    }
    if (read) read->far = true;
    const std::uint64_t seed = k.at(self).route.seed;
    double dist = lanes[static_cast<std::size_t>(n)].length - u_from;
    int at = n;
    for (int hops = 0; dist < config.lookahead && hops < 64; ++hops) {
      const int m = route_next(seed, at);
      if (m < 0) return {dist - config.stop_margin, 0.0};  // a dead end: stop before it
      Leader best;
      const LaneInfo& lm = lanes[static_cast<std::size_t>(m)];
      if (lm.prev.size() > 1) {
        // A merge: the front car of another lane into m that is nearer the merge point leads; of two
        // as near, the one in the lower slot.
        for (int q : lm.prev) {
          if (q == at) continue;
          const std::vector<std::uint32_t>& lq = lists[static_cast<std::size_t>(q)];
          if (lq.empty()) continue;
          const std::uint32_t f = lq.back();
          if (f == self) continue;
          const CarRef o = k.at(f);
          if (route_next(o.route.seed, q) != m) continue;
          const double df = lanes[static_cast<std::size_t>(q)].length - o.offset.u;
          if (df < dist || (df == dist && k.slot_of(f) < k.slot_of(self))) {
            const double gap = dist - df - o.driver.length;
            if (gap < best.gap) best = {gap, o.speed.v};
          }
        }
      }
      for (const std::uint32_t r : lists[static_cast<std::size_t>(m)]) {
        if (r == self) continue;
        const CarRef o = k.at(r);
        const double gap = dist + o.offset.u - o.driver.length;
        if (gap < best.gap) best = {gap, o.speed.v};
        break;
      }
      if (best.gap < kInf) return best;
      dist += lm.length;
      at = m;
    }
    return {};
  }

  // The nearest car behind rear position u_rear on lane n: list entry `behind` (or none when it is
  // kNone), else the front cars of the lanes leading into n. Follower::car is a list entry. `read`, when
  // given, notes the entry found, or that the search went past lane n's list.
  template <class K>
  Follower find_follower(const K& k, int n, std::size_t behind, double u_rear, std::uint32_t self,
                         ListRead* read = nullptr) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    for (std::size_t j = behind; j != static_cast<std::size_t>(-1) && j < ln.size(); --j) {
      if (ln[j] == self) continue;
      if (read) read->saw(k.at(ln[j]).offset.u);
      return {ln[j], u_rear - k.at(ln[j]).offset.u};
    }
    if (read) read->far = true;
    Follower best;
    for (int q : lanes[static_cast<std::size_t>(n)].prev) {
      const std::vector<std::uint32_t>& lq = lists[static_cast<std::size_t>(q)];
      if (lq.empty() || lq.back() == self) continue;
      const std::uint32_t f = lq.back();
      const double gap = u_rear + lanes[static_cast<std::size_t>(q)].length - k.at(f).offset.u;
      if (gap < best.gap) best = {f, gap};
    }
    return best;
  }

  template <class K>
  std::size_t lower_index(const K& k, int n, double at) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    return static_cast<std::size_t>(
        std::lower_bound(ln.begin(), ln.end(), at,
                         [&](std::uint32_t e, double x) { return k.at(e).offset.u < x; }) -
        ln.begin());
  }

  // lower_index() found by galloping out from index `start` (search.hpp): the same answer, in fewer
  // probes when it lies near `start`.
  template <class K>
  std::size_t lower_index_from(const K& k, int n, double at, std::size_t start) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    return lower_bound_from(ln.size(), start, [&](std::size_t i) { return k.at(ln[i]).offset.u < at; });
  }

  // Where entry `self`, at u, stands in lane n's list, or kNone.
  template <class K>
  std::size_t index_in(const K& k, int n, std::uint32_t self, double at) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    std::size_t j = lower_index(k, n, at);
    for (; j < ln.size(); ++j)
      if (ln[j] == self) return j;
    for (std::size_t i = 0; i < ln.size(); ++i)
      if (ln[i] == self) return i;
    return kNone;
  }

  // Erases entries that no longer belong to their lane (dirty lanes only), then insertion-sorts lists by
  // u: every list when `all`, else the dirty ones. Ghost entries only ever stand in dirty lists (their
  // slot's lanes were marked when it was freed): each goes, or becomes its slot's row, so that after this
  // every entry is a row.
  // With `workers` (and `all`), the lists are sorted on its threads, each list on one.
  void fix_lists(bool all, platform::Workers* workers = nullptr) {
    if (seen.size() < rows.count) seen.resize(rows.count, 0);
    for (int n : dirty_lanes) {
      std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
      // Keep each live car that is still on n once (a slot can be entered twice between two fixes: a
      // car that left and came back, or a slot despawned and reused).
      ++epoch;
      std::size_t kept = 0;
      for (const std::uint32_t e : ln) {
        std::uint32_t r = e;  // a row is a live car's
        if (e & kGhostEntry) {
          const std::uint32_t c = e & ~kGhostEntry;
          if (!is_live(c)) continue;
          r = rows.row[c];
        }
        const LanePlace& at = rows.place[r];
        if ((at.lane != n && at.from != n) || seen[r] == epoch) continue;
        seen[r] = epoch;
        ln[kept++] = r;
      }
      ln.resize(kept);
      dirty[static_cast<std::size_t>(n)] = 0;
      if (!all) sort_list(ln);
    }
    dirty_lanes.clear();
    if (all) sort_lists(workers);
  }
  void sort_lists(platform::Workers* workers);

  void sort_list(std::vector<std::uint32_t>& ln) const {
    const LaneOffset* offset = rows.offset;
    for (std::size_t j = 1; j < ln.size(); ++j) {
      const std::uint32_t e = ln[j];
      const double key = offset[e].u;
      std::size_t at = j;
      while (at > 0 && offset[ln[at - 1]].u > key) {
        ln[at] = ln[at - 1];
        --at;
      }
      ln[at] = e;
    }
  }

  // The slot the next car gets: the last freed one, else a new one. Until add_entity() it is a ghost
  // holding a new car's values (u, v, lane … cleared, the rest as the slot last had them).
  std::uint32_t new_slot() {
    std::uint32_t c;
    if (!free_slots.empty()) {
      c = free_slots.back();
      free_slots.pop_back();
    } else {
      c = slots();
      rows.row.push_back(kGhostRow);
      rows.ghost.emplace_back();
      gen.push_back(0);
    }
    CarRow& g = rows.ghost[c];
    g.offset.u = g.speed.v = g.speed.acc = g.change.lat = g.change.lat0 = g.change.cooldown = 0.0;
    g.change.t = -1.0;
    g.route.factor = 1.0;
    g.place.lane = g.place.from = g.place.prev_lane = -1;
    g.route.slot = c;
    g.driver.flags = kAlive;
    return c;
  }

  // Gives ghost slot c an entity carrying its values: `e` when given (the ego's), else a new one. False
  // when the World has no room for another entity.
  bool add_entity(std::uint32_t c, ecs::Entity e = ecs::Entity{});

  // Frees slot c: its values stay readable as a ghost, its entity (if any) is destroyed.
  void free_slot(std::uint32_t c) {
    mark(lane[c]);
    mark(from[c]);
    flags[c] = 0;
    lane[c] = from[c] = -1;
    ++gen[c];
    free_slots.push_back(c);
    remove_entity(c);
  }
  void remove_entity(std::uint32_t c);

  // The pose of the car in row r.
  bool pose_of_row(std::uint32_t r, CarPose& out) const;

  // t of the centre of lane node n at road coordinate s.
  double centre_t(int n, double s) const {
    const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
    if (li.fixed_centre) return li.centre;
    double ti = 0, to = 0;
    road::lane_edges(net->roads[static_cast<std::size_t>(li.road)], static_cast<std::size_t>(li.section),
                     li.lane, s, ti, to);
    return 0.5 * (ti + to);
  }
  double s_of(int n, double at) const {
    const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
    return li.dir > 0 ? li.s0 + at : li.s1 - at;
  }

  // The pose of live car c (TrafficSim::pose): false when it is on no lane.
  bool pose_of(std::uint32_t c, CarPose& out) const { return pose_of_row(rows.row[c], out); }

  void accelerations(platform::Workers* workers);
  void lane_change_decisions(double dt, platform::Workers* workers);
  void integrate(double dt, platform::Workers* workers);

  // One car's MOBIL decision, and what it read that another car's lane change in the same step alters:
  // lane lists (an entry inserted) and accelerations (lowered for the car that changes and its new
  // follower). Everything else it reads (positions, speeds, lengths, types, routes) no change alters.
  // In each of its lane's and its neighbours' lists it read the entries from its nearest follower to its
  // nearest leader, whose u span [lo, hi] includes its own; an entry inserted outside that span changes
  // neither (lists are sorted by u, and an entry goes in before those of equal u), only the index where
  // the car itself would go in.
  struct ChangePlan {
    int target = -1;        // the lane to move into, or −1: stay
    std::size_t index = 0;  // where in the target's list
    double self_after = 0, follower_after = 0;
    std::uint32_t follower = kNone;                          // entry of the new follower, or kNone
    int lanes[3] = {-1, -1, -1};                             // the lists of the car's lane and its neighbours
    ListRead read[3];                                        // what it read in each
    std::uint32_t acc_of[4] = {kNone, kNone, kNone, kNone};  // entries whose acceleration it read
  };
  // The decision of AI car c, at index j of its lane's list, on the current state; writes nothing.
  void plan_change(std::uint32_t c, std::size_t j, ChangePlan& plan) const;
  // Starts the lane change `plan` decided (target ≥ 0).
  void commit_change(std::uint32_t c, const ChangePlan& plan);
  // The index of entry e in lane n's list, from the hint accelerations() left (lane_index), else the
  // search; kNone when it is not there.
  std::size_t own_index(const Direct& k, int n, std::uint32_t e, double at) const {
    const std::vector<std::uint32_t>& ln = lists[static_cast<std::size_t>(n)];
    std::size_t j = lane_index[e];  // sized to the rows by accelerations(), which runs first in a step
    if (!(j < ln.size() && ln[j] == e)) ++j;  // a lane change before it in this step put a car in front
    if (!(j < ln.size() && ln[j] == e)) j = index_in(k, n, e, at);
    return j;
  }
  struct Candidate {
    std::uint32_t slot, entry;
  };
  std::vector<Candidate> candidates;             // lane_change_decisions(): this step's share of the cars
  std::vector<ChangePlan> plans;                 // and their decisions, made on several threads
  std::vector<std::pair<int, double>> inserted;  // lane changes taken in this step: (list, u)
  std::vector<std::uint32_t> lowered;            // cars whose acceleration one of them lowered
};

}  // namespace cw::traffic
