// The culling benchmark's runs and what is made of them: each run's summary (frame-time quantiles, the
// culler's counts, the error against the reference frame), the CSV and JSON files, the printed table, and
// the plots (bench_culling.hpp says what the benchmark measures).
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "clearway/game/bench_culling.hpp"
#include "clearway/game/bench_targets.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/visibility/algorithm.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game::bench {

// One run of the plan: an algorithm (and for adaptive its level, look-ahead and budget) at one speed in
// one round, and the metrics of each of its frames.
struct Run {
  visibility::Algorithm algorithm;
  int level = 0;  // adaptive only; 0 = not applicable
  bool lookahead = false;
  double budget_ms = -1.0;
  double speed_kmh = 0.0;
  int round = 0;        // 0-based; --repeat runs the plan once per round
  bool primary = true;  // stands for its algorithm in the targets (adaptive: the first level, no budget)
  int oracle_px = 0;    // oracle only: objects of at most this many pixels are left out
  std::vector<visibility::FrameMetrics> frames;
  std::string label() const {
    std::string s = visibility::to_string(algorithm);
    if (algorithm == visibility::Algorithm::adaptive) {
      s += " L" + std::to_string(level);
      if (!lookahead) s += " no-la";
      if (budget_ms > 0) {
        char b[32];
        std::snprintf(b, sizeof b, " %.1fms", budget_ms);
        s += b;
      }
    }
    if (algorithm == visibility::Algorithm::oracle && oracle_px > 0)
      s += " >" + std::to_string(oracle_px) + "px";
    return s;
  }
};

// Mean, 95th percentile and maximum over the frames of one metric (for SSIM, where low is bad: mean,
// 5th percentile and minimum, in the same three fields).
struct Spread {
  double mean = 0, p95 = 0, max = 0;
};

struct Summary {
  double frame_mean = 0, frame_p50 = 0, frame_p95 = 0, frame_max = 0;
  double cull = 0, wait = 0, depth = 0, gpu = -1, queries = 0, rendered = 0, triangles = 0, visible = 0;
  double rendered_cars = 0, visible_cars = 0;
  Spread pixel, id, mae, ssim, popping_events, popping_pixels;  // ssim: mean, p5, min
  std::uint64_t popping_events_total = 0, popping_pixels_total = 0;
  std::size_t truth_frames = 0;
};

Summary summarise(const Run& r);

// The CSV, JSON and markdown files of the benchmark in o.out, and the verdict on the targets.
void write_outputs(const BenchCullingOptions& o, const SceneDesc& desc, const std::string& gl_renderer,
                   const std::vector<Run>& runs, const std::vector<Summary>& sums,
                   const std::vector<TargetRow>& targets);
void print_table(const std::vector<Run>& runs, const std::vector<Summary>& sums, int rounds);
void write_plots(const BenchCullingOptions& o, const SceneDesc& desc, std::span<const Run> runs,
                 std::span<const Summary> sums);

}  // namespace cw::game::bench
