#include "clearway/game/bench_sumo.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "clearway/game/bench_culling.hpp"
#include "clearway/game/frame_loop.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/platform/process.hpp"
#include "clearway/sumo/grid_scenario.hpp"
#include "clearway/sumo/link.hpp"
#include "clearway/sumo/server.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::game {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Wall time (s) of a standalone SUMO run of `steps` steps of 0.1 s.
bool sumo_run_s(const std::string& config, long steps, double& seconds, std::string& error) {
  const auto t0 = std::chrono::steady_clock::now();
  const platform::ProcessResult r = platform::run_process(
      {"sumo", "-c", config, "--end", std::to_string(static_cast<double>(steps) / 10.0), "--seed", "1"}, {},
      config + ".standalone.log", config + ".standalone.out");
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) error = "sumo -c " + config + ": " + r.error;
  return r.ok();
}

struct LinkRun {
  std::vector<double> exchange, write, step, context, round_trip, read;  // ms per timed SUMO step
  double vehicles = 0;    // median vehicles in the context subscription
  std::size_t total = 0;  // vehicles in the simulation at the end
};

// The game's exchange, through TraCI on a fresh server or with libsumo in this process, the ego moving
// east at 50 km/h through the grid's centre, with the context fetched on its own after each step
// (LinkOptions::measure_context), so that what it costs is timed apart from SUMO's step.
bool time_link(const sumo::GridScenario& g, const SumoBenchOptions& o, bool in_process, LinkRun& out,
               std::string& error) {
  sumo::LocalServer server;
  sumo::LinkOptions lo;
  if (in_process) {
    lo.in_process = true;
    lo.config = g.config;
  } else {
    sumo::ServerOptions so;
    so.config = g.config;
    so.start_timeout_s = 120.0;  // 50,000 vehicles take a while to load
    if (Status st = server.start(so); !st) {
      error = st.message();
      return false;
    }
    lo.at = server.endpoint();
  }
  lo.connect_retries = 0;
  lo.radius_m = o.radius_m;
  lo.clear_m = 0.0;
  lo.measure_context = true;
  lo.connect_timeout_s = 120.0;
  lo.answer_timeout_s = 120.0;  // the first steps insert every vehicle
  Result<std::unique_ptr<sumo::Link>> opened = sumo::Link::open(lo);
  if (!opened) {
    error = opened.message();
    return false;
  }
  std::unique_ptr<sumo::Link> link = std::move(*opened);
  std::vector<double> counts;
  sumo::Snapshot snap;
  for (long i = 0; i < o.warmup_steps + o.steps; ++i) {
    sumo::EgoSample ego;
    ego.valid = true;
    ego.x = g.centre_x + 13.89 * 0.1 * static_cast<double>(i % 200);  // 277 m east, then back
    ego.y = g.centre_y;
    ego.angle_deg = 90.0;
    if (!link->request(ego)) {
      error = lo.where() + ": the exchange failed";
      return false;
    }
    if (Status st = link->wait(snap); !st) {
      error = st.message();
      return false;
    }
    if (i >= std::max(2L, o.warmup_steps)) {
      out.exchange.push_back(snap.exchange_ms);
      out.write.push_back(snap.write_ms);
      out.step.push_back(snap.step_ms);
      out.context.push_back(snap.context_ms);
      out.round_trip.push_back(snap.round_trip_ms);
      out.read.push_back(snap.read_ms);
      counts.push_back(static_cast<double>(snap.vehicles.size()));
    }
  }
  out.vehicles = median(counts);
  out.total = snap.total;
  return true;
}

struct FrameRun {
  std::vector<double> ms;
  double cars = 0;
};

}  // namespace

