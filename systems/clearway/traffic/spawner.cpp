#include "clearway/traffic/spawner.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <span>

#include "clearway/math/to_int.hpp"
#include "clearway/road/query.hpp"
#include "clearway/traffic/idm.hpp"

namespace cw::traffic {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double dist2(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = a - b;
  return d.x * d.x + d.y * d.y + d.z * d.z;
}

}  // namespace

Status validate(const DensityOptions& o) {
  const bool ok = std::isfinite(o.cars_per_km_per_lane) && o.cars_per_km_per_lane >= 0.0 &&
                  o.cars_per_km_per_lane <= 200.0 && std::isfinite(o.van_fraction) && o.van_fraction >= 0.0 &&
                  o.van_fraction <= 1.0 && std::isfinite(o.truck_fraction) && o.truck_fraction >= 0.0 &&
                  o.van_fraction + o.truck_fraction <= 1.0 && std::isfinite(o.radius) && o.radius > 0.0 &&
                  std::isfinite(o.despawn_factor) && o.despawn_factor >= 1.0 && std::isfinite(o.spawn_band) &&
                  o.spawn_band >= 0.0 && o.spawn_band < 1.0 && std::isfinite(o.inner_spawn) &&
                  o.inner_spawn >= 0.0 && o.inner_spawn <= o.spawn_band && o.max_spawns_per_lane > 0 &&
                  std::isfinite(o.sample_step) && o.sample_step > 0.0;
  if (ok) return Status::ok();
  return {
      Errc::bad_value,
      "traffic density: expected 0 <= cars_per_km_per_lane <= 200, 0 <= van_fraction, 0 <= truck_fraction, "
      "van_fraction + truck_fraction <= 1, radius > 0, "
      "despawn_factor >= 1, 0 <= spawn_band < 1, 0 <= inner_spawn <= spawn_band, max_spawns_per_lane > 0, "
      "sample_step > 0 (all finite)"};
}

