#include "clearway/traffic/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "clearway/platform/workers.hpp"
#include "clearway/road/lane_graph.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/traffic/ring.hpp"
#include "clearway/traffic/simulation.hpp"

namespace cw::traffic {

namespace {

constexpr double kDt = 1.0 / 120;
constexpr int kLanes = 3;
constexpr double kDensity = 20.0;  // cars per km per lane

struct Ring {
  road::RoadNetwork net;
  std::unique_ptr<road::LaneGraph> graph;
  std::unique_ptr<TrafficSim> sim;
  double length = 0;
};

Status make_ring(int cars, double density, std::uint64_t seed, Ring& r) {
  const int per_lane = (cars + kLanes - 1) / kLanes;
  r.length = per_lane / density * 1000.0;
  if (Status st = road::parse_xodr(make_ring_xodr(r.length, kLanes), "ring.xodr", r.net); !st) return st;
  r.graph = std::make_unique<road::LaneGraph>(r.net);
  TrafficConfig c;
  c.seed = seed;
  Result<std::unique_ptr<TrafficSim>> sim = TrafficSim::create(r.net, *r.graph, c);
  if (!sim) return sim.status();
  r.sim = std::move(*sim);
  std::uint64_t x = seed;
  auto rnd = [&x] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  int placed = 0;
  for (int l = 1; l <= kLanes; ++l) {
    for (int i = 0; i < per_lane && placed < cars; ++i, ++placed) {
      const double at = (i + 0.3 * rnd()) * r.length / per_lane;
      const int road = at < 0.5 * r.length ? 0 : 1;
      const double s = road == 0 ? at : at - 0.5 * r.length;
      const VehicleType t = rnd() < 0.3 ? VehicleType::van : VehicleType::car;
      if (const Result<CarId> id = r.sim->spawn(road::LanePosition{road, 0, -l, s}, t, 20.0); !id)
        return id.status();
    }
  }
  return Status::ok();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int run_bench(const BenchOptions& options, std::ostream& out) {
  const std::string& dir = options.out_dir;
  const std::vector<int>& sizes = options.sizes;
  const long steps = options.steps, hour_seconds = options.hour_seconds, hour_cars = options.hour_cars;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string csv_path = (std::filesystem::path(dir) / "traffic.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) {
    out << "bench traffic: cannot write " << csv_path << "\n";
    return 2;
  }
  csv << "kind,cars,lanes,ring_km,steps,median_step_ms,us_per_car,vehicle_updates_per_s,median_pose_ms,"
         "lane_changes_per_car_min,collisions,nans,mean_speed_kmh,flow_veh_per_h_per_lane,pose_threads,"
         "median_pose_threads_ms,step_plus_poses_ms,median_step_threads_ms\n";

  platform::Workers workers(options.threads);
  out << "traffic: " << kLanes << "-lane ring, " << kDensity << " cars/km/lane, 30% vans, dt = 1/120 s, "
      << steps << " steps per size; the step and the poses each timed on 1 and on " << workers.threads()
      << " threads\n";
  char head[320];
  std::snprintf(head, sizeof head,
                "        | step ms on          |  updates/s | poses ms on         | step + poses |\n"
                "   cars | 1 thread | %2u thr.  | (1 thread) | 1 thread | %2u thr.  | on %2u thr.  | "
                "SUMO 1.15 ref. (IDM, 3-lane ring)\n",
                workers.threads(), workers.threads(), workers.threads());
  out << head;
  out << "--------+----------+----------+------------+----------+----------+--------------+"
         "----------------------------------\n";
  for (const int n : sizes) {
    Ring r;
    if (Status st = make_ring(n, kDensity, 1, r); !st) {
      out << "bench traffic: " << st.message() << "\n";
      return 2;
    }
    for (int i = 0; i < 240; ++i) r.sim->step(kDt);  // 2 s to settle lane lists and lane changes
    const std::uint64_t changes0 = r.sim->lane_changes();
    std::vector<double> times, times_n, pose_times, pose_times_n;
    times_n.reserve(static_cast<std::size_t>(steps));
    std::vector<CarId> ids;
    r.sim->cars(ids);
    // The poses go where the traffic system puts them in the game, one target per car (here a plain
    // array instead of the cars' Transforms), on one thread and then on `workers`.
    std::vector<CarPose> poses(ids.size());
    std::vector<PoseTarget> targets(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k)
      targets[k] = {ids[k], &poses[k].position, &poses[k].rotation};
    auto time_poses = [&](platform::Workers* w) {
      const auto p0 = std::chrono::steady_clock::now();
      r.sim->write_poses(targets, w);
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - p0).count();
    };
    double sink = 0;
    for (long i = 0; i < steps; ++i) {
      // As in the game, the step and the poses run on the workers; every fifth step the step runs on
      // one thread instead, and the poses are also timed on one thread, first. Either way the step
      // gives the same bits, so the cars drive as they would on any number of threads.
      const bool one = i % 5 == 0;
      const auto t0 = std::chrono::steady_clock::now();
      r.sim->step(kDt, one ? nullptr : &workers);
      const auto t1 = std::chrono::steady_clock::now();
      (one ? times : times_n).push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      if (one) {
        pose_times.push_back(time_poses(nullptr));
        sink += poses.back().position.x;
      }
      pose_times_n.push_back(time_poses(&workers));
      sink += poses.front().position.x;
    }
    const double ms = median(times), ms_n = median(times_n), pose_ms = median(pose_times),
                 pose_n_ms = median(pose_times_n);
    const double us_car = ms * 1000.0 / n;
    const double ups = n / (ms / 1000.0);
    const double changes_per_car_min =
        static_cast<double>(r.sim->lane_changes() - changes0) / n / (static_cast<double>(steps) * kDt / 60.0);
    // What the game's traffic system spends per step: the step and the poses, both on the workers.
    const double total_ms = ms_n + pose_n_ms;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%7d | %8.3f | %8.3f | %10.3g | %8.3f | %8.3f | %12.3f | 2.5-7 us/car, 1.5e5-4e5 upd/s%s\n",
                  n, ms, ms_n, ups, pose_ms, pose_n_ms, total_ms, sink == 12345.678 ? " " : "");
    out << line;
    std::snprintf(line, sizeof line, "step,%d,%d,%.3f,%ld,%.5f,%.5f,%.6g,%.5f,%.4f,,,,,%u,%.5f,%.5f,%.5f\n",
                  n, kLanes, r.length / 1000.0, steps, ms, us_car, ups, pose_ms, changes_per_car_min,
                  workers.threads(), pose_n_ms, total_ms, ms_n);
    csv << line;
    if (n == 10000) out << "        target for 10,000 cars: step <= 2 ms; step + poses <= 0.5 ms\n";
  }

