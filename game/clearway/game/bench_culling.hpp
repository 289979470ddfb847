// `clearway bench culling`: run time against error for every visibility algorithm on one deterministic
// drive. Each (algorithm, parameters, speed) run rebuilds the scene from the same seed and
// drives the same frames, so frame k is the same state for every algorithm; runs are never interleaved,
// since alternating algorithms frame by frame would mix their queries in flight. The ground truth (the
// `none` frame, DESIGN.md §5) is rendered after a frame's clock has stopped.
//
// Writes DIR/results.json (one object per run, and the culling targets judged from them, bench_targets.hpp),
// DIR/frames.csv (one row per frame per run), PNG plots through gnuplot when it is installed, and prints
// a markdown table with each run's ratios to none, vfc and oracle at the same speed, then the targets
// table (bench_targets.hpp). --repeat N runs the whole plan N times, one round after another.
#pragma once

#include <string>
#include <vector>

#include "clearway/game/road_scene.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::game {

// What to run (the command line, game/cli.cpp, fills it; its --help says what each field does).
struct BenchCullingOptions {
  std::string scene = "highway";
  std::vector<visibility::Algorithm> algorithms{visibility::kAlgorithms.begin(), visibility::kAlgorithms.end()};
  std::vector<double> speeds{30, 60, 90, 120, 150};  // km/h
  int frames = 120;  // measured frames per run
  int warmup = 10;   // frames driven before measuring
  int width = 1280, height = 720;
  long long seed = -1;  // traffic seed; < 0: the scene's
  std::vector<int> levels{2};  // adaptive threshold levels, 1–4
  bool lookahead = true;
  double budget_ms = -1.0;  // > 0: adaptive also holds this frame budget
  std::vector<int> oracle_thresholds;  // px: extra oracle runs leaving out objects this small
  int truth_every = 4;
  int repeat = 1;
  std::string replay;  // a recording to drive instead of the autopilot
  std::string out = "bench_out/culling";
  bool plots = true;
  render::Shading shading = render::Shading::per_vertex;
};

// Runs the plan. Returns the process exit status.
int run_bench_culling(const BenchCullingOptions& options);

// The scene options of one benchmark drive: the autopilot at exactly `speed_kmh` through traffic seeded
// with `seed`, passing through slower cars (the thesis's camera paths need a drive of known length).
RoadSceneOptions bench_drive_options(double speed_kmh, long long seed);

}  // namespace cw::game