Spawner::Spawner(const TrafficSim& sim, const DensityOptions& options)
    : options_(options), rng_(splitmix(options.seed ^ 0x737061776eull)), sim_(&sim) {
  const road::LaneGraph& g = sim.graph();
  const road::RoadNetwork& net = sim.network();
  first_.assign(g.size() + 1, 0);
  for (std::size_t n = 0; n < g.size(); ++n) {
    first_[n] = static_cast<std::uint32_t>(samples_.size());
    const int node = static_cast<int>(n);
    if (!sim.is_driving(node)) continue;
    const double length = sim.lane_length(node);
    const int count = math::ceil_to_int(length / options.sample_step, 1, 1 << 24);
    for (int i = 0; i < count; ++i) {
      const double u = std::min(length, (i + 0.5) * length / count);
      const road::LanePosition p = sim.position_of(node, u);
      const road::Road& r = net.roads[static_cast<std::size_t>(p.road)];
      double ti = 0, to = 0;
      road::lane_edges(r, static_cast<std::size_t>(p.section), p.lane, p.s, ti, to);
      samples_.push_back(road::to_engine(road::pose_at(r, p.s, 0.5 * (ti + to)).position));
      sample_u_.push_back(u);
    }
  }
  first_[g.size()] = static_cast<std::uint32_t>(samples_.size());
  // Corridors: union-find over successor links and same-direction neighbour lanes.
  std::vector<int> parent(g.size());
  for (std::size_t n = 0; n < g.size(); ++n) parent[n] = static_cast<int>(n);
  auto find = [&parent](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  auto join = [&](int a, int b) {
    if (a < 0 || b < 0 || !sim.is_driving(a) || !sim.is_driving(b)) return;
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  };
  for (std::size_t n = 0; n < g.size(); ++n) {
    const int node = static_cast<int>(n);
    if (!sim.is_driving(node)) continue;
    for (const int m : g.successors(node)) join(node, m);
    const road::LaneKey& k = g.key(node);
    const int outer = k.lane < 0 ? k.lane - 1 : k.lane + 1;  // the neighbour away from the centre line
    join(node, g.node(k.road, k.section, outer));
  }
  group_.assign(g.size(), -1);
  std::vector<int> id_of(g.size(), -1);
  for (std::size_t n = 0; n < g.size(); ++n) {
    if (!sim.is_driving(static_cast<int>(n))) continue;
    int& id = id_of[static_cast<std::size_t>(find(static_cast<int>(n)))];
    if (id < 0) id = groups_++;
    group_[n] = id;
  }
  group_length_.assign(static_cast<std::size_t>(groups_), 0.0);
  group_count_.assign(static_cast<std::size_t>(groups_), 0);
  candidates_.resize(static_cast<std::size_t>(groups_));
  surplus_.resize(static_cast<std::size_t>(groups_));
  on_.resize(g.size());
}

double Spawner::next_random() {
  rng_ = splitmix(rng_);
  return static_cast<double>(rng_ >> 11) * 0x1.0p-53;
}

const glm::dvec3& Spawner::sample_at(int node, double u) const {
  const std::uint32_t b = first_[static_cast<std::size_t>(node)],
                      e = first_[static_cast<std::size_t>(node) + 1];
  const std::uint32_t count = e - b;
  const double step = count > 0 ? sample_u_[b] * 2.0 : 1.0;  // samples sit at (i + 0.5)·step
  const auto i = static_cast<std::uint32_t>(std::clamp(u / step, 0.0, static_cast<double>(count - 1)));
  return samples_[b + i];
}

double Spawner::lane_length_within(const glm::dvec3& centre) const {
  return lane_length_within_radius(centre, options_.radius);
}

double Spawner::lane_length_within_radius(const glm::dvec3& centre, double radius) const {
  const double r2 = radius * radius;
  double total = 0;
  for (std::size_t n = 0; n + 1 < first_.size(); ++n) {
    const std::uint32_t b = first_[n], e = first_[n + 1];
    if (b == e) continue;
    const double step = sample_u_[b] * 2.0;
    for (std::uint32_t i = b; i < e; ++i)
      if (dist2(samples_[i], centre) <= r2) total += step;
  }
  return total;
}

std::size_t Spawner::cars_within(const TrafficSim& sim, const glm::dvec3& centre) const {
  return cars_within_radius(sim, centre, options_.radius);
}

std::size_t Spawner::cars_within_radius(const TrafficSim& sim, const glm::dvec3& centre,
                                        double radius) const {
  std::vector<CarId> ids;
  sim.cars(ids);
  const double r2 = radius * radius;
  std::size_t k = 0;
  CarState st;
  for (const CarId id : ids) {
    int node = -1;
    double u = 0;
    if (sim.state(id, st) && !st.external && sim.locate(st.position, node, u) &&
        dist2(sample_at(node, u), centre) <= r2)
      ++k;
  }
  return k;
}

bool Spawner::try_spawn(TrafficSim& sim, int node, double u, VehicleType type, double speed,
                        std::vector<CarId>& spawned) {
  const VehicleParams& p = sim.config().params(type);
  // A gap of s0 + 1 m to either car is enough: the speed fits the traffic around.
  const Result<CarId> id = sim.spawn(sim.position_of(node, u), type, speed, p.idm.s0 + 1.0);
  if (!id) {
    const std::string& error = id.message();
    if (error.find("overlaps") != std::string::npos)
      ++stats_.refused_overlap;
    else if (error.find("brake") != std::string::npos)
      ++stats_.refused_brake;
    else
      ++stats_.refused_other;
    return false;
  }
  ++stats_.spawned;
  spawned.push_back(*id);
  return true;
}

Spawner::Near Spawner::ahead(int node, double u) const {
  const std::vector<Entry>& cars = on_[static_cast<std::size_t>(node)];
  const auto it =
      std::upper_bound(cars.begin(), cars.end(), u, [](double x, const Entry& e) { return x < e.u; });
  if (it != cars.end()) return {it->u - it->len - u, it->v, true, false, it->type};
  // On into the lane this one leads to (a dead end is a wall at the lane's end).
  const TrafficSim& sim = *sim_;
  const double rest = sim.lane_length(node) - u;
  const std::span<const int> next = sim.graph().successors(node);
  if (next.empty() || !sim.is_driving(next[0])) return {rest, 0.0, false, true, VehicleType::car};
  const std::vector<Entry>& on = on_[static_cast<std::size_t>(next[0])];
  if (on.empty()) return {rest + sim.lane_length(next[0]), 0.0, false, false, VehicleType::car};
  return {rest + on.front().u - on.front().len, on.front().v, true, false, on.front().type};
}

Spawner::Near Spawner::behind(int node, double u, double len) const {
  const std::vector<Entry>& cars = on_[static_cast<std::size_t>(node)];
  const auto it =
      std::lower_bound(cars.begin(), cars.end(), u, [](const Entry& e, double x) { return e.u < x; });
  if (it != cars.begin()) {
    const Entry& f = *std::prev(it);
    return {u - len - f.u, f.v, true, false, f.type};
  }
  const TrafficSim& sim = *sim_;
  const std::span<const int> prev = sim.graph().predecessors(node);
  // A lane where traffic enters the network: nothing comes from behind but what we spawn.
  if (prev.empty() || !sim.is_driving(prev[0])) return {u - len + options_.radius, 0.0, false, false, {}};
  const std::vector<Entry>& on = on_[static_cast<std::size_t>(prev[0])];
  if (on.empty()) return {u - len + sim.lane_length(prev[0]), 0.0, false, false, VehicleType::car};
  return {u - len + sim.lane_length(prev[0]) - on.back().u, on.back().v, true, false, on.back().type};
}

double Spawner::spawn_speed(const TrafficSim& sim, int node, double u, VehicleType type) const {
  const VehicleParams& p = sim.config().params(type);
  const double limit = sim.speed_limit(sim.position_of(node, u).road);
  const double v0 = std::min(p.idm.v0, limit);
  const Near l = ahead(node, u), f = behind(node, u, p.length);
  const VehicleParams& pf = sim.config().params(f.type);
  // The speed of the traffic around: the leader's, the follower's, between them, or free; whichever asks
  // least braking of the new car and of the car behind.
  double options[4] = {v0, l.car ? l.v : v0, f.car ? f.v : v0, 0.0};
  options[3] = 0.5 * (options[1] + options[2]);
  double best = -1.0, best_a = -1e9;
  for (double v : options) {
    v = std::clamp(v, 0.0, v0);
    const double a_new = l.car || l.wall ? idm_acceleration(p.idm, v0, v, l.gap, v - l.v) : 0.0;
    const double a_f =
        f.car ? idm_acceleration(pf.idm, std::min(pf.idm.v0, limit), f.v, f.gap, f.v - v) : 0.0;
    const double a = std::min(a_new, a_f);
    if (a > best_a) {
      best_a = a;
      best = v;
    }
  }
  if (best_a < -std::min(p.mobil.b_safe, pf.mobil.b_safe)) return -1.0;
  return best;
}

void Spawner::insert(int node, const Entry& e) {
  std::vector<Entry>& cars = on_[static_cast<std::size_t>(node)];
  cars.insert(
      std::upper_bound(cars.begin(), cars.end(), e.u, [](double x, const Entry& c) { return x < c.u; }), e);
}

void Spawner::update(TrafficSim& sim, const glm::dvec3& centre, std::vector<CarId>& spawned,
                     std::vector<CarId>& despawned) {
  const double r2 = options_.radius * options_.radius;
  const double keep = options_.radius * options_.despawn_factor;
  const double band2 = options_.spawn_band * options_.spawn_band * r2;
  // After the density was lowered, the surplus goes from beyond radius × inner_spawn too, not only from
  // the spawn band: cars that far are in or near the fog, and the nearer ones drive out in time.
  const double thin2 = options_.inner_spawn * options_.inner_spawn * r2;
  const double spacing = options_.cars_per_km_per_lane > 0.0 ? 1000.0 / options_.cars_per_km_per_lane : 0.0;
  const std::size_t nodes = first_.size() - 1;
  // Each corridor's target: its lanes' length inside the radius over the spacing.
  std::fill(group_length_.begin(), group_length_.end(), 0.0);
  std::fill(group_count_.begin(), group_count_.end(), 0);
  for (std::size_t n = 0; n < nodes; ++n) {
    const std::uint32_t b = first_[n], e = first_[n + 1];
    if (b == e) continue;
    std::size_t inside = 0;
    for (std::uint32_t i = b; i < e; ++i) inside += dist2(samples_[i], centre) <= r2 ? 1 : 0;
    group_length_[static_cast<std::size_t>(group_[n])] += static_cast<double>(inside) * sample_u_[b] * 2.0;
  }
  for (auto& cars : on_) cars.clear();
  for (auto& far : surplus_) far.clear();
  sim.cars(scratch_);
  CarState st;
  for (const CarId id : scratch_) {
    int node = -1;
    double u = 0;
    if (!sim.state(id, st) || !sim.locate(st.position, node, u)) continue;
    const double d2 = dist2(sample_at(node, u), centre);
    if (!st.external && d2 > keep * keep) {
      sim.despawn(id);
      despawned.push_back(id);
      ++stats_.despawned_far;
      continue;
    }
    on_[static_cast<std::size_t>(node)].push_back(
        {u, st.length, st.speed, id, st.type});  // released cars are obstacles too
    if (st.external || d2 > r2) continue;
    const auto g = static_cast<std::size_t>(group_[static_cast<std::size_t>(node)]);
    ++group_count_[g];
    if (d2 >= (thinning_ ? thin2 : band2))
      surplus_[g].push_back({0.0, node, {u, st.length, st.speed, id, st.type}});
  }
  for (auto& cars : on_)
    std::sort(cars.begin(), cars.end(), [](const Entry& a, const Entry& b) { return a.u < b.u; });
  auto target_of = [&](std::size_t g) {
    return spacing == 0.0 ? 0 : static_cast<int>(std::floor(group_length_[g] / spacing + 0.5));
  };
  // Corridors fed by traffic from outside the radius (or queueing at a lane end) gather more than their
  // share: the most crowded cars of the spawn band go while a corridor has more than one car too many.
  bool any_excess = false;
  if (filled_)
    for (std::size_t g = 0; g < surplus_.size(); ++g) {
      const int excess = group_count_[g] - target_of(g) - 1;
      if (excess <= 0) continue;
      any_excess = true;
      std::vector<Far>& far = surplus_[g];
      for (Far& f : far) f.room = room(f.node, f.car.u, f.car.len);
      std::sort(far.begin(), far.end(), [](const Far& a, const Far& b) { return a.room < b.room; });
      for (std::size_t k = 0; k < far.size() && static_cast<int>(k) < excess; ++k) {
        sim.despawn(far[k].car.id);
        despawned.push_back(far[k].car.id);
        ++stats_.despawned_excess;
        --group_count_[g];
        std::vector<Entry>& cars = on_[static_cast<std::size_t>(far[k].node)];
        const CarId gone = far[k].car.id;
        cars.erase(std::find_if(cars.begin(), cars.end(), [gone](const Entry& e) { return e.id == gone; }));
      }
    }
  if (!any_excess) thinning_ = false;
  if (options_.cars_per_km_per_lane <= 0.0) return;
  if (!filled_) {
    // The first fill: each lane evenly over its samples inside the radius, with a little jitter, front
    // first so that each car's speed fits the leader already there.
    for (std::size_t n = 0; n < nodes; ++n) {
      const std::uint32_t b = first_[n], e = first_[n + 1];
      if (b == e) continue;
      std::vector<std::uint32_t> inside;
      for (std::uint32_t i = b; i < e; ++i)
        if (dist2(samples_[i], centre) <= r2) inside.push_back(i);
      if (inside.empty()) continue;
      const int want = static_cast<int>(
          std::floor(static_cast<double>(inside.size()) * sample_u_[b] * 2.0 / spacing + 0.5));
      const int node = static_cast<int>(n);
      const double per = static_cast<double>(inside.size()) / std::max(want, 1);
      for (int k = want - 1; k >= 0; --k) {
        const std::uint32_t i =
            inside[std::min(inside.size() - 1, static_cast<std::size_t>((k + 0.5) * per))];
        const double u =
            std::clamp(sample_u_[i] + (next_random() - 0.5) * 0.25 * spacing, 0.0, sim.lane_length(node));
        const VehicleType type = pick_type(next_random());
        try_spawn(sim, node, u, type, kMatchTraffic, spawned);
      }
    }
    filled_ = true;
    return;
  }
  // Refills: per corridor short of its target, into the widest gaps of the spawn band (the outer ring of
  // the radius, ahead and behind), so that new cars appear far away and the car behind need not brake.
  const double len_max = std::max({sim.config().car.length, sim.config().van.length,
                                   options_.truck_fraction > 0.0 ? sim.config().truck.length : 0.0});
  const double min_room = 0.5 * (spacing - len_max);
  const double inner2 = options_.inner_spawn * options_.inner_spawn * r2;
  for (std::size_t g = 0; g < candidates_.size(); ++g) candidates_[g].clear();
  std::vector<bool> wanted(candidates_.size());
  for (std::size_t g = 0; g < candidates_.size(); ++g) wanted[g] = group_count_[g] < target_of(g);
  for (std::size_t n = 0; n < nodes; ++n) {
    const std::uint32_t b = first_[n], e = first_[n + 1];
    if (b == e || !wanted[static_cast<std::size_t>(group_[n])]) continue;
    for (std::uint32_t i = b; i < e; ++i) {
      const double d2 = dist2(samples_[i], centre);
      if (d2 <= r2)
        candidates_[static_cast<std::size_t>(group_[n])].push_back(
            {static_cast<int>(n), sample_u_[i], d2, 0.0});
    }
  }
  for (std::size_t g = 0; g < candidates_.size(); ++g) {
    std::vector<Candidate>& cand = candidates_[g];
    if (cand.empty()) continue;
    // No nearer than the inner spawn radius, unless the corridor lies wholly inside it (a short town
    // street).
    if (std::any_of(cand.begin(), cand.end(), [inner2](const Candidate& c) { return c.d2 >= inner2; }))
      cand.erase(
          std::remove_if(cand.begin(), cand.end(), [inner2](const Candidate& c) { return c.d2 < inner2; }),
          cand.end());
    int lanes = 0;
    for (std::size_t k = 0; k < cand.size(); ++k) lanes += k == 0 || cand[k].node != cand[k - 1].node ? 1 : 0;
    const int deficit = std::min(target_of(g) - group_count_[g], options_.max_spawns_per_lane * lanes);
    auto rescore = [&](int node) {
      for (Candidate& c : cand)
        if (c.room >= 0.0 && (node < 0 || c.node == node)) c.room = room(c.node, c.u, len_max);
    };
    rescore(-1);
    for (int k = 0, tries = 0; k < deficit && tries < 3 * deficit + 3; ++tries) {
      // The widest gap of the band; where the band has no gap wide enough, the widest one nearer in.
      Candidate* best = nullptr;
      auto better = [&](const Candidate& a, const Candidate& b) {
        const bool a_ok = a.room >= min_room, b_ok = b.room >= min_room;
        if (a_ok != b_ok) return a_ok;
        const bool a_band = a.d2 >= band2, b_band = b.d2 >= band2;
        if (a_ok && a_band != b_band) return a_band;
        return a.room > b.room || (a.room == b.room && a.d2 > b.d2);
      };
      for (Candidate& c : cand)
        if (!best || better(c, *best)) best = &c;
      if (!best || best->room < min_room) break;
      // Towards the middle of the gap, within the sample's stretch of lane.
      const VehicleType type = pick_type(next_random());
      const VehicleParams& p = sim.config().params(type);
      const int node = best->node;
      const double step = sample_u_[first_[static_cast<std::size_t>(node)]] * 2.0;
      const double shift = 0.5 * (ahead(node, best->u).gap - behind(node, best->u, p.length).gap);
      const double u =
          std::clamp(best->u + std::clamp(shift, -0.5 * step, 0.5 * step), 0.0, sim.lane_length(node));
      const double speed = spawn_speed(sim, node, u, type);
      const std::size_t before = spawned.size();
      if (speed >= 0.0 && try_spawn(sim, node, u, type, speed, spawned)) {
        ++k;
        ++group_count_[g];
        insert(node, {u, p.length, speed, spawned[before], type});
        rescore(node);
        // Gaps across a lane's end changed too.
        for (const int m : sim.graph().successors(node)) rescore(m);
        for (const int m : sim.graph().predecessors(node)) rescore(m);
      } else {
        if (speed < 0.0) ++stats_.refused_brake;
        best->room = -1.0;
      }
    }
  }
}

void Spawner::set_cars_per_km_per_lane(double density) {
  const double d = std::isfinite(density) ? std::clamp(density, 0.0, 200.0) : 0.0;
  thinning_ = thinning_ || d < options_.cars_per_km_per_lane;
  options_.cars_per_km_per_lane = d;
}

}  // namespace cw::traffic
