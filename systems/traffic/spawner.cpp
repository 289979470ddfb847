#include "traffic/spawner.hpp"

#include <algorithm>
#include <cmath>

#include "road/query.hpp"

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

bool validate(const DensityOptions& o, std::string& error) {
  const bool ok = std::isfinite(o.cars_per_km_per_lane) && o.cars_per_km_per_lane >= 0.0 &&
                  o.cars_per_km_per_lane <= 200.0 && std::isfinite(o.van_fraction) && o.van_fraction >= 0.0 &&
                  o.van_fraction <= 1.0 && std::isfinite(o.radius) && o.radius > 0.0 &&
                  std::isfinite(o.despawn_factor) && o.despawn_factor >= 1.0 && std::isfinite(o.spawn_band) &&
                  o.spawn_band >= 0.0 && o.spawn_band < 1.0 && o.max_spawns_per_lane > 0 &&
                  std::isfinite(o.sample_step) && o.sample_step > 0.0;
  if (!ok)
    error =
        "traffic density: expected 0 <= cars_per_km_per_lane <= 200, 0 <= van_fraction <= 1, radius > 0, "
        "despawn_factor >= 1, 0 <= spawn_band < 1, max_spawns_per_lane > 0, sample_step > 0 (all finite)";
  return ok;
}

Spawner::Spawner(const TrafficSim& sim, const DensityOptions& options)
    : options_(options), rng_(splitmix(options.seed ^ 0x737061776eull)) {
  const road::LaneGraph& g = sim.graph();
  const road::RoadNetwork& net = sim.network();
  first_.assign(g.size() + 1, 0);
  for (std::size_t n = 0; n < g.size(); ++n) {
    first_[n] = static_cast<std::uint32_t>(samples_.size());
    const int node = static_cast<int>(n);
    if (!sim.is_driving(node)) continue;
    const double length = sim.lane_length(node);
    const int count = std::max(1, static_cast<int>(std::ceil(length / options.sample_step)));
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
  counts_.assign(g.size(), 0);
  targets_.assign(g.size(), 0);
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
  const double r2 = options_.radius * options_.radius;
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
  std::vector<CarId> ids;
  sim.cars(ids);
  const double r2 = options_.radius * options_.radius;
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

bool Spawner::try_spawn(TrafficSim& sim, int node, double u, std::vector<CarId>& spawned) {
  const VehicleType type = next_random() < options_.van_fraction ? VehicleType::van : VehicleType::car;
  const VehicleParams& p = type == VehicleType::van ? sim.config().van : sim.config().car;
  // Speed from the traffic ahead (kMatchTraffic), so a gap of s0 + 1 m to either car is enough.
  std::string error;
  const CarId id = sim.spawn(sim.position_of(node, u), type, kMatchTraffic, error, p.idm.s0 + 1.0);
  if (!id.valid()) return false;
  spawned.push_back(id);
  return true;
}

void Spawner::update(TrafficSim& sim, const glm::dvec3& centre, std::vector<CarId>& spawned,
                     std::vector<CarId>& despawned) {
  const double r2 = options_.radius * options_.radius;
  const double keep = options_.radius * options_.despawn_factor;
  const double band2 = options_.spawn_band * options_.spawn_band * r2;
  std::fill(counts_.begin(), counts_.end(), 0);
  const double spacing = options_.cars_per_km_per_lane > 0.0 ? 1000.0 / options_.cars_per_km_per_lane : 0.0;
  // Each lane's target: its length inside the radius over the spacing.
  for (std::size_t n = 0; n + 1 < first_.size(); ++n) {
    const std::uint32_t b = first_[n], e = first_[n + 1];
    std::size_t inside = 0;
    for (std::uint32_t i = b; i < e; ++i) inside += dist2(samples_[i], centre) <= r2 ? 1 : 0;
    targets_[n] =
        inside == 0 || spacing == 0.0
            ? 0
            : static_cast<int>(std::floor(static_cast<double>(inside) * sample_u_[b] * 2.0 / spacing + 0.5));
  }
  sim.cars(scratch_);
  far_.clear();
  CarState st;
  for (const CarId id : scratch_) {
    int node = -1;
    double u = 0;
    if (!sim.state(id, st) || st.external || !sim.locate(st.position, node, u)) continue;
    const double d2 = dist2(sample_at(node, u), centre);
    if (d2 > keep * keep) {
      sim.despawn(id);
      despawned.push_back(id);
    } else if (d2 <= r2) {
      ++counts_[static_cast<std::size_t>(node)];
      if (d2 >= band2) far_.push_back({node, id});
    }
  }
  // Lanes fed by other lanes (traffic flowing in from behind the player) gather more than their share:
  // cars beyond the spawn band go while a lane has more than one car too many.
  for (const auto& [node, id] : far_) {
    int& have = counts_[static_cast<std::size_t>(node)];
    if (have > targets_[static_cast<std::size_t>(node)] + 1 && filled_) {
      sim.despawn(id);
      despawned.push_back(id);
      --have;
    }
  }
  if (options_.cars_per_km_per_lane <= 0.0) return;
  for (std::size_t n = 0; n + 1 < first_.size(); ++n) {
    const std::uint32_t b = first_[n], e = first_[n + 1];
    if (b == e) continue;
    const double step = sample_u_[b] * 2.0;
    band_.clear();
    std::size_t inside = 0;
    for (std::uint32_t i = b; i < e; ++i) {
      const double d2 = dist2(samples_[i], centre);
      if (d2 > r2) continue;
      ++inside;
      if (!filled_ || d2 >= band2) band_.push_back(i);
    }
    if (inside == 0) continue;
    // Lanes wholly inside the band's inner circle (short town streets) may take cars anywhere inside.
    if (band_.empty())
      for (std::uint32_t i = b; i < e; ++i)
        if (dist2(samples_[i], centre) <= r2) band_.push_back(i);
    int deficit = targets_[n] - counts_[n];
    if (filled_) deficit = std::min(deficit, options_.max_spawns_per_lane);
    const int node = static_cast<int>(n);
    if (!filled_) {
      // The first fill: evenly spread over the lane's samples inside the radius, with a little jitter,
      // front first so that each car's speed fits the leader already there.
      const double per = static_cast<double>(band_.size()) / std::max(deficit, 1);
      for (int k = deficit - 1; k >= 0; --k) {
        const std::uint32_t i = band_[std::min(band_.size() - 1, static_cast<std::size_t>((k + 0.5) * per))];
        const double u =
            std::clamp(sample_u_[i] + (next_random() - 0.5) * 0.25 * spacing, 0.0, sim.lane_length(node));
        try_spawn(sim, node, u, spawned);
      }
      continue;
    }
    for (int k = 0, tries = 0; k < deficit && tries < 3 * deficit + 3; ++tries) {
      const std::uint32_t i =
          band_[static_cast<std::size_t>(next_random() * static_cast<double>(band_.size()))];
      const double u = std::clamp(sample_u_[i] + (next_random() - 0.5) * step, 0.0, sim.lane_length(node));
      if (try_spawn(sim, node, u, spawned)) ++k;
    }
  }
  filled_ = true;
}

}  // namespace cw::traffic
