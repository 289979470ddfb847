// ECS micro-benchmarks, reported in ns per entity (the targets: two-component view ≤ 2 ns,
// add+remove ≤ 20 ns, create-with-two-components-then-destroy ≤ 50 ns on the 2-core CI machine).
// Run with `make bench`. Not part of make test: timings on shared machines are noisy.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/platform/malloc_tuning.hpp"

using namespace cw::ecs;

namespace {
struct Position {
  float x, y, z;
};
struct Velocity {
  float x, y, z;
};
struct Mass {
  float kg;
};
struct Tag {};

constexpr std::uint32_t kViewEntities = 1'000'000;

void fill(World& w, std::uint32_t n, bool third) {
  w.reserve<Position>(n);
  w.reserve<Velocity>(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Entity e = w.create();
    w.add<Position>(e, 0.0f, 0.0f, 0.0f);
    w.add<Velocity>(e, 1.0f, 2.0f, 3.0f);
    if (third) w.add<Mass>(e, 1.0f);
  }
}

void per_entity(benchmark::State& state, std::uint64_t entities) {
  state.counters["ns_per_entity"] =
      benchmark::Counter(static_cast<double>(state.iterations() * entities),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The baseline: a plain loop over two arrays.
void BM_plain_arrays(benchmark::State& state) {
  std::vector<Position> p(kViewEntities, Position{0, 0, 0});
  std::vector<Velocity> v(kViewEntities, Velocity{1, 2, 3});
  for (auto _ : state) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i].x += v[i].x;
      p[i].y += v[i].y;
      p[i].z += v[i].z;
    }
    benchmark::DoNotOptimize(p.data());
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

// Two-component view over pools in the default layout: walk the smaller, probe the other.
void BM_view2_probed(benchmark::State& state) {
  World w;
  fill(w, kViewEntities, false);
  for (auto _ : state) {
    w.view<Position, Velocity>().each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

// The same view after the second pool was refilled in a shuffled order, so every probe goes through the
// sparse pages (the honest cost of an unaligned view).
void BM_view2_unaligned(benchmark::State& state) {
  World w;
  fill(w, kViewEntities, false);
  std::vector<Entity> es;
  w.view<Velocity>().each([&es](Entity e, Velocity&) { es.push_back(e); });
  std::mt19937 rng(1);
  std::shuffle(es.begin(), es.end(), rng);
  for (Entity e : es) (void)w.remove<Velocity>(e);
  for (Entity e : es) w.add<Velocity>(e, 1.0f, 2.0f, 3.0f);
  for (auto _ : state) {
    w.view<Position, Velocity>().each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

// Two-component view over a group: aligned pools, a linear walk.
void BM_view2_grouped(benchmark::State& state) {
  World w;
  (void)w.group<Position, Velocity>();
  fill(w, kViewEntities, false);
  for (auto _ : state) {
    w.view<Position, Velocity>().each([](Position& p, const Velocity& v) {
      p.x += v.x;
      p.y += v.y;
      p.z += v.z;
    });
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

void BM_view3_probed(benchmark::State& state) {
  World w;
  fill(w, kViewEntities, true);
  for (auto _ : state) {
    w.view<Position, Velocity, Mass>().each([](Position& p, const Velocity& v, const Mass& m) {
      p.x += v.x * m.kg;
      p.y += v.y * m.kg;
      p.z += v.z * m.kg;
    });
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

void BM_view3_grouped(benchmark::State& state) {
  World w;
  (void)w.group<Position, Velocity, Mass>();
  fill(w, kViewEntities, true);
  for (auto _ : state) {
    w.view<Position, Velocity, Mass>().each([](Position& p, const Velocity& v, const Mass& m) {
      p.x += v.x * m.kg;
      p.y += v.y * m.kg;
      p.z += v.z * m.kg;
    });
    benchmark::ClobberMemory();
  }
  per_entity(state, kViewEntities);
}

// Adding and then removing a tag component on 100,000 existing entities.
void BM_add_remove_tag(benchmark::State& state) {
  constexpr std::uint32_t n = 100'000;
  World w;
  std::vector<Entity> es;
  for (std::uint32_t i = 0; i < n; ++i) es.push_back(w.create());
  for (auto _ : state) {
    for (Entity e : es) w.add<Tag>(e);
    for (Entity e : es) (void)w.remove<Tag>(e);
  }
  per_entity(state, n);
}

// Adding and removing a data component on 100,000 entities.
void BM_add_remove_component(benchmark::State& state) {
  constexpr std::uint32_t n = 100'000;
  World w;
  std::vector<Entity> es;
  for (std::uint32_t i = 0; i < n; ++i) es.push_back(w.create());
  for (auto _ : state) {
    for (Entity e : es) w.add<Velocity>(e, 1.0f, 2.0f, 3.0f);
    for (Entity e : es) (void)w.remove<Velocity>(e);
  }
  per_entity(state, n);
}

// Churn: create an entity with two components, later destroy it; the World is reused.
void BM_churn_create2_destroy(benchmark::State& state) {
  constexpr std::uint32_t n = 100'000;
  World w;
  std::vector<Entity> es(n);
  for (auto _ : state) {
    for (std::uint32_t i = 0; i < n; ++i) {
      es[i] = w.create();
      w.add<Position>(es[i], 0.0f, 0.0f, 0.0f);
      w.add<Velocity>(es[i], 1.0f, 2.0f, 3.0f);
    }
    for (Entity e : es) (void)w.destroy(e);
  }
  per_entity(state, n);
}

}  // namespace

BENCHMARK(BM_plain_arrays)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view2_probed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view2_unaligned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view2_grouped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view3_probed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_view3_grouped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_add_remove_tag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_add_remove_component)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_churn_create2_destroy)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  cw::apply_malloc_tuning();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
