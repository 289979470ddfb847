// Spatial hierarchy benchmarks, run with `make bench BENCH=spatial`; not part of make test.
// Targets on the 2-core CI machine: updating 10,000 moving cars ≤ 1 ms per frame; a frustum query over
// 100,000 objects ≤ 0.5 ms; after 10 minutes of traffic (60 Hz × 600 s = 36,000 updates) the SAH cost
// of the incrementally maintained dynamic tree within 1.5× of a full binned-SAH rebuild over the same
// boxes (counter sah_ratio).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "clearway/platform/malloc_tuning.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"

using namespace cw::spatial;

namespace {

constexpr double kDt = 1.0 / 60.0;  // s

// Cars on a grid of roads: half of the roads run along x, half along y, each with lanes in both
// directions; every car keeps its lane at its own speed and re-enters at the far end of its road.
struct Traffic {
  struct Car {
    float along = 0;  // m along the road
    float speed = 0;  // m/s, signed by direction
    float cross = 0;  // m: the lane's offset across the road
    bool along_x = true;
    ProxyId id;
  };
  static constexpr float kLength = 4000.0f;  // m of road
  std::vector<Car> cars;

  Traffic(std::uint32_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    for (std::uint32_t i = 0; i < n; ++i) {
      Car c;
      const int road = static_cast<int>(i % 16);
      const int lane = static_cast<int>((i / 16) % 6);  // 3 lanes each way
      c.along_x = road < 8;
      c.cross = static_cast<float>(road % 8) * 500.0f + static_cast<float>(lane) * 3.5f;
      const float base = 22.0f + 4.0f * static_cast<float>(lane % 3);  // m/s: slow, middle, fast lane
      c.speed = (lane < 3 ? 1.0f : -1.0f) * (base + 3.0f * u(rng));
      c.along = u(rng) * kLength;
      cars.push_back(c);
    }
  }
  static Aabb box(const Car& c) {
    const float lo_a = c.along, lo_c = c.cross;
    if (c.along_x) return {{lo_a, lo_c, 0}, {lo_a + 4.6f, lo_c + 1.8f, 1.45f}};
    return {{lo_c, lo_a, 0}, {lo_c + 1.8f, lo_a + 4.6f, 1.45f}};
  }
  void step(Car& c) const {
    c.along += c.speed * static_cast<float>(kDt);
    if (c.along > kLength) c.along -= kLength;
    if (c.along < 0) c.along += kLength;
  }
  void spawn(DynamicTree& tree) {
    for (std::uint32_t i = 0; i < cars.size(); ++i) (void)tree.create_proxy(box(cars[i]), i, cars[i].id);
    tree.refit();
  }
  // One frame: move every car and update the tree. Returns the number of re-insertions.
  std::uint32_t frame(DynamicTree& tree) {
    std::uint32_t reinserts = 0;
    for (Car& c : cars) {
      step(c);
      bool r = false;
      (void)tree.move_proxy(c.id, box(c), &r);
      reinserts += r ? 1u : 0u;
    }
    tree.refit();
    return reinserts;
  }
};

// The tree's SAH cost over a full binned-SAH rebuild (StaticBvh) of the same tight boxes.
double sah_ratio_to_rebuild(const DynamicTree& tree, const Traffic& traffic) {
  std::vector<StaticObject> boxes;
  boxes.reserve(traffic.cars.size());
  for (const Traffic::Car& c : traffic.cars) boxes.push_back({tree.box(c.id.index), 0});
  StaticBvh full;
  (void)full.build(boxes);
  return tree.sah_cost() / full.sah_cost();
}

DynamicTree::Config config_for(const benchmark::State& state) {
  DynamicTree::Config c;
  c.prediction = static_cast<float>(state.range(0));
  return c;
}

void BM_update_10k_moving_cars(benchmark::State& state) {
  cw::apply_malloc_tuning();
  Traffic traffic(10'000, 1);
  DynamicTree tree(config_for(state));
  traffic.spawn(tree);
  for (int i = 0; i < 120; ++i) traffic.frame(tree);  // reach the steady state of fat boxes
  std::uint64_t reinserts = 0;
  const std::uint32_t rebuilds_before = tree.rebuilds();
  for (auto _ : state) {
    reinserts += traffic.frame(tree);
    benchmark::ClobberMemory();
  }
  state.counters["guard_rebuilds_per_1000_frames"] =
      1000.0 * (tree.rebuilds() - rebuilds_before) / static_cast<double>(state.iterations());

  state.counters["reinserts_per_frame"] =
      static_cast<double>(reinserts) / static_cast<double>(state.iterations());
  state.counters["height"] = tree.height();
  state.counters["sah_ratio"] = sah_ratio_to_rebuild(tree, traffic);
}
// The argument is DynamicTree::Config::prediction (frames of motion a fat box reaches ahead); 20 is the
// default, the others show the trade-off between re-insertions and tree quality (12 was the default
// before the quality guard).
BENCHMARK(BM_update_10k_moving_cars)
    ->Unit(benchmark::kMicrosecond)
    ->Arg(20)
    ->Arg(12)
    ->Arg(4)
    ->Arg(16)
    ->Arg(24);

// 100,000 objects: 90,000 static (terrain tiles on a 20 m grid, props beside the roads) and 10,000 cars;
// the driver's frustum: eye 1.2 m above a road, 60° vertical field of view, 16:9, 0.1 m to 1,000 m.
void BM_frustum_query_100k_objects(benchmark::State& state) {
  cw::apply_malloc_tuning();
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<StaticObject> statics;
  std::uint32_t user = 0;
  for (int gy = 0; gy < 200; ++gy) {
    for (int gx = 0; gx < 200; ++gx) {  // 40,000 tiles over 4 km × 4 km
      const float x = static_cast<float>(gx) * 20.0f, y = static_cast<float>(gy) * 20.0f;
      statics.push_back({{{x, y, -1.0f - u(rng)}, {x + 20.0f, y + 20.0f, 0.5f * u(rng)}}, user++});
    }
  }
  while (statics.size() < 90'000) {  // props: trees, signs, buildings
    const float x = u(rng) * 4000.0f, y = u(rng) * 4000.0f, s = 0.5f + 6.0f * u(rng) * u(rng);
    statics.push_back({{{x, y, 0}, {x + s, y + s, 2.0f * s}}, user++});
  }
  SceneHierarchy h;
  (void)h.build_static(statics);
  Traffic traffic(10'000, 3);
  traffic.spawn(h.dynamic());
  for (int i = 0; i < 60; ++i) traffic.frame(h.dynamic());
  h.refit();
  std::vector<std::uint32_t> out;
  out.reserve(100'000);
  const Frustum f = Frustum::perspective({1000, 1001, 1.2f}, {1, 0.15f, -0.02f}, {0, 0, 1}, 1.0471976f,
                                         16.0f / 9.0f, 0.1f, 1000.0f);
  for (auto _ : state) {
    h.query_frustum(f, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["objects"] = static_cast<double>(statics.size() + traffic.cars.size());
  state.counters["reported"] = static_cast<double>(out.size());
}
BENCHMARK(BM_frustum_query_100k_objects)->Unit(benchmark::kMicrosecond);

// The same scene with the driver's camera moving along the road, 0.45 m (27 m/s at 60 Hz) and 0.1° of
// yaw per query, without (0) and with (1) plane coherence; counters are per query.
void BM_frustum_query_moving_camera(benchmark::State& state) {
  cw::apply_malloc_tuning();
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<StaticObject> statics;
  std::uint32_t user = 0;
  for (int gy = 0; gy < 200; ++gy) {
    for (int gx = 0; gx < 200; ++gx) {
      const float x = static_cast<float>(gx) * 20.0f, y = static_cast<float>(gy) * 20.0f;
      statics.push_back({{{x, y, -1.0f - u(rng)}, {x + 20.0f, y + 20.0f, 0.5f * u(rng)}}, user++});
    }
  }
  while (statics.size() < 90'000) {
    const float x = u(rng) * 4000.0f, y = u(rng) * 4000.0f, s = 0.5f + 6.0f * u(rng) * u(rng);
    statics.push_back({{{x, y, 0}, {x + s, y + s, 2.0f * s}}, user++});
  }
  SceneHierarchy h;
  (void)h.build_static(statics);
  Traffic traffic(10'000, 3);
  traffic.spawn(h.dynamic());
  for (int i = 0; i < 60; ++i) traffic.frame(h.dynamic());
  h.refit();
  std::vector<std::uint32_t> out;
  out.reserve(100'000);
  std::vector<std::uint8_t> last_plane(h.node_capacity(), 0xFF);
  FrustumOptions options;
  FrustumStats stats;
  options.stats = &stats;
  if (state.range(0) != 0) options.last_plane = last_plane;
  std::uint64_t queries = 0, reported = 0;
  for (auto _ : state) {
    const float step = static_cast<float>(queries % 4000);
    const float yaw = 0.15f + 0.0017453f * static_cast<float>(queries % 200);  // rad
    const Frustum f = Frustum::perspective({200.0f + 0.45f * step, 1001, 1.2f}, {1, yaw, -0.02f}, {0, 0, 1},
                                           1.0471976f, 16.0f / 9.0f, 0.1f, 1000.0f);
    h.query_frustum(f, out, options);
    benchmark::DoNotOptimize(out.data());
    ++queries;
    reported += out.size();
  }
  const double q = static_cast<double>(queries);
  state.counters["plane_tests"] = static_cast<double>(stats.plane_tests) / q;
  state.counters["nodes_visited"] = static_cast<double>(stats.nodes_visited) / q;
  state.counters["reported"] = static_cast<double>(reported) / q;
}
BENCHMARK(BM_frustum_query_moving_camera)
    ->Unit(benchmark::kMicrosecond)
    ->ArgName("coherence")
    ->Arg(0)
    ->Arg(1);

// Ten minutes of traffic with 1,000 cars, then the SAH cost of the maintained tree against a full
// rebuild (binned SAH, StaticBvh) over the very same tight boxes, at every one-minute checkpoint; the
// worst checkpoint is what the 1.5× bound is about. Arguments: prediction, traffic seed.
void BM_tree_quality_after_10_minutes(benchmark::State& state) {
  cw::apply_malloc_tuning();
  double ratio = 0, worst = 0, incremental = 0, rebuilt = 0;
  std::uint32_t rebuilds = 0;
  for (auto _ : state) {
    Traffic traffic(1'000, static_cast<std::uint32_t>(state.range(1)));
    DynamicTree tree(config_for(state));
    traffic.spawn(tree);
    worst = 0;
    const std::uint32_t rebuilds_at_spawn = tree.rebuilds();
    for (int frame = 1; frame <= 36'000; ++frame) {
      traffic.frame(tree);
      if (frame % 3600 == 0) {
        ratio = sah_ratio_to_rebuild(tree, traffic);
        incremental = tree.sah_cost();
        rebuilt = incremental / ratio;
        worst = ratio > worst ? ratio : worst;
      }
    }
    rebuilds = tree.rebuilds() - rebuilds_at_spawn;
  }
  state.counters["sah_ratio"] = ratio;
  state.counters["sah_ratio_worst_minute"] = worst;
  state.counters["sah_incremental"] = incremental;
  state.counters["sah_rebuild"] = rebuilt;
  state.counters["guard_rebuilds"] = rebuilds;  // in the 36,000 frames after the spawn
}
BENCHMARK(BM_tree_quality_after_10_minutes)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->ArgNames({"prediction", "seed"})
    ->Args({20, 4})
    ->Args({20, 5})
    ->Args({20, 6})
    ->Args({12, 4})
    ->Args({12, 5})
    ->Args({12, 6});

// The quality guard's cost: DynamicTree::rebuild() of 10,000 cars in traffic, and the SAH cost of its
// AVL-constrained binned-SAH tree against StaticBvh's unconstrained one over the same boxes.
void BM_rebuild_10k_cars(benchmark::State& state) {
  cw::apply_malloc_tuning();
  Traffic traffic(10'000, 1);
  DynamicTree tree;
  traffic.spawn(tree);
  for (int i = 0; i < 120; ++i) traffic.frame(tree);
  for (auto _ : state) {
    tree.rebuild();
    benchmark::ClobberMemory();
  }
  state.counters["sah_ratio"] = sah_ratio_to_rebuild(tree, traffic);
  state.counters["height"] = tree.height();
}
BENCHMARK(BM_rebuild_10k_cars)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
