// Road benchmarks: loading highway.xodr and building all its meshes (< 2 s), and one
// projection query (< 2 µs). Run with `make bench BENCH=road`; medians of repetitions.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/scene_tiles.hpp"
#include "clearway/road/xodr.hpp"

using namespace cw::road;

namespace {

const std::string kAssets = CW_ROAD_ASSETS;

RoadNetwork load(const std::string& name) {
  RoadNetwork net;
  if (cw::Status st = load_xodr(kAssets + "/" + name, net); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
  }
  return net;
}

// Load highway.xodr, then road surface, guardrails and terrain, cut into 128 m tiles.
void BM_HighwayLoadAndMesh(benchmark::State& state) {
  std::size_t tris = 0, tiles = 0;
  for (auto _ : state) {
    const RoadNetwork net = load("highway.xodr");
    const std::vector<Tile> t = build_scene_tiles(net);
    tiles = t.size();
    tris = 0;
    for (const Tile& x : t) tris += x.mesh.triangles();
    benchmark::DoNotOptimize(tris);
  }
  state.counters["tiles"] = static_cast<double>(tiles);
  state.counters["triangles"] = static_cast<double>(tris);
}
BENCHMARK(BM_HighwayLoadAndMesh)->Unit(benchmark::kMillisecond)->Iterations(3);

// Projection of random points on the road surface (x, y, z) back to (road, s, t).
void project_bench(benchmark::State& state, const char* file) {
  const RoadNetwork net = load(file);
  const RoadLocator loc(net);
  std::mt19937 rng(5);
  std::vector<glm::dvec3> pts;
  for (int i = 0; i < 4096; ++i) {
    const Road& r = net.roads[rng() % net.roads.size()];
    const double s = r.length * (rng() % 100000) / 100000.0;
    double t0 = 0, t1 = 0;
    road_extent(r, s, t0, t1);
    pts.push_back(pose_at(r, s, t0 + (t1 - t0) * (rng() % 1000) / 1000.0).position);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const glm::dvec3& p = pts[i++ & 4095];
    RoadCoord c;
    benchmark::DoNotOptimize(loc.project(p.x, p.y, p.z, c));
    benchmark::DoNotOptimize(c);
  }
}
void BM_ProjectHighway(benchmark::State& state) {
  project_bench(state, "highway.xodr");
}
void BM_ProjectHills(benchmark::State& state) {
  project_bench(state, "hills.xodr");
}
void BM_ProjectTown(benchmark::State& state) {
  project_bench(state, "town.xodr");
}
BENCHMARK(BM_ProjectHighway)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ProjectHills)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ProjectTown)->Unit(benchmark::kNanosecond);

void BM_PoseAt(benchmark::State& state) {
  const RoadNetwork net = load("hills.xodr");
  const Road& r = net.roads[0];
  double s = 0;
  for (auto _ : state) {
    s += 7.31;
    if (s > r.length) s -= r.length;
    benchmark::DoNotOptimize(pose_at(r, s, -1.5));
  }
}
BENCHMARK(BM_PoseAt)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
