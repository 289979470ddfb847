#include "clearway/game/soak.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "clearway/ecs/world.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/game/frame_loop.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/game/scripted_driver.hpp"
#include "clearway/traffic/simulation.hpp"

namespace cw::game {
namespace {

// Resident set size in MiB, from /proc/self/statm (its second field, in pages).
double resident_mib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace

int run_soak(const SoakOptions& options) {
  const double minutes = options.minutes, max_growth = options.max_growth_pct,
               drive_minutes = options.drive_minutes;
  const std::string& scene_name = options.scene;
  const long long seed = options.seed;
  SceneDesc desc;
  if (Status st = resolve_scene(scene_name, desc); !st) {
    std::fprintf(stderr, "clearway soak: %s\n", st.message().c_str());
    return 2;
  }
  gfx::ContextDesc cd;  // small: only the simulation is under test
  cd.width = 160;
  cd.height = 90;
  cd.headless = true;
  auto made = gfx::GlContext::create(cd);
  if (!made) {
    std::fprintf(stderr, "clearway soak: %s\n", made.message().c_str());
    return 1;
  }
  const std::unique_ptr<gfx::GlContext> gl = std::move(*made);
  // The drive is a run of scripted drives of `drive_minutes` each, every one in a fresh scene with the next
  // traffic seed: the script (a launch, a lane change, a rear-end, 30 s pressed against the struck car,
  // reverse, then driving on in traffic) exercises physics and the hand-over, and no shipped road is long
  // enough for 30 minutes of driving. Building and tearing down the scenes is part of what memory covers.
  std::uint64_t nan_steps = 0, collisions = 0, steps = 0;
  const long frames = std::lround(minutes * 60.0 * 60.0);
  const long drive_frames = std::max(1L, std::lround(drive_minutes * 60.0 * 60.0));
  std::printf(
      "clearway soak: %s, %.2f simulated minutes (%ld frames, %ld steps) in scripted drives of %.2f minutes, "
      "a sedan with full physics in the scene's traffic\n",
      desc.name.c_str(), minutes, frames, 2 * frames, drive_minutes);
  const auto start = std::chrono::steady_clock::now();
  // Memory is judged within each drive, against the end of its first minute: a leak in the simulation
  // shows there. Across drives (scenes built and torn down) the figure against the first drive's first
  // minute is reported too; allocator and driver caches make it grow for the first few scenes.
  double first = -1.0, peak_growth = 0.0, peak_total = 0.0, distance_m = 0.0;
  std::uint32_t handovers = 0;
  int drives = 0;
  for (long k = 0; k < frames;) {
    RoadSceneOptions o;
    o.player_vehicle = "sedan";
    o.traffic_seed = (seed >= 0 ? seed : 1) + drives;
    Result<std::unique_ptr<RoadScene>> built = RoadScene::create(*gl, desc, o);
    if (!built) {
      std::fprintf(stderr, "clearway soak: %s\n", built.message().c_str());
      return 1;
    }
    std::unique_ptr<RoadScene> scene = std::move(*built);
    ++drives;
    // Checked after every fixed step, once traffic and physics have moved.
    StepHooks hooks;
    hooks.after = [&](std::uint64_t) {
      ++steps;
      bool nan = false;
      scene->world().view<physics::RigidCar>().each(
          [&](const physics::RigidCar& c) { nan = nan || !physics::state_is_finite(c.state); });
      if (traffic::TrafficSim* sim = scene->traffic_sim()) {
        nan = nan || sim->has_nan();
        collisions += sim->count_collisions();
      }
      nan_steps += nan;
    };
    scene->set_step_hooks(std::move(hooks));
    ScriptedDriver driver;
    double baseline = -1.0;
    FrameLoopOptions lo;
    lo.frames = std::min(drive_frames, frames - k);
    FrameHooks frame_hooks;
    frame_hooks.before = [&](FrameInfo&) {
      scene->set_player_controls(driver.step(*scene, 1.0 / 60.0));
      return true;
    };
    frame_hooks.after = [&](const FrameInfo& f) {
      const long d = static_cast<long>(f.index);
      ++k;  // frames of the whole soak so far, this one included
      if (k % 3600 != 0 && k != frames && d + 1 != 3600) return true;
      const double rss = resident_mib();
      if (first < 0) first = rss;
      if (baseline < 0 && d + 1 >= 3600) baseline = rss;
      const double growth = baseline > 0 ? 100.0 * (rss / baseline - 1.0) : 0.0;
      const double total = 100.0 * (rss / first - 1.0);
      peak_growth = std::max(peak_growth, growth);
      peak_total = std::max(peak_total, total);
      if (k % 3600 != 0 && k != frames) return true;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf(
          "  minute %5.2f: drive %d, %5.1f km/h, phase %-11s  NaN steps %llu, AI collisions %llu, resident %.1f "
          "MiB (%+.2f %% in this drive, %+.2f %% since the first), %.0f s wall\n",
          static_cast<double>(k) / 3600.0, drives, scene->ego_speed_kmh(), ScriptedDriver::name(driver.phase()),
          static_cast<unsigned long long>(nan_steps), static_cast<unsigned long long>(collisions), rss, growth,
          total, wall);
      std::fflush(stdout);
      return true;
    };
    FrameLoop(lo).run([&](std::int64_t ns) { scene->frame(ns); }, frame_hooks);
    scene->set_step_hooks({});
    distance_m += scene->distance_m();
    handovers += scene->handovers();
  }
  const bool sound = nan_steps == 0 && collisions == 0 && peak_growth <= max_growth;
  std::printf(
      "clearway soak: %s: %d drives, %.1f km, %u cars handed to physics, %llu steps, NaN steps %llu, AI "
      "collisions %llu, resident memory %.1f MiB at first, growing at most %+.2f %% within a drive after its "
      "first minute (allowed %.2f %%) and %+.2f %% across drives: %s\n",
      desc.name.c_str(), drives, distance_m / 1000.0, handovers, static_cast<unsigned long long>(steps),
      static_cast<unsigned long long>(nan_steps), static_cast<unsigned long long>(collisions), first,
      peak_growth, max_growth, peak_total, sound ? "sound" : "NOT SOUND");
  return sound ? 0 : 1;
}

}  // namespace cw::game