int run_bench_sumo(SumoBenchOptions o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  const std::string csv_path = (fs::path(o.out_dir) / "sumo.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) {
    std::fprintf(stderr, "clearway bench traffic: cannot write %s\n", csv_path.c_str());
    return 2;
  }
  csv << "kind,transport,vehicles,running,sumo_step_ms,link_step_ms,ego_command_ms,context_ms,round_trip_ms,read_ms,"
         "exchange_added_ms,context_vehicles,radius_m,frames,p50_embedded_ms,p50_sumo_ms,ratio,cars_embedded,"
         "cars_sumo\n";
  std::printf("traffic --backend sumo: grids of 500 m blocks, 2 lanes, about 20 vehicles/km/lane; %ld SUMO steps of "
              "0.1 s timed after %ld; context subscription %.0f m\n",
              o.steps, o.warmup_steps, o.radius_m);
  std::printf("medians, ms per SUMO step:           |       the exchange, timed in parts       |\n");
  std::printf(" vehicles | via     | running | SUMO step | link step | ego cmd | context | 1 RTT |  read  |  added  | in range\n");
  std::printf("----------+---------+---------+-----------+-----------+---------+---------+-------+--------+---------+---------\n");
  std::string error;
  for (const int n : o.sizes) {
    sumo::GridScenario g;
    const std::string dir = (fs::path(o.out_dir) / ("sumo_grid_" + std::to_string(n))).string();
    if (const Status st = sumo::make_grid_scenario(dir, n, g); !st) {
      std::fprintf(stderr, "clearway bench traffic: %s\n", st.message().c_str());
      return 1;
    }
    double t_short = 0, t_long = 0;
    if (!sumo_run_s(g.config, o.warmup_steps, t_short, error) ||
        !sumo_run_s(g.config, o.warmup_steps + o.steps, t_long, error)) {
      std::fprintf(stderr, "clearway bench traffic: %s\n", error.c_str());
      return 1;
    }
    const double step_ms = std::max(0.0, (t_long - t_short) * 1000.0 / static_cast<double>(o.steps));
    for (const bool in_process : {false, true}) {
      if (in_process && !o.in_process) continue;
      LinkRun run;
      if (!time_link(g, o, in_process, run, error)) {
        std::fprintf(stderr, "clearway bench traffic: %s\n", error.c_str());
        if (in_process) {  // a build without libsumo still times TraCI
          o.in_process = false;
          continue;
        }
        return 1;
      }
      // What the exchange adds to SUMO's step: the ego's command, the context (computed, sent and parsed;
      // in the game it rides on the step's answer, so the round trip timed with it here is taken off),
      // and reading it into the snapshot.
      const double write_ms = median(run.write), context_ms = median(run.context),
                   rtt_ms = median(run.round_trip), read_ms = median(run.read), link_step_ms = median(run.step);
      const double added = write_ms + std::max(0.0, context_ms - rtt_ms) + read_ms;
      const char* via = in_process ? "libsumo" : "TraCI";
      std::printf("%9d | %-7s | %7zu | %9.2f | %9.2f | %7.2f | %7.2f | %5.2f | %6.2f | %7.2f | %7.0f\n", n, via,
                  run.total, step_ms, link_step_ms, write_ms, context_ms, rtt_ms, read_ms, added, run.vehicles);
      std::fflush(stdout);
      char line[256];
      std::snprintf(line, sizeof line, "exchange,%s,%d,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.0f,%.0f,,,,,,\n", via,
                    n, run.total, step_ms, link_step_ms, write_ms, context_ms, rtt_ms, read_ms, added, run.vehicles,
                    o.radius_m);
      csv << line;
    }
  }
  std::printf("  target: the exchange per SUMO step adds <= 2 ms at 50,000 vehicles with a 600 m subscription\n");

  if (o.frames > 0) {
    SceneDesc desc;
    if (Status st = resolve_scene("highway", desc); !st) {
      std::fprintf(stderr, "clearway bench traffic: %s\n", st.message().c_str());
      return 1;
    }
    gfx::ContextDesc cd;
    cd.width = o.width;
    cd.height = o.height;
    cd.headless = true;
    auto made = gfx::GlContext::create(cd);
    if (!made) {
      std::fprintf(stderr, "clearway bench traffic: %s\n", made.message().c_str());
      return 1;
    }
    const std::unique_ptr<gfx::GlContext> gl = std::move(*made);
    constexpr int kWarmup = 60;
    FrameRun runs[3];  // embedded, SUMO over TraCI, SUMO in process
    const char* const names[3] = {"embedded", "TraCI", "libsumo"};
    const int sources = o.in_process ? 3 : 2;
    for (int round = 0; round < o.rounds; ++round) {
      for (int which = 0; which < sources; ++which) {
        RoadSceneOptions ro = bench_drive_options(100.0, -1);
        ro.algorithm = visibility::Algorithm::adaptive;
        ro.traffic_source = which == 0 ? TrafficSource::embedded : TrafficSource::sumo;
        ro.sumo_in_process = which == 2;
        Result<std::unique_ptr<RoadScene>> built = RoadScene::create(*gl, desc, ro);
        if (!built) {
          std::fprintf(stderr, "clearway bench traffic: %s\n", built.message().c_str());
          return 1;
        }
        std::unique_ptr<RoadScene> scene = std::move(*built);
        FrameLoopOptions lo;
        lo.frames = kWarmup + o.frames;
        double cars = 0;
        FrameHooks hooks;
        hooks.after = [&](const FrameInfo& f) {
          if (static_cast<int>(f.index) >= kWarmup) {
            runs[which].ms.push_back(f.frame_ms);
            cars += scene->cars();
          }
          return scene->traffic_failure().empty();
        };
        FrameLoop(lo).run(
            [&](std::int64_t ns) {
              scene->frame(ns);
              gl->present();
            },
            hooks);
        if (const std::string why = scene->traffic_failure(); !why.empty()) {
          std::fprintf(stderr, "clearway bench traffic: %s\n", why.c_str());
          return 1;
        }
        runs[which].cars += cars / o.frames / o.rounds;
        std::fprintf(stderr, "\r[round %d/%d] %s done   ", round + 1, o.rounds, names[which]);
      }
    }
    std::fprintf(stderr, "\n");
    const double p50e = median(runs[0].ms);
    std::printf("\nhighway, adaptive culling, %dx%d, autopilot at 100 km/h, %d frames x %d rounds each (%s):\n",
                o.width, o.height, o.frames, o.rounds, gl->renderer().c_str());
    std::printf("  embedded traffic:          p50 %.2f ms/frame, %.0f cars\n", p50e, runs[0].cars);
    for (int which = 1; which < sources; ++which) {
      const double p50s = median(runs[which].ms), ratio = p50e > 0 ? p50s / p50e : 0.0;
      std::printf("  SUMO traffic (%-7s):    p50 %.2f ms/frame, %.0f cars; ratio to embedded %.3f (target <= 1.1)\n",
                  names[which], p50s, runs[which].cars, ratio);
      char line[256];
      std::snprintf(line, sizeof line, "frame,%s,,,,,,,,,,,,%d,%.4f,%.4f,%.4f,%.0f,%.0f\n", names[which],
                    o.frames * o.rounds, p50e, p50s, ratio, runs[0].cars,
                    runs[which].cars);
      csv << line;
    }
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}

}  // namespace cw::game