  // The long run: collisions (bumper gap < 0 between AI cars in one lane) and NaNs, every step.
  {
    Ring r;
    if (Status st = make_ring(static_cast<int>(hour_cars), kDensity, 7, r); !st) {
      out << "bench traffic: " << st.message() << "\n";
      return 2;
    }
    std::vector<CarId> ids;
    r.sim->cars(ids);
    std::size_t collisions = 0, nan_steps = 0;
    double speed_sum = 0;
    long samples = 0;
    const long total = static_cast<long>(static_cast<double>(hour_seconds) / kDt);
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < total; ++i) {
      r.sim->step(kDt, &workers);
      collisions += r.sim->count_collisions();
      if (r.sim->has_nan()) ++nan_steps;
      if (i % 120 == 0) {  // once per simulated second
        CarState st;
        double sum = 0;
        for (const CarId id : ids)
          if (r.sim->state(id, st)) sum += st.speed;
        speed_sum += sum / static_cast<double>(ids.size());
        ++samples;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double mean_kmh = speed_sum / std::max<long>(samples, 1) * 3.6;
    const double density = static_cast<double>(ids.size()) / kLanes / (r.length / 1000.0);
    const double flow = density * mean_kmh;  // q = k·v, vehicles per hour per lane
    char line[384];
    std::snprintf(
        line, sizeof line,
        "\nlong run: %zu cars, %ld simulated s (%ld steps) in %.1f s wall: collisions %zu, NaN steps "
        "%zu, mean speed %.1f km/h, density %.1f cars/km/lane, flow %.0f veh/h/lane, lane changes "
        "%llu\n",
        ids.size(), hour_seconds, total, wall, collisions, nan_steps, mean_kmh, density, flow,
        static_cast<unsigned long long>(r.sim->lane_changes()));
    out << line;
    std::snprintf(line, sizeof line, "long_run,%zu,%d,%.3f,%ld,,,,,,%zu,%zu,%.3f,%.1f,,,,\n", ids.size(),
                  kLanes, r.length / 1000.0, total, collisions, nan_steps, mean_kmh, flow);
    csv << line;
    out << "wrote " << csv_path << "\n";
    return collisions == 0 && nan_steps == 0 ? 0 : 1;
  }
}

}  // namespace cw::traffic
