#include "clearway/game/bench_culling.hpp"
#include "clearway/game/bench_report.hpp"
#include "clearway/game/frame_loop.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "clearway/game/bench_targets.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/platform/json_text.hpp"
#include "clearway/platform/process.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {

using bench::print_table;
using bench::Run;
using bench::summarise;
using bench::Summary;
using bench::write_outputs;
using bench::write_plots;

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
  g_interrupted.store(true);
}

void progress(std::size_t run, std::size_t runs, const std::string& label, double speed, int frame,
              int frames) {
  static const bool tty = isatty(2) != 0;
  char at[32] = "replay";  // a replayed drive's speed is known once it has run
  if (speed >= 0.0) std::snprintf(at, sizeof at, "%.0f km/h", speed);
  if (!tty) {  // a log file gets one line per finished run
    if (frame == frames)
      std::fprintf(stderr, "[%zu/%zu] %s %s: %d frames\n", run, runs, label.c_str(), at, frames);
    return;
  }
  constexpr int kBar = 30;
  const int filled = frames > 0 ? frame * kBar / frames : kBar;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kBar, '.');
  std::fprintf(stderr, "\r[%zu/%zu] %-18s %8s [%s] %d/%d ", run, runs, label.c_str(), at, bar.c_str(), frame,
               frames);
  std::fflush(stderr);
}

}  // namespace

RoadSceneOptions bench_drive_options(double speed_kmh, long long seed) {
  RoadSceneOptions ro;
  ro.ego_speed_kmh = speed_kmh;
  ro.autopilot_ghost = true;  // the drive holds the run's speed exactly (it passes through slower cars)
  ro.traffic_seed = seed;
  return ro;
}

