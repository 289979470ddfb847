#include "clearway/traffic/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "clearway/ecs/state_hash.hpp"
#include "clearway/platform/workers.hpp"
#include "clearway/road/query.hpp"
#include "clearway/traffic/sim_state.hpp"

namespace cw::traffic {

namespace {

// The rotations by +0 and −0 about the model's x axis, as glm::angleAxis gives them, signed zeros and all,
// so that a level car's rotation is the product it always was.
const glm::quat kLevel[2] = {glm::angleAxis(0.0f, glm::vec3(1, 0, 0)),
                             glm::angleAxis(-0.0f, glm::vec3(1, 0, 0))};

}  // namespace

// ---- TrafficSim -------------------------------------------------------------------------------------

TrafficSim::TrafficSim(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TrafficSim::~TrafficSim() = default;

Result<std::unique_ptr<TrafficSim>> TrafficSim::create(const road::RoadNetwork& net,
                                                       const road::LaneGraph& graph,
                                                       const TrafficConfig& config) {
  auto own = std::make_unique<ecs::World>();
  ecs::World& world = *own;
  Result<std::unique_ptr<TrafficSim>> sim = create(net, graph, config, world);
  if (sim) (*sim)->impl_->own_world = std::move(own);
  return sim;
}

Result<std::unique_ptr<TrafficSim>> TrafficSim::create(const road::RoadNetwork& net,
                                                       const road::LaneGraph& graph,
                                                       const TrafficConfig& config, ecs::World& world) {
  for (int t = 0; t < kVehicleTypes; ++t) {
    const auto type = static_cast<VehicleType>(t);
    if (const Status st = validate(config.params(type)); !st)
      return Status(st.code(), std::string("traffic: ") + to_string(type) + ": " + st.message());
  }
  if (!(std::isfinite(config.default_speed_limit) && config.default_speed_limit > 0.0) ||
      !(std::isfinite(config.mobil_interval) && config.mobil_interval > 0.0) ||
      !(std::isfinite(config.lookahead) && config.lookahead > 0.0) ||
      !(std::isfinite(config.stop_margin) && config.stop_margin >= 0.0) ||
      !(std::isfinite(config.ego_length) && config.ego_length > 0.0)) {
    return Status(Errc::bad_value,
                  "traffic: default_speed_limit, mobil_interval, lookahead, ego_length must be finite and "
                  "positive, stop_margin finite and not negative");
  }
  if (world.count<Driver>() != 0) {
    return Status(Errc::bad_value,
                  "traffic: the World already holds another traffic simulation's cars (one per World)");
  }
  if (const ecs::Status grouped = world.group<LanePlace, LaneOffset, LaneSpeed, LaneChange, Driver, Route>();
      !grouped) {
    return Status(grouped.code(), "traffic: the cars' state cannot be grouped: " + grouped.message());
  }
  auto impl = std::make_unique<Impl>();
  Impl& s = *impl;
  s.rows.world = &world;
  s.rows.refresh();
  s.net = &net;
  s.graph = &graph;
  s.config = config;
  s.params[0] = config.car;
  s.params[1] = config.van;
  s.params[2] = config.truck;
  for (int t = 0; t < kVehicleTypes; ++t) s.idm_root[t] = idm_root(s.params[t].idm);
  s.rng_state = splitmix(config.seed ^ 0x7472616666696364ull);
  s.road_limit.assign(net.roads.size(), config.default_speed_limit);
  s.lanes.resize(graph.size());
  std::size_t driving = 0;
  for (std::size_t n = 0; n < graph.size(); ++n) {
    const road::LaneKey& k = graph.key(static_cast<int>(n));
    LaneInfo& li = s.lanes[n];
    const road::Road& r = net.roads[static_cast<std::size_t>(k.road)];
    const road::LaneSection& sec = r.sections[static_cast<std::size_t>(k.section)];
    li.road = k.road;
    li.section = k.section;
    li.lane = k.lane;
    li.s0 = sec.s0;
    li.s1 = std::min(sec.s1, r.length);
    li.length = std::max(0.0, li.s1 - li.s0);
    li.dir = k.lane < 0 ? 1 : -1;
    li.driving = graph.type(static_cast<int>(n)) == road::LaneType::driving && li.length > 0.0;
    driving += li.driving ? 1 : 0;
  }
  if (driving == 0) {
    std::string error = "traffic: the road network";
    error.append(net.source.empty() ? "" : " " + net.source).append(" has no driving lane");
    return Status(Errc::bad_value, std::move(error));
  }
  auto neighbour = [&](const LaneInfo& li, int id) {
    if (id == 0 || (id > 0) != (li.lane > 0)) return -1;
    const int m = graph.node(li.road, li.section, id);
    return m >= 0 && s.lanes[static_cast<std::size_t>(m)].driving ? m : -1;
  };
  for (std::size_t n = 0; n < graph.size(); ++n) {
    LaneInfo& li = s.lanes[n];
    if (!li.driving) continue;
    const int inward = li.lane > 0 ? li.lane - 1 : li.lane + 1;
    const int outward = li.lane > 0 ? li.lane + 1 : li.lane - 1;
    li.left = neighbour(li, inward);  // towards the centre line: the driver's left in right-hand traffic
    li.right = neighbour(li, outward);
    for (int m : graph.successors(static_cast<int>(n)))
      if (s.lanes[static_cast<std::size_t>(m)].driving) li.next.push_back(m);
    for (int m : graph.predecessors(static_cast<int>(n)))
      if (s.lanes[static_cast<std::size_t>(m)].driving) li.prev.push_back(m);
  }
  for (std::size_t n = 0; n < graph.size(); ++n) {
    LaneInfo& li = s.lanes[n];
    if (!li.driving || !road::lane_edges_constant(net.roads[static_cast<std::size_t>(li.road)],
                                                  static_cast<std::size_t>(li.section), li.lane))
      continue;
    li.centre = s.centre_t(static_cast<int>(n), li.s0);
    li.fixed_centre = true;
  }
  s.lists.resize(graph.size());
  s.dirty.assign(graph.size(), 0);
  return std::unique_ptr<TrafficSim>(new TrafficSim(std::move(impl)));
}

bool TrafficSim::locate(const road::LanePosition& at, int& node, double& u_out) const {
  node = impl_->graph->node(at.road, at.section, at.lane);
  if (node < 0 || !impl_->lanes[static_cast<std::size_t>(node)].driving || !std::isfinite(at.s)) return false;
  const LaneInfo& li = impl_->lanes[static_cast<std::size_t>(node)];
  u_out = std::clamp(li.dir > 0 ? at.s - li.s0 : li.s1 - at.s, 0.0, li.length);
  return true;
}

road::LanePosition TrafficSim::position_of(int node, double at) const {
  const LaneInfo& li = impl_->lanes[static_cast<std::size_t>(node)];
  return {li.road, li.section, li.lane, impl_->s_of(node, at)};
}

double TrafficSim::lane_length(int node) const {
  if (node < 0 || static_cast<std::size_t>(node) >= impl_->lanes.size()) return 0.0;
  return impl_->lanes[static_cast<std::size_t>(node)].length;
}
bool TrafficSim::is_driving(int node) const {
  return node >= 0 && static_cast<std::size_t>(node) < impl_->lanes.size() &&
         impl_->lanes[static_cast<std::size_t>(node)].driving;
}

Result<CarId> TrafficSim::spawn(const road::LanePosition& at, VehicleType vtype, double speed,
                                double min_gap) {
  Impl& s = *impl_;
  int n = -1;
  double at_u = 0;
  if (!locate(at, n, at_u)) {
    std::string error = "traffic: spawn: no driving lane (road ";
    error.append(std::to_string(at.road))
        .append(", section ")
        .append(std::to_string(at.section))
        .append(", lane ")
        .append(std::to_string(at.lane))
        .append(") or a non-finite s");
    return Status(Errc::bad_value, std::move(error));
  }
  if (!(std::isfinite(speed) && (speed >= 0.0 || speed == kMatchTraffic)) ||
      static_cast<int>(vtype) >= kVehicleTypes) {
    return Status(Errc::bad_value,
                  "traffic: spawn: speed must be finite and not negative, the type car or van");
  }
  const std::uint32_t c = s.new_slot();
  s.type[c] = static_cast<std::uint8_t>(vtype);
  s.len[c] = s.par(s, c).length;
  s.u[c] = std::max(at_u, 0.0);
  s.v[c] = speed;
  s.lane[c] = n;
  s.route[c] = s.next_bits();
  const VehicleParams& p = s.par(s, c);
  s.factor[c] = p.speed_factor_min + (p.speed_factor_max - p.speed_factor_min) * s.next_random();
  s.update_v0(s, c);
  // Until it is accepted the car has no entity: it stands for itself in the searches as a ghost entry.
  const std::uint32_t self = kGhostEntry | c;
  const std::size_t k = s.lower_index(s, n, s.u[c]);
  const Leader l = s.find_leader(s, self, n, k, s.u[c]);
  const Follower f = s.find_follower(s, n, k - 1, s.u[c] - s.len[c], self);
  if (l.gap < min_gap || f.gap < min_gap) {
    s.free_slot(c);
    return Status(Errc::bad_value, "traffic: spawn: the place overlaps another car");
  }
  // At a given speed the new car must be able to match its leader's speed before the jam distance s0
  // with at most the deceleration MOBIL calls safe (b_safe): (v − v_l)² / (2 (gap − s0)) ≤ b_safe. The
  // leader search sees a car changing out of the lane, which the spawner's own index does not: without
  // this a car entering the network at full speed behind such a car, slowed in a queue, could not stop
  // (found by the soak).
  const double closing = speed - l.speed;
  if (speed != kMatchTraffic && l.gap < kInf && closing > 0.0 &&
      closing * closing > 2.0 * p.mobil.b_safe * std::max(l.gap - p.idm.s0, 1e-3)) {
    s.free_slot(c);
    return Status(Errc::bad_value, "traffic: spawn: the car could not brake in time for the car ahead");
  }
  if (speed == kMatchTraffic) {
    // The steady IDM speed for the gap ahead, no faster than the leader plus what it can close
    // comfortably, and no faster than desired.
    // As fast as the car behind, so that it need not brake, when the gap ahead allows.
    double v_new = std::max(s.v0[c], f.car != kNone ? s.at(f.car).speed.v : 0.0);
    if (l.gap < kInf) {
      v_new = std::min(v_new, idm_equilibrium_speed(p.idm, s.v0[c], l.gap));
      v_new = std::min(v_new, l.speed + std::sqrt(2.0 * p.idm.b * std::max(0.0, l.gap - p.idm.s0)));
    }
    s.v[c] = std::max(0.0, v_new);
    if (f.car != kNone && Impl::is_ai(s.at(f.car)) &&
        s.idm(s.at(f.car), {f.gap, s.v[c]}) < -p.mobil.b_safe) {  // the follower would brake too hard
      s.free_slot(c);
      return Status(Errc::bad_value, "traffic: spawn: the car behind could not brake in time");
    }
  }
  if (!s.add_entity(c)) {
    s.free_slot(c);
    return Status(Errc::entity_limit, "traffic: spawn: the World has no room for another entity");
  }
  s.lists[static_cast<std::size_t>(n)].insert(
      s.lists[static_cast<std::size_t>(n)].begin() + static_cast<std::ptrdiff_t>(k), s.rows.row[c]);
  ++s.live;
  return CarId{c, s.gen[c]};
}

ecs::World& TrafficSim::world() const {
  return *impl_->rows.world;
}

ecs::Entity TrafficSim::entity(CarId id) const {
  return alive(id) ? impl_->rows.entity(id.index) : ecs::Entity{};
}

bool TrafficSim::set_ego_entity(ecs::Entity e) {
  Impl& s = *impl_;
  if (s.ego != kNone) return !e.is_null() && s.rows.entity(s.ego) == e;  // named again: the same one
  if (!s.rows.world->alive(e) || s.rows.world->has<Driver>(e)) return false;
  s.ego_entity = e;
  return true;
}

void TrafficSim::on_destroy(std::function<void(ecs::Entity)> hook) {
  impl_->on_destroy = std::move(hook);
}

bool TrafficSim::alive(CarId id) const {
  const Impl& s = *impl_;
  return id.index < s.gen.size() && s.gen[id.index] == id.generation && (s.flags[id.index] & kAlive) &&
         !(s.flags[id.index] & kEgo);
}

bool TrafficSim::despawn(CarId id) {
  if (!alive(id)) return false;
  impl_->free_slot(id.index);
  --impl_->live;
  return true;
}

std::size_t TrafficSim::car_count() const {
  return impl_->live;
}
std::uint64_t TrafficSim::lane_changes() const {
  return impl_->changes;
}
const road::RoadNetwork& TrafficSim::network() const {
  return *impl_->net;
}
const road::LaneGraph& TrafficSim::graph() const {
  return *impl_->graph;
}
const TrafficConfig& TrafficSim::config() const {
  return impl_->config;
}

void TrafficSim::cars(std::vector<CarId>& out) const {
  out.clear();
  const Impl& s = *impl_;
  for (std::uint32_t c = 0; c < s.slots(); ++c)
    if ((s.flags[c] & kAlive) && !(s.flags[c] & kEgo)) out.push_back({c, s.gen[c]});
}

bool TrafficSim::state(CarId id, CarState& out) const {
  if (!alive(id)) return false;
  const Impl& s = *impl_;
  const std::uint32_t c = id.index;
  out = CarState{};
  if (s.lane[c] >= 0) out.position = position_of(s.lane[c], s.u[c]);
  out.speed = s.v[c];
  out.acceleration = s.acc[c];
  out.lateral = s.lat[c];
  out.changing_from =
      s.lc_t[c] >= 0.0 && s.from[c] >= 0 ? s.lanes[static_cast<std::size_t>(s.from[c])].lane : 0;
  out.type = static_cast<VehicleType>(s.type[c]);
  out.external = (s.flags[c] & kExternal) != 0;
  out.length = s.len[c];
  return true;
}

bool TrafficSim::pose(CarId id, CarPose& out) const {
  return alive(id) && impl_->pose_of(id.index, out);
}

void TrafficSim::write_poses(std::span<const PoseTarget> targets, platform::Workers* workers) const {
  // Two pointers' worth of captures, so the std::function that Workers::run takes holds it without an
  // allocation each step.
  auto range = [this, &targets](std::size_t begin, std::size_t end) {
    CarPose p;
    for (std::size_t i = begin; i < end; ++i) {
      const PoseTarget& t = targets[i];
      if (!alive(t.id) || !impl_->pose_of(t.id.index, p)) continue;
      *t.position = p.position;
      *t.rotation = p.rotation;
    }
  };
  if (workers)
    workers->run(targets.size(), kPosesPerThread, range);
  else
    range(0, targets.size());
}

bool TrafficSim::Impl::pose_of_row(std::uint32_t r, CarPose& out) const {
  const LanePlace& at = rows.place[r];
  const LaneChange& lc = rows.change[r];
  const Driver& d = rows.driver[r];
  int n = at.lane;
  if (n < 0) return false;
  double uc = rows.offset[r].u - 0.5 * d.length;
  if (uc < 0.0 && at.prev_lane >= 0) {  // the centre is still on the lane before
    n = at.prev_lane;
    uc += lanes[static_cast<std::size_t>(n)].length;
  }
  const LaneInfo& li = lanes[static_cast<std::size_t>(n)];
  const road::Road& r_road = net->roads[static_cast<std::size_t>(li.road)];
  const double sr = s_of(n, uc);
  const double t = centre_t(n, sr) + li.dir * lc.lat;
  const road::Pose q = road::pose_at(r_road, sr, t);
  out.position = road::to_engine(q.position);
  double yaw = q.heading + (li.dir < 0 ? std::numbers::pi : 0.0);
  if (lc.t >= 0.0) {
    // The lateral move turns the car: yaw += atan(lateral speed / speed), lateral speed positive left.
    const double T = params[d.type].lane_change_s;
    const double lat_rate = -lc.lat0 * smooth5_rate(std::min(lc.t / T, 1.0)) / T;
    yaw += std::atan2(lat_rate, std::max(rows.speed[r].v, 0.5));
  }
  const double pitch = li.dir < 0 ? -q.pitch : q.pitch;
  // Inertial heading h points the engine direction (cos h, 0, −sin h); a model's front (+z) turns onto
  // it about +y by h + π/2, and climbing tilts the front up, −pitch about the model's x axis. On a level
  // road the tilt is the rotation by ±0, taken from kLevel instead of two more sines.
  const auto tilt_angle = static_cast<float>(-pitch);
  const glm::quat tilt = tilt_angle == 0.0f ? kLevel[std::signbit(tilt_angle) ? 1 : 0]
                                            : glm::angleAxis(tilt_angle, glm::vec3(1, 0, 0));
  const glm::quat turn = glm::angleAxis(static_cast<float>(yaw + 0.5 * std::numbers::pi), glm::vec3(0, 1, 0));
  out.rotation = turn * tilt;
  return true;
}

bool TrafficSim::set_ego(const road::LanePosition& at, double speed) {
  Impl& s = *impl_;
  if (s.ego == kNone) {
    const std::uint32_t c = s.new_slot();
    s.flags[c] = kAlive | kExternal | kEgo;
    s.len[c] = s.config.ego_length;
    if (!s.add_entity(c, s.ego_entity)) {  // no room in the World for the ego's state
      s.flags[c] = 0;
      ++s.gen[c];
      s.free_slots.push_back(c);
      return false;
    }
    s.ego = c;
  }
  const std::uint32_t c = s.ego;
  int n = -1;
  double at_u = 0;
  const bool on = locate(at, n, at_u) && std::isfinite(speed);
  s.mark(s.lane[c]);
  if (!on) {
    s.lane[c] = -1;
    return false;
  }
  if (s.lane[c] != n) {
    s.lane[c] = n;
    s.lists[static_cast<std::size_t>(n)].push_back(s.entry_of(c));
    s.mark(n);
  }
  s.u[c] = at_u;
  s.v[c] = std::max(speed, 0.0);
  return true;
}

void TrafficSim::clear_ego() {
  Impl& s = *impl_;
  if (s.ego == kNone) return;
  s.mark(s.lane[s.ego]);
  s.lane[s.ego] = -1;
}

bool TrafficSim::release(CarId id) {
  if (!alive(id)) return false;
  impl_->flags[id.index] |= kExternal;
  return true;
}

bool TrafficSim::set_external(CarId id, const road::LanePosition& at, double speed) {
  if (!alive(id) || !(impl_->flags[id.index] & kExternal)) return false;
  Impl& s = *impl_;
  const std::uint32_t c = id.index;
  s.mark(s.lane[c]);
  s.mark(s.from[c]);
  s.from[c] = -1;
  s.lc_t[c] = -1.0;
  s.lat[c] = 0.0;
  int n = -1;
  double at_u = 0;
  if (!locate(at, n, at_u) || !std::isfinite(speed)) {
    s.lane[c] = -1;
    return at.road < 0;
  }
  if (s.lane[c] != n) {
    s.lane[c] = n;
    s.lists[static_cast<std::size_t>(n)].push_back(s.entry_of(c));
    s.mark(n);
    s.update_v0(s, c);
  }
  s.u[c] = at_u;
  s.v[c] = std::max(speed, 0.0);
  return true;
}

bool TrafficSim::reclaim(CarId id) {
  if (!alive(id) || impl_->lane[id.index] < 0) return false;
  // A car taken back closer than kReclaimGap to an AI car in its lane (pushed there in a pile-up) would
  // start the AI in a collision IDM cannot undo, since it never reverses: it stays released until the
  // place has room, as spawn() refuses such a place. Released cars and the ego are physics bodies and do
  // not count: of two released cars pressed together the front one goes first and makes the room.
  const Impl& s = *impl_;
  const std::uint32_t c = id.index;
  for (const std::uint32_t e : s.lists[static_cast<std::size_t>(s.lane[c])]) {
    const std::uint32_t o = s.slot_of(e);
    if (o == c || !s.is_ai(o)) continue;
    const double ahead = s.u[o] - s.len[o] - s.u[c];   // bumper gap when o is in front of c
    const double behind = s.u[c] - s.len[c] - s.u[o];  // bumper gap when o is behind c
    if (ahead < kReclaimGap && behind < kReclaimGap) return false;
  }
  impl_->flags[id.index] &= static_cast<std::uint8_t>(~kExternal);
  impl_->cooldown[id.index] = kLaneChangeCooldown;
  return true;
}

bool TrafficSim::set_speed_limit(int road_index, double speed) {
  Impl& s = *impl_;
  if (road_index < 0 || static_cast<std::size_t>(road_index) >= s.road_limit.size() ||
      !(std::isfinite(speed) && speed > 0.0))
    return false;
  s.road_limit[static_cast<std::size_t>(road_index)] = speed;
  for (std::uint32_t c = 0; c < s.slots(); ++c)
    if (s.is_live(c) && s.lane[c] >= 0 && s.lanes[static_cast<std::size_t>(s.lane[c])].road == road_index)
      s.update_v0(s, c);
  return true;
}

double TrafficSim::speed_limit(int road_index) const {
  const Impl& s = *impl_;
  if (road_index < 0 || static_cast<std::size_t>(road_index) >= s.road_limit.size()) return 0.0;
  return s.road_limit[static_cast<std::size_t>(road_index)];
}

void TrafficSim::step(double dt, platform::Workers* workers) {
  Impl& s = *impl_;
  if (!(std::isfinite(dt) && dt > 0.0)) return;
  s.fix_lists(false);
  s.accelerations(workers);
  s.lane_change_decisions(dt, workers);
  s.integrate(dt, workers);
  s.fix_lists(true, workers);
  ++s.steps;
}

std::size_t TrafficSim::count_collisions() const {
  const Impl& s = *impl_;
  std::size_t hits = 0;
  for (std::size_t n = 0; n < s.lists.size(); ++n) {
    const std::vector<std::uint32_t>& ln = s.lists[n];
    for (std::size_t j = 0; j + 1 < ln.size(); ++j) {
      const std::uint32_t a = s.slot_of(ln[j]), b = s.slot_of(ln[j + 1]);
      if (s.is_ai(a) && s.is_ai(b) && s.u[b] - s.len[b] - s.u[a] < 0.0) ++hits;
    }
    if (ln.empty() || !s.is_ai(s.slot_of(ln.back()))) continue;
    const std::uint32_t f = s.slot_of(ln.back());
    const int m = s.route_next(s.route[f], static_cast<int>(n));
    if (m < 0) continue;
    for (const std::uint32_t e : s.lists[static_cast<std::size_t>(m)]) {
      const std::uint32_t r = s.slot_of(e);
      if (r == f) continue;
      if (s.is_ai(r) && s.lanes[n].length - s.u[f] + s.u[r] - s.len[r] < 0.0) ++hits;
      break;
    }
  }
  return hits;
}

bool TrafficSim::has_nan() const {
  const Impl& s = *impl_;
  for (std::uint32_t c = 0; c < s.slots(); ++c) {
    if (!s.is_live(c)) continue;
    if (!std::isfinite(s.u[c]) || !std::isfinite(s.v[c]) || !std::isfinite(s.acc[c]) ||
        !std::isfinite(s.lat[c]))
      return true;
  }
  return false;
}

std::uint64_t TrafficSim::state_hash() const {
  const Impl& s = *impl_;
  ecs::StateHasher h;
  for (std::uint32_t c = 0; c < s.slots(); ++c) {
    if (!s.is_live(c)) continue;
    h.value(c);
    h.value(s.lane[c]);
    h.value(s.from[c]);
    h.value(s.u[c]);
    h.value(s.v[c]);
    h.value(s.lat[c]);
  }
  return ecs::StateHasher::mix(h.state());
}

std::size_t TrafficSim::cars_on_lane(int node) const {
  if (node < 0 || static_cast<std::size_t>(node) >= impl_->lists.size()) return 0;
  std::size_t k = 0;
  for (const std::uint32_t e : impl_->lists[static_cast<std::size_t>(node)])
    if (!(impl_->flags[impl_->slot_of(e)] & kEgo)) ++k;
  return k;
}

bool TrafficSim::nearest_ahead(const road::LanePosition& at, double half_length, double& gap,
                               double& speed) const {
  const Impl& s = *impl_;
  if (at.road < 0 || static_cast<std::size_t>(at.road) >= s.net->roads.size()) return false;
  bool found = false;
  for (const int n : s.graph->lanes_of_road(at.road)) {
    if (s.lanes[static_cast<std::size_t>(n)].lane != at.lane) continue;
    // A list can hold a car that has left the lane, or a car twice, until the next step tidies it
    // (fix_lists): each entry is checked against the car's own lane, and a repeat cannot lower the gap.
    for (const std::uint32_t e : s.lists[static_cast<std::size_t>(n)]) {
      const std::uint32_t c = s.slot_of(e);
      if (!s.is_live(c) || (s.flags[c] & kEgo) || s.lane[c] < 0) continue;
      const LaneInfo& on = s.lanes[static_cast<std::size_t>(s.lane[c])];
      const bool leaving =
          s.lc_t[c] >= 0.0 && s.from[c] >= 0 && s.lanes[static_cast<std::size_t>(s.from[c])].lane == at.lane;
      if (on.road != at.road || (on.lane != at.lane && !leaving)) continue;
      const double cs = s.s_of(s.lane[c], s.u[c]);
      const double ahead = at.lane < 0 ? cs - at.s : at.s - cs;
      const double g = ahead - s.len[c] - half_length;
      if (ahead > half_length && g < gap) {
        gap = g;
        speed = s.v[c];
        found = true;
      }
    }
  }
  return found;
}

}  // namespace cw::traffic
