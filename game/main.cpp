// clearway: the driving simulator. The command line (cli.hpp) picks the command; this file runs it:
// play at the wheel in a window, the headless or windowed demo, replay, the benchmarks and the soak.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "clearway/game/demo_scene.hpp"
#include "clearway/game/frame_loop.hpp"
#include "clearway/game/scripted_driver.hpp"
#include "clearway/game/soak.hpp"
#include "clearway/game/bench_culling.hpp"
#include "clearway/physics/bench.hpp"
#include "clearway/traffic/bench.hpp"
#include "clearway/game/play_loop.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/hud/settings.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/platform/malloc_tuning.hpp"
#include "clearway/render/shading.hpp"

namespace {


// `clearway replay FILE`: drives the scene with the recording's inputs at exactly two fixed steps per
// 60 Hz frame (paced to real time in a window) and compares the state hash wherever the recording holds
// one. Exit status 0 when every hash matches, 1 at the first that does not.
int replay(cw::gfx::GlContext& gl, cw::game::RoadScene& scene, const cw::input::Recording& rec,
           const std::string& file, const std::string& png) {
  cw::game::DriveReplayer replayer;
  replayer.attach(scene, rec);
  bool failed = false;
  cw::game::FrameLoopOptions lo;
  lo.gl = &gl;
  lo.real_time = !gl.headless();
  cw::game::FrameHooks hooks;
  hooks.before = [&](cw::game::FrameInfo&) { return !replayer.finished() && !replayer.diverged(); };
  hooks.after = [&](const cw::game::FrameInfo&) {
    if (!replayer.finished() || png.empty()) return true;
    gl.bind_target();
    if (const cw::Status st = cw::gfx::write_png(png, gl.width(), gl.height(), gl.read_rgba()); !st) {
      std::fprintf(stderr, "clearway replay: %s\n", st.message().c_str());
      failed = true;
      return false;
    }
    std::printf("clearway replay: wrote %s\n", png.c_str());
    return true;
  };
  cw::game::FrameLoop(lo).run([&](std::int64_t ns) { scene.frame(ns); }, hooks);
  replayer.detach();
  if (failed) return 1;
  const double sim_s = static_cast<double>(replayer.steps_fed()) / cw::game::kStepHz;
  if (replayer.diverged()) {
    std::fprintf(stderr,
                 "clearway replay: %s: the drive diverged from the recording at %s (%u of %u state hashes "
                 "matched before it)\n",
                 file.c_str(), replayer.divergence().c_str(), replayer.hashes_matched(),
                 replayer.hashes_checked() - 1);
    return 1;
  }
  if (!replayer.finished()) {
    std::printf("clearway replay: stopped after %.1f s of %.1f s; %u state hashes matched so far\n", sim_s,
                static_cast<double>(rec.steps.size()) / cw::game::kStepHz, replayer.hashes_matched());
    return 0;
  }
  std::printf(
      "clearway replay: %s: %zu steps (%.1f s) replayed, %u of %u state hashes match, %.0f m driven\n",
      file.c_str(), rec.steps.size(), sim_s, replayer.hashes_matched(),
      static_cast<unsigned>(rec.hashes.size()), scene.distance_m());
  return 0;
}

// The drive the command line asks for (a replay's comes from its recording instead).
cw::game::DriveSetup setup_from(const cw::cli::DriveOptions& opt) {
  cw::game::DriveSetup setup;
  setup.scene = opt.scene;
  setup.vehicle = opt.autopilot ? "" : opt.vehicle;
  setup.seed = opt.seed_given ? static_cast<long long>(opt.seed) : -1;
  if (opt.traffic != "embedded") {
    setup.traffic = cw::game::TrafficSource::sumo;
    setup.sumo_config = opt.sumo_config;
    if (opt.traffic.starts_with("sumo://")) setup.sumo_address = opt.traffic;
    setup.sumo_in_process = opt.traffic == "libsumo";
    setup.sumo_clients = opt.num_clients;
    setup.sumo_order = opt.client_order;
  }
  return setup;
}

// A replay rebuilds the recorded drive: its scene, vehicle, seed and density come from the recording.
// False (after saying why) when the recording cannot be replayed.
bool load_replay(cw::cli::DriveOptions& opt, cw::game::DriveSetup& setup, cw::input::Recording& recording) {
  cw::game::LoadDriveOptions lo;
  lo.any_build = opt.any_build;
  std::string notice;
  if (cw::Status st = cw::game::load_drive(opt.replay, recording, setup, lo, &notice); !st) {
    std::fprintf(stderr, "clearway replay: %s\n", st.message().c_str());
    return false;
  }
  if (!notice.empty()) std::printf("clearway replay: %s\n", notice.c_str());
  if (opt.any_build && recording.header.build != cw::game::build_id())
    std::printf("clearway replay: %s was recorded by build %s, this is build %s: replaying it anyway\n",
                opt.replay.c_str(),
                recording.header.build.empty() ? "(unnamed)" : recording.header.build.c_str(),
                cw::game::build_id());
  // A replay checks a drive by its state hashes: with no step or no hash it would check nothing.
  if (recording.steps.empty() || recording.hashes.empty()) {
    std::fprintf(stderr,
                 "clearway replay: %s: %s, so there is nothing to check; expected a drive of at least one "
                 "second (a state hash is taken every %u steps)\n",
                 opt.replay.c_str(),
                 recording.steps.empty() ? "the recording has no steps" : "the recording has no state hash",
                 static_cast<unsigned>(cw::game::kHashEverySteps));
    return false;
  }
  opt.scene = setup.scene;
  if (!opt.algorithm_given && !cw::visibility::parse_algorithm(setup.algorithm, opt.algorithm))
    std::printf(
        "clearway replay: the recording names the algorithm '%s', which this build does not have; "
        "replaying with %s (culling does not change the drive)\n",
        setup.algorithm.c_str(), cw::visibility::to_string(opt.algorithm));
  return true;
}

// At the wheel in a window, the settings file gives what the command line does not: the window, the
// scene, the vehicle, the algorithm and the traffic density. A malformed file is reported, its defaults
// are used, and it is left as it is (not saved over: the path returned is empty then).
std::string apply_settings_file(cw::cli::DriveOptions& opt, cw::game::DriveSetup& setup,
                                cw::hud::Settings& settings) {
  std::string settings_path = cw::hud::default_settings_path();
  const cw::hud::SettingsLoad sl = cw::hud::load_settings(settings_path);
  settings = sl.settings;
  if (!sl.status) {
    std::fprintf(stderr, "clearway: %s\n", sl.status.message().c_str());
    settings_path.clear();
  }
  auto shipped = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  if (!opt.resolution_given) {
    opt.width = settings.width;
    opt.height = settings.height;
  }
  if (!opt.scene_given && shipped(cw::game::shipped_scenes(), settings.scene)) opt.scene = settings.scene;
  if (!opt.vehicle_given && shipped(cw::game::shipped_vehicles(), settings.vehicle))
    opt.vehicle = settings.vehicle;
  if (!opt.algorithm_given && !cw::visibility::parse_algorithm(settings.algorithm, opt.algorithm))
    std::fprintf(stderr, "clearway: %s: algorithm '%s' is not one of %s; using %s\n", settings_path.c_str(),
                 settings.algorithm.c_str(), cw::visibility::algorithm_names(),
                 cw::visibility::to_string(opt.algorithm));
  settings.width = opt.width;
  settings.height = opt.height;
  if (!opt.camera.empty()) settings.camera = opt.camera;
  setup.scene = opt.scene;
  setup.vehicle = opt.vehicle;
  setup.algorithm = cw::visibility::to_string(opt.algorithm);
  if (settings.traffic_density && !opt.scene_given) setup.cars_per_km_per_lane = *settings.traffic_density;
  return settings_path;
}

// `clearway demo`, a headless run, or a replay: a road scene (or the smoke demo without one) for a number
// of frames, with pictures and a summary.
int run_view(const cw::cli::DriveOptions& opt, bool replaying, cw::game::DriveSetup setup,
             const cw::input::Recording& recording, cw::gfx::GlContext& gl) {
  // Either a road scene or the smoke demo; both run one frame of their World per call.
  std::unique_ptr<cw::game::DemoScene> demo_scene;
  std::unique_ptr<cw::game::RoadScene> road_scene;
  cw::Status built;
  if (opt.scene.empty()) {
    cw::game::DemoOptions demo;
    demo.seed = opt.seed;
    demo.cars = static_cast<std::uint32_t>(opt.cars);
    demo.algorithm = opt.algorithm;
    demo.shading = opt.shading;
    auto made_demo = cw::game::DemoScene::create(gl, demo);
    built = made_demo.status();
    demo_scene = std::move(*made_demo);
  } else {
    // Headless runs and `demo` use the autopilot unless the scripted driver takes the wheel; a replay
    // drives what was recorded.
    if (!replaying && !opt.scripted) setup.vehicle.clear();
    auto made_road = cw::game::build_scene(gl, setup, opt.algorithm);
    built = made_road.status();
    road_scene = std::move(*made_road);
    if (road_scene) road_scene->set_shading(opt.shading);
  }
  if (!built) {
    std::fprintf(stderr, "clearway: %s\n", built.message().c_str());
    return 1;
  }
  if (cw::game::CameraMode mode{}; road_scene && cw::game::parse_camera_mode(opt.camera, mode))
    road_scene->set_camera(mode);
  auto run_frame = [&](std::int64_t ns) {
    if (demo_scene) {
      demo_scene->frame(ns);
    } else {
      road_scene->frame(ns);
    }
  };
  auto& world = demo_scene ? demo_scene->world() : road_scene->world();
  const cw::visibility::CullStats& cs = demo_scene ? demo_scene->cull_stats() : road_scene->cull_stats();

  const long frames = opt.frames >= 0    ? opt.frames
                      : opt.seconds >= 0 ? opt.seconds * 60
                                         : (opt.headless ? 120 : -1);
  std::string png = opt.screenshot;
  if ((opt.headless && png.empty()) || opt.screenshot_at >= 0 || opt.seconds >= 0) {
    std::error_code ec;
    std::filesystem::create_directories(opt.out, ec);
    if (ec) {
      std::fprintf(stderr, "clearway: cannot create output folder '%s': %s\n", opt.out.c_str(),
                   ec.message().c_str());
      return 1;
    }
    if (opt.headless && png.empty()) png = (std::filesystem::path(opt.out) / "smoke.png").string();
  }
  // Frames are read back after drawing and before presenting, while the back buffer still
  // holds them.
  std::vector<std::string> written;
  auto save = [&](const std::string& path) {
    gl.bind_target();
    if (const cw::Status st = cw::gfx::write_png(path, gl.width(), gl.height(), gl.read_rgba()); !st) {
      std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
      return false;
    }
    written.push_back(path);
    return true;
  };
  std::printf("clearway: %s, %dx%d, GL renderer: %s\n", gl.origin().c_str(), gl.width(), gl.height(),
              gl.renderer().c_str());
  if (replaying) return replay(gl, *road_scene, recording, opt.replay, png);
  // The scripted driver sets the player's controls before every fixed step, as a player's input does.
  cw::game::ScriptedDriver driver;
  if (opt.scripted && road_scene) {
    cw::game::RoadScene* scene = road_scene.get();
    road_scene->set_step_hooks(
        {[&driver, scene](std::uint64_t) { scene->set_player_controls(driver.step(*scene, 1.0 / 120.0)); }, {}});
  }
  // Headless frames are exact 1/60 s slices, so the demo is deterministic; in a window, wall time.
  cw::game::FrameLoopOptions lo;
  lo.clock = opt.headless ? cw::game::FrameClock::fixed_60hz : cw::game::FrameClock::wall;
  lo.frames = frames;
  lo.gl = &gl;
  bool failed = false;
  cw::game::FrameHooks hooks;
  bool traffic_failed = false;
  hooks.after = [&](const cw::game::FrameInfo& f) {
    const std::uint64_t k = f.index;
    // A traffic source that fails (a SUMO server that died) is said once; the drive goes on.
    if (road_scene && !traffic_failed) {
      if (const std::string why = road_scene->traffic_failure(); !why.empty()) {
        std::fprintf(stderr, "clearway: %s\n", why.c_str());
        traffic_failed = true;
      }
    }
    if (opt.scripted && road_scene && k % 60 == 59) {
      cw::game::RoadScene::DriverView v;
      road_scene->driver_view(v);
      std::printf("clearway: t %4.0f s  %-11s %6.1f km/h  gear %2d  %5.0f rpm  %u cars handed to physics\n",
                  driver.time_s(), cw::game::ScriptedDriver::name(driver.phase()), v.speed * 3.6, v.gear, v.rpm,
                  road_scene->handovers());
    }
    if (opt.seconds >= 0 && k % 60 == 59) {
      char name[32];
      std::snprintf(name, sizeof name, "second_%04llu.png", static_cast<unsigned long long>(k / 60 + 1));
      failed = !save((std::filesystem::path(opt.out) / name).string());
    }
    if (!failed && opt.screenshot_at == static_cast<long>(k))
      failed = !save((std::filesystem::path(opt.out) / ("frame_" + std::to_string(k) + ".png")).string());
    if (!failed && !png.empty() && frames >= 0 && static_cast<long>(k) + 1 == frames) failed = !save(png);
    return !failed;
  };
  cw::game::FrameLoop loop(lo);
  const std::uint64_t k = loop.run(run_frame, hooks);
  if (failed) return 1;
  const double wall = loop.elapsed_s();

  std::printf("clearway: ran %llu frames in %.2f s (%.1f ms/frame)\n", static_cast<unsigned long long>(k),
              wall, k ? 1000.0 * wall / static_cast<double>(k) : 0.0);
  std::printf(
      "clearway: visibility %s: %u of %u objects visible, %u queries, %u nodes, cull "
      "%.2f ms, wait %.2f ms\n",
      cw::visibility::to_string(opt.algorithm), cs.rendered_objects, cs.candidates, cs.queries,
      cs.nodes_traversed, cs.cull_ms, cs.wait_ms);
  if (opt.seconds >= 0 && road_scene) {
    std::printf(
        "clearway: demo summary: %.0f m driven in %.0f s of simulated time at %.0f km/h, "
        "%.1f fps, "
        "%u cars, visibility %s\n",
        road_scene->distance_m(), static_cast<double>(k) / 60.0, road_scene->ego_speed_kmh(),
        wall > 0 ? static_cast<double>(k) / wall : 0.0, road_scene->cars(),
        cw::visibility::to_string(opt.algorithm));
  }
  for (const std::string& path : written) std::printf("clearway: wrote %s\n", path.c_str());
  if (opt.print_schedule)
    std::fputs((road_scene ? road_scene->describe_schedule() : world.schedule().describe()).c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cw::apply_malloc_tuning();
  cw::cli::CommandLine cl;
  if (const int status = cw::cli::parse(argc, argv, cl); status >= 0) return status;
  switch (cl.command) {
    case cw::cli::Command::bench_culling:
      return cw::game::run_bench_culling(cl.culling);
    case cw::cli::Command::bench_physics:
      return cw::physics::run_bench(cl.physics, std::cout);
    case cw::cli::Command::bench_traffic:
      if (cl.traffic_sumo) {
#if CW_WITH_SUMO
        return cw::game::run_bench_sumo(cl.sumo_bench);
#else
        std::fprintf(stderr,
                     "clearway bench traffic: --backend sumo: this build has no SUMO back end (it needs "
                     "Debian's sumo package: install it and rebuild)\n");
        return 1;
#endif
      }
      return cw::traffic::run_bench(cl.traffic, std::cout);
    case cw::cli::Command::soak:
      return cw::game::run_soak(cl.soak);
    case cw::cli::Command::play:
    case cw::cli::Command::demo:
    case cw::cli::Command::replay:
      break;
  }
  cw::cli::DriveOptions& opt = cl.drive;
  const bool replaying = cl.command == cw::cli::Command::replay;
  cw::input::Recording recording;
  cw::game::DriveSetup setup = setup_from(opt);
  if (replaying && !load_replay(opt, setup, recording)) return 1;
  // At the wheel in a window: the only place a drive can be recorded, and where the settings file applies.
  const bool drive =
      cl.command == cw::cli::Command::play && !opt.headless && !opt.autopilot && !opt.scene.empty();
  if (!opt.record.empty() && !drive) {
    cw::cli::usage_error(cl.command,
                         "--record: records a drive at the wheel: 'clearway play --record FILE' in a window, "
                         "without --autopilot, --headless or --smoke");
  }

  if (!opt.headless && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    std::fprintf(stderr,
                 "clearway: no display (DISPLAY is unset), so no window can open.\n"
                 "Run 'clearway --headless' to render off-screen, or start it under 'xvfb-run -a'.\n");
    return 2;
  }
  cw::hud::Settings settings;
  const std::string settings_path = drive ? apply_settings_file(opt, setup, settings) : std::string();

  cw::gfx::ContextDesc desc;
  desc.width = opt.width;
  desc.height = opt.height;
  desc.headless = opt.headless;
  desc.vsync = settings.vsync;
  desc.fullscreen = drive && settings.fullscreen;
  auto made = cw::gfx::GlContext::create(desc);
  if (!made) {
    std::fprintf(stderr, "clearway: %s\n", made.message().c_str());
    return 1;
  }
  const std::unique_ptr<cw::gfx::GlContext> gl = std::move(*made);
  if (!drive) return run_view(opt, replaying, setup, recording, *gl);

  std::printf("clearway: %s, %dx%d, GL renderer: %s\n", gl->origin().c_str(), gl->width(), gl->height(),
              gl->renderer().c_str());
  std::printf("clearway: driving the %s: arrows or WASD, Space handbrake, R reset, V camera, P pause\n",
              opt.vehicle.c_str());
  cw::game::PlayOptions po;
  po.frames = opt.frames;
  po.screenshot = opt.screenshot;
  po.hud = opt.hud;
  po.record = opt.record;
  po.setup = setup;
  po.algorithm = opt.algorithm;
  po.shading = opt.shading;
  po.settings = settings;
  po.settings_path = settings_path;
  return cw::game::run_play(*gl, po);
}