int run_bench_culling(const BenchCullingOptions& options) {
  BenchCullingOptions o = options;  // --replay takes the recording's scene, speed and length
  // --replay: every run drives the recorded drive (its scene, vehicle, seed and inputs) instead of the
  // autopilot; the speeds list does not apply, and each run reports the drive's mean speed.
  input::Recording recording;
  DriveSetup setup;
  if (!o.replay.empty()) {
    // The benchmark drives the recorded inputs; it checks no hash, so any build's recording serves.
    LoadDriveOptions lo;
    lo.any_build = true;
    if (Status st = load_drive(o.replay, recording, setup, lo); !st) {
      std::fprintf(stderr, "clearway bench culling: --replay: %s\n", st.message().c_str());
      return 1;
    }
    const int recorded_frames = static_cast<int>(recording.steps.size() / 2);  // two 120 Hz steps per frame
    if (recorded_frames <= o.warmup) {
      std::fprintf(
          stderr,
          "clearway bench culling: --replay: %s holds %d frames, not more than the %d warm-up frames\n",
          o.replay.c_str(), recorded_frames, o.warmup);
      return 1;
    }
    if (o.frames > recorded_frames - o.warmup) {
      std::printf("bench culling: %s holds %d frames: measuring %d per run\n", o.replay.c_str(),
                  recorded_frames, recorded_frames - o.warmup);
      o.frames = recorded_frames - o.warmup;
    }
    o.scene = setup.scene;
    o.speeds = {-1.0};
  }
  SceneDesc desc;
  if (Status st = resolve_scene(o.scene, desc); !st) {
    std::fprintf(stderr, "clearway bench culling: %s\n", st.message().c_str());
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    std::fprintf(stderr, "clearway bench culling: cannot create '%s': %s\n", o.out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  gfx::ContextDesc cd;
  cd.width = o.width;
  cd.height = o.height;
  cd.headless = true;
  auto made = gfx::GlContext::create(cd);
  if (!made) {
    std::fprintf(stderr, "clearway bench culling: %s\n", made.message().c_str());
    return 1;
  }
  const std::unique_ptr<gfx::GlContext> gl = std::move(*made);
  std::printf(
      "bench culling: scene %s, %dx%d, %d frames (+%d warm-up) per run, %s lighting, GL renderer: %s\n",
      desc.name.c_str(), o.width, o.height, o.frames, o.warmup, render::to_string(o.shading),
      gl->renderer().c_str());

  // Rounds outermost, so that a slow spell of the machine falls on every algorithm of one round alike
  // rather than on all rounds of one algorithm.
  std::vector<Run> plan;
  for (int round = 0; round < o.repeat; ++round) {
    for (double speed : o.speeds) {
      for (visibility::Algorithm a : o.algorithms) {
        if (a != visibility::Algorithm::adaptive) {
          plan.push_back(Run{a, 0, false, -1.0, speed, round, true, 0, {}});
          if (a == visibility::Algorithm::oracle)
            for (int px : o.oracle_thresholds) plan.push_back(Run{a, 0, false, -1.0, speed, round, false, px, {}});
          continue;
        }
        for (int level : o.levels)
          plan.push_back(Run{a, level, o.lookahead, -1.0, speed, round, level == o.levels.front(), 0, {}});
        if (o.budget_ms > 0)
          plan.push_back(Run{a, o.levels.front(), o.lookahead, o.budget_ms, speed, round, false, 0, {}});
      }
    }
  }
  std::signal(SIGINT, on_sigint);
  std::vector<Run> done;
  for (std::size_t ri = 0; ri < plan.size() && !g_interrupted.load(); ++ri) {
    Run run = plan[ri];
    RoadSceneOptions ro = recording.steps.empty() ? bench_drive_options(run.speed_kmh, o.seed) : setup.scene_options();
    ro.algorithm = run.algorithm;
    Result<std::unique_ptr<RoadScene>> built = RoadScene::create(*gl, desc, ro);
    if (!built) {
      std::fprintf(stderr, "\nclearway bench culling: %s\n", built.message().c_str());
      return 1;
    }
    std::unique_ptr<RoadScene> scene = std::move(*built);
    scene->set_shading(o.shading);
    DriveReplayer replayer;
    if (!recording.steps.empty()) replayer.attach(*scene, recording);
    double speed_sum = 0.0;
    visibility::CullParams& p = scene->cull_params();
    p.algorithm = run.algorithm;
    p.threshold_px = static_cast<float>(run.oracle_px);  // 0 but for the oracle's variants
    if (run.algorithm == visibility::Algorithm::adaptive) {
      p.cascade.level = run.level;
      p.lookahead.enabled = run.lookahead;
      p.budget = run.budget_ms > 0;
      if (p.budget) p.budget_config.budget_ms = run.budget_ms;
    }
    visibility::GpuTimer gpu;
    // Exact 1/60 s frames; the present is inside the frame (headless: glFinish), so the frame's
    // rasterisation is on the clock.
    FrameLoopOptions lo;
    lo.frames = o.warmup + o.frames;
    FrameHooks hooks;
    bool failed = false;
    hooks.before = [](FrameInfo&) { return !g_interrupted.load(); };
    hooks.after = [&](const FrameInfo& f) {
      const int k = static_cast<int>(f.index);
      if (k < o.warmup) {
        scene->report_frame_ms(f.frame_ms - scene->metrics().off_clock_ms);
        return true;
      }
      // Off the clock from here.
      visibility::FrameMetrics m = scene->metrics();
      m.frame_ms = f.frame_ms - m.off_clock_ms;  // the oracle's id pass is off the clock
      scene->report_frame_ms(m.frame_ms);
      m.gpu_ms = gpu.latest_ms(true);
      const int measured = k - o.warmup;
      if (measured % o.truth_every == 0) {
        if (Status st = scene->measure_truth(m); !st) {
          std::fprintf(stderr, "\nclearway bench culling: %s\n", st.message().c_str());
          failed = true;
          return false;
        }
      }
      run.frames.push_back(m);
      speed_sum += scene->ego_speed_kmh();
      if (measured % 10 == 0 || measured + 1 == o.frames)
        progress(ri + 1, plan.size(), run.label(), run.speed_kmh, measured + 1, o.frames);
      return true;
    };
    FrameLoop(lo).run(
        [&](std::int64_t ns) {
          gpu.begin();
          scene->frame(ns);
          gpu.end();
          gl->present();
        },
        hooks);
    if (failed) return 1;
    if (replayer.diverged()) {
      std::fprintf(stderr,
                   "\nclearway bench culling: --replay: %s: the drive diverged from the recording at %s\n",
                   o.replay.c_str(), replayer.divergence().c_str());
      return 1;
    }
    replayer.detach();
    // A replayed drive is reported at its mean speed, the same for every run of the one drive.
    if (!recording.steps.empty() && !run.frames.empty())
      run.speed_kmh = std::round(10.0 * speed_sum / static_cast<double>(run.frames.size())) / 10.0;
    if (!run.frames.empty()) done.push_back(std::move(run));  // an interrupted run keeps its frames
  }
  std::fprintf(stderr, "\n");
  if (g_interrupted.load())
    std::printf("bench culling: interrupted; writing the %zu run(s) measured so far\n", done.size());
  std::vector<Summary> sums;
  std::vector<TargetRun> target_runs;
  for (const Run& r : done) {
    sums.push_back(summarise(r));
    const Summary& su = sums.back();
    target_runs.push_back(TargetRun{visibility::to_string(r.algorithm), r.round, r.speed_kmh, su.frame_p50,
                                    su.frame_p95, su.pixel.mean, su.pixel.p95, su.ssim.mean, su.queries,
                                    r.primary, r.budget_ms});
  }
  const std::vector<TargetRow> targets = evaluate_targets(target_runs, o.repeat);
  write_outputs(o, desc, gl->renderer(), done, sums, targets);
  print_table(done, sums, o.repeat);
  // The targets are asked at 1280x720 of this machine's llvmpipe; at another size they are a guide only.
  std::printf(
      "\nTargets at %dx%d (asked at 1280x720 on llvmpipe). At each speed, the median over the rounds; a "
      "ratio pairs the runs of one round and speed. The verdict is on the worst speed:\n%s",
      o.width, o.height, targets_table(targets).c_str());
  std::printf(
      "(The culler's own CPU work at 5,000 objects, <= 0.5 ms, is measured by 'make bench BENCH=culling'.)\n");
  if (o.plots) {
    const auto first_round = static_cast<std::size_t>(
        std::find_if(done.begin(), done.end(), [](const Run& r) { return r.round != 0; }) - done.begin());
    write_plots(o, desc, std::span<const Run>(done).first(first_round),
                std::span<const Summary>(sums).first(first_round));
  }
  std::printf("bench culling: wrote %s/results.json and %s/frames.csv\n", o.out.c_str(), o.out.c_str());
  return g_interrupted.load() ? 130 : 0;
}

}  // namespace cw::game
