// clearway: the driving simulator's command line. Until the game lands (scenes, physics, traffic,
// culling), it runs the smoke demo in a window or headless.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "demo_scene.hpp"
#include "scripted_driver.hpp"
#include "soak.hpp"
#include "bench_culling.hpp"
#include "physics/bench.hpp"
#include "traffic/bench.hpp"
#include "play_loop.hpp"
#include "replay.hpp"
#include "road_scene.hpp"
#include "hud/settings.hpp"
#include "visibility/culler.hpp"
#include "ecs/world.hpp"
#include "gfx/gl_context.hpp"
#include "gfx/image_io.hpp"
#include "platform/malloc_tuning.hpp"
#include "render/shading.hpp"

namespace {

constexpr const char* kUsage = R"(usage: clearway [play|demo] [options]
       clearway replay FILE [options]

Runs the Clearway driving simulator: a scene on an OpenDRIVE road network with lane-following traffic,
culled by the chosen visibility algorithm and drawn by the renderer. 'play' puts you at the wheel of a
car with full physics; 'demo' and headless runs let the autopilot (or, with --driver scripted, a
scripted driver) drive.

commands:
  play                drive in a window (the default; needs a display)
  demo                the same drive, meant for --headless runs that write frames
  replay FILE         replay a drive recorded with 'play --record FILE' and check that it reproduces
                      it bit for bit (the state hash, second by second); exit status 1 if it does not
  bench culling       run time against error of every visibility algorithm ('clearway bench culling --help')
  bench traffic       traffic AI step time at 1,000 to 50,000 cars ('clearway bench traffic --help')
  bench physics       vehicle physics run time against error per integrator and step ('... --help')
  soak                a long headless drive checked for NaN, AI collisions and memory growth
                      ('clearway soak --help'; 'make soak' drives 30 minutes)

options:
  --headless          render off-screen through EGL; needs no display (the default when DISPLAY is unset
                      is to stop with a hint)
  --out DIR           headless: folder for the output frame (default: out)
  --frames N          frames to run; headless default 120 (2 s at 60 fps), window default: until closed
  --resolution WxH    frame size in pixels (default 1280x720)
  --seed N            traffic seed (default 1)
  --scene NAME|FILE   drive a scene: highway, hills, town (assets/scenes/*.json) or a scene .json file
  --road FILE.xodr    drive any OpenDRIVE road network with default terrain and traffic
  --smoke             the smoke demo: boxes-free cars on an endless three-lane strip, no road network
  --cars N            number of traffic cars in the smoke demo (default 24)
  --vehicle NAME|FILE play: the car you drive: a shipped name (assets/vehicles/NAME.json, default sedan)
                      or the path of a vehicle .json of your own, its model beside it
  --autopilot         play: let the autopilot drive instead of you
  --driver NAME       demo: who drives: autopilot (the default: the ego car follows its lane, kinematic)
                      or scripted (a scripted driver at the wheel of --vehicle, through the player's
                      controls: a standstill start, full braking, a lane change, a rear-end into traffic,
                      30 s pressed against it, reverse; it prints its phase every second)
  --no-hud            play: no heads-up display
  --record FILE       play: record the drive (inputs, scene, vehicle, seed, build) for 'clearway replay';
                      written as it goes, and finished on Ctrl-C, SIGTERM or closing the window
  --any-build         replay: replay a recording made by another build, reporting where it diverges
                      (by default only the build that recorded a drive replays it)
  --seconds N         drive N seconds (60 frames each), writing DIR/second_NNNN.png every second and a
                      summary (distance, fps, culling figures)
  --camera NAME       driver (the default headless), chase (play's default), bumper, free or culling (the
                      top-down culling view: frustum, look-ahead, hierarchy nodes by state, culled cars)
  --algorithm NAME    visibility: none, vfc, stop-and-wait, chc, chc++ (default: the fastest at no error
                      in 'clearway bench culling' on this machine), adaptive or oracle
  --shading MODE      vertex (default) or pixel: where the sun's Lambert term is evaluated; per vertex is
                      exact on flat faces and about 20 % faster on llvmpipe, per pixel is the reference
  --screenshot FILE   save the last frame as PNG (default headless: DIR/smoke.png; a window needs --frames)
  --screenshot-at K   also save frame K (0-based) as DIR/frame_K.png
  --print-schedule    print the system pipeline with per-system timings at exit
  --help              show this text
  --version           print the version and the build id
)";

struct Options {
  bool headless = false;
  std::string out = "out";
  long frames = -1;
  int width = 1280, height = 720;
  unsigned long long seed = 1;
  bool seed_given = false;
  bool algorithm_given = false;
  bool resolution_given = false, scene_given = false, vehicle_given = false;
  std::string camera;  // empty: the default
  long cars = 24;
  std::string screenshot;
  long screenshot_at = -1;
  bool print_schedule = false;
  bool any_build = false;
  std::string scene = "highway";  // empty: the smoke demo
  std::string record;             // play: record the drive here
  std::string replay;             // replay: the recording
  std::string command = "play";
  std::string vehicle = "sedan";
  bool autopilot = false;
  bool scripted = false;  // demo: --driver scripted
  bool hud = true;
  long seconds = -1;  // demo: drive this long, writing a frame every second
  cw::visibility::Algorithm algorithm = cw::visibility::Algorithm::chcpp;
  cw::render::Shading shading = cw::render::Shading::per_vertex;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "clearway: %s\nTry 'clearway --help'.\n", msg.c_str());
  std::exit(2);
}

long parse_count(const char* flag, const char* text, long max) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno || end == text || *end != '\0' || v < 0 || v > max) {
    usage_error(std::string(flag) + ": expected a whole number from 0 to " + std::to_string(max) + ", got '" +
                text + "'");
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  int first = 1;
  if (argc > 1 && argv[1][0] != '-') {
    const std::string command = argv[1];
    if (command != "play" && command != "demo" && command != "replay")
      usage_error("unknown command '" + command + "'; expected play, demo, replay or bench");
    o.command = command;
    first = 2;
    if (command == "replay") {
      if (argc >= 3 && (std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0)) {
        std::fputs(kUsage, stdout);
        std::exit(0);
      }
      if (argc < 3 || argv[2][0] == '-')
        usage_error("replay: expected the recording to replay, e.g. 'clearway replay drive.cwrec'");
      o.replay = argv[2];
      first = 3;
    }
  }
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) usage_error(std::string(flag) + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--version") {
      std::printf("clearway %s (build %s)\n", cw::game::program_version(), cw::game::build_id());
      std::exit(0);
    } else if (a == "--headless") {
      o.headless = true;
    } else if (a == "--out") {
      o.out = value("--out");
    } else if (a == "--frames") {
      o.frames = parse_count("--frames", value("--frames"), 10'000'000);
      if (o.frames == 0) usage_error("--frames: expected at least 1 frame, got 0");
    } else if (a == "--resolution") {
      const char* v = value("--resolution");
      int w = 0, h = 0;
      char tail = 0;
      if (std::sscanf(v, "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0) {
        usage_error(std::string("--resolution: expected WIDTHxHEIGHT such as 1280x720, got '") + v + "'");
      }
      o.width = w;
      o.height = h;
      o.resolution_given = true;
    } else if (a == "--seed") {
      o.seed = static_cast<unsigned long long>(parse_count("--seed", value("--seed"), 2'000'000'000));
      o.seed_given = true;
    } else if (a == "--cars") {
      o.cars = parse_count("--cars", value("--cars"), 100'000);
    } else if (a == "--scene") {
      o.scene = value("--scene");
      o.scene_given = true;
    } else if (a == "--road") {
      o.scene = value("--road");
      if (std::filesystem::path(o.scene).extension() != ".xodr")
        usage_error("--road: expected a .xodr file, got '" + o.scene + "'");
      o.scene_given = true;
    } else if (a == "--smoke") {
      o.scene.clear();
      o.scene_given = true;
    } else if (a == "--algorithm") {
      const char* v = value("--algorithm");
      if (!cw::visibility::parse_algorithm(v, o.algorithm)) {
        usage_error(std::string("--algorithm: expected ") + cw::visibility::algorithm_names() + ", got '" +
                    v + "'");
      }
      o.algorithm_given = true;
    } else if (a == "--shading") {
      const char* v = value("--shading");
      if (!cw::render::parse_shading(v, o.shading))
        usage_error(std::string("--shading: expected vertex or pixel, got '") + v + "'");
    } else if (a == "--camera") {
      o.camera = value("--camera");
      cw::game::CameraMode mode{};
      if (!cw::game::parse_camera_mode(o.camera, mode))
        usage_error("--camera: expected driver, chase, bumper, free or culling, got '" + o.camera + "'");
    } else if (a == "--vehicle") {
      o.vehicle = value("--vehicle");
      o.vehicle_given = true;
    } else if (a == "--autopilot") {
      o.autopilot = true;
    } else if (a == "--driver") {
      const std::string v = value("--driver");
      if (v != "autopilot" && v != "scripted")
        usage_error("--driver: expected autopilot or scripted, got '" + v + "'");
      o.scripted = v == "scripted";
    } else if (a == "--seconds") {
      o.seconds = parse_count("--seconds", value("--seconds"), 100'000);
    } else if (a == "--record") {
      o.record = value("--record");
    } else if (a == "--no-hud") {
      o.hud = false;
    } else if (a == "--screenshot") {
      o.screenshot = value("--screenshot");
    } else if (a == "--screenshot-at") {
      o.screenshot_at = parse_count("--screenshot-at", value("--screenshot-at"), 10'000'000);
    } else if (a == "--print-schedule") {
      o.print_schedule = true;
    } else if (a == "--any-build") {
      if (o.command != "replay") usage_error("--any-build: only 'clearway replay' reads recordings");
      o.any_build = true;
    } else {
      usage_error("unknown option '" + a + "'");
    }
  }
  if (o.screenshot_at >= 0) {
    const long frames = o.frames >= 0    ? o.frames
                        : o.seconds >= 0 ? o.seconds * 60
                        : o.headless     ? 120  // the headless default, as main() runs it
                                         : -1;
    if (frames >= 0 && o.screenshot_at >= frames)
      usage_error("--screenshot-at: frame " + std::to_string(o.screenshot_at) + " is past the last frame (" +
                  std::to_string(frames - 1) + ")");
  }
  if (o.scripted && o.command != "demo")
    usage_error("--driver: only 'clearway demo' takes a driver ('play' is driven by you)");
  if (o.scripted && o.scene.empty()) usage_error("--driver scripted: needs a road scene, not --smoke");
  return o;
}

// Exact 60 Hz frame lengths in ns: frame k lasts floor((k+1)·10^9/60) − floor(k·10^9/60), so any run of
// 60 frames is exactly one second and the headless demo is deterministic.
std::int64_t frame_ns_60hz(std::uint64_t k) {
  const auto at = [](std::uint64_t n) { return static_cast<std::int64_t>(n * 1'000'000'000ull / 60); };
  return at(k + 1) - at(k);
}

// `clearway replay FILE`: drives the scene with the recording's inputs at exactly two fixed steps per
// 60 Hz frame (paced to real time in a window) and compares the state hash wherever the recording holds
// one. Exit status 0 when every hash matches, 1 at the first that does not.
int replay(cw::gfx::GlContext& gl, cw::game::RoadScene& scene, const cw::input::Recording& rec,
           const std::string& file, const std::string& png) {
  cw::game::DriveReplayer replayer;
  replayer.attach(scene, rec);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  std::string error;
  while (!replayer.finished() && !replayer.diverged() && !gl.should_close()) {
    scene.frame(frame_ns_60hz(k));
    ++k;
    if (replayer.finished() && !png.empty()) {
      gl.bind_target();
      if (!cw::gfx::write_png(png, gl.width(), gl.height(), gl.read_rgba(), error)) {
        std::fprintf(stderr, "clearway replay: %s\n", error.c_str());
        return 1;
      }
      std::printf("clearway replay: wrote %s\n", png.c_str());
    }
    gl.present();
    if (!gl.headless())
      std::this_thread::sleep_until(
          start + std::chrono::nanoseconds(static_cast<std::int64_t>(k * 1'000'000'000ull / 60)));
  }
  replayer.detach();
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

}  // namespace

int main(int argc, char** argv) {
  cw::apply_malloc_tuning();
  if (argc > 1 && std::strcmp(argv[1], "bench") == 0) {
    const std::string what = argc > 2 ? argv[2] : "";
    const std::vector<std::string> rest(argv + std::min(argc, 3), argv + argc);
    if (what == "culling") return cw::game::bench_culling_main(rest);
    if (what == "physics") return cw::physics::bench_main(rest, std::cout);
    if (what == "traffic") return cw::traffic::bench_main(rest, std::cout);
    usage_error("bench: expected 'bench culling', 'bench physics' or 'bench traffic', got '" +
                (what.empty() ? std::string("nothing") : what) + "'");
  }
  if (argc > 1 && std::strcmp(argv[1], "soak") == 0)
    return cw::game::soak_main(std::vector<std::string>(argv + 2, argv + argc));
  Options opt = parse(argc, argv);
  // A replay rebuilds the recorded drive: its scene, vehicle, seed and density come from the recording.
  cw::input::Recording recording;
  cw::game::DriveSetup setup;
  setup.scene = opt.scene;
  setup.vehicle = opt.autopilot ? "" : opt.vehicle;
  setup.seed = opt.seed_given ? static_cast<long long>(opt.seed) : -1;
  if (opt.command == "replay") {
    std::string error;
    cw::game::LoadDriveOptions lo;
    lo.any_build = opt.any_build;
    std::string notice;
    if (!cw::game::load_drive(opt.replay, recording, setup, error, lo, &notice)) {
      std::fprintf(stderr, "clearway replay: %s\n", error.c_str());
      return 1;
    }
    if (!notice.empty()) std::printf("clearway replay: %s\n", notice.c_str());
    if (opt.any_build && recording.header.build != cw::game::build_id())
      std::printf("clearway replay: %s was recorded by build %s, this is build %s: replaying it anyway\n",
                  opt.replay.c_str(), recording.header.build.empty() ? "(unnamed)" : recording.header.build.c_str(),
                  cw::game::build_id());
    // A replay checks a drive by its state hashes: with no step or no hash it would check nothing.
    if (recording.steps.empty() || recording.hashes.empty()) {
      std::fprintf(stderr,
                   "clearway replay: %s: %s, so there is nothing to check; expected a drive of at least one "
                   "second (a state hash is taken every %u steps)\n",
                   opt.replay.c_str(),
                   recording.steps.empty() ? "the recording has no steps" : "the recording has no state hash",
                   static_cast<unsigned>(cw::game::kHashEverySteps));
      return 1;
    }
    opt.scene = setup.scene;
    if (!opt.algorithm_given) (void)cw::visibility::parse_algorithm(setup.algorithm, opt.algorithm);
  }
  // At the wheel in a window: the only place a drive can be recorded, and where the settings file applies.
  const bool drive = opt.command == "play" && !opt.headless && !opt.autopilot && !opt.scene.empty();
  if (!opt.record.empty() && !drive) {
    usage_error(
        "--record: records a drive at the wheel: 'clearway play --record FILE' in a window, without "
        "--autopilot, --headless or --smoke");
  }

  if (!opt.headless && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    std::fprintf(stderr,
                 "clearway: no display (DISPLAY is unset), so no window can open.\n"
                 "Run 'clearway --headless' to render off-screen, or start it under 'xvfb-run -a'.\n");
    return 2;
  }

  // At the wheel in a window, the settings file gives what the command line does not: the window, the
  // scene, the vehicle, the algorithm and the traffic density. A malformed file is reported, its
  // defaults are used, and it is left as it is (not saved over).
  cw::hud::Settings settings;
  std::string settings_path;
  if (drive) {
    settings_path = cw::hud::default_settings_path();
    const cw::hud::SettingsLoad sl = cw::hud::load_settings(settings_path);
    settings = sl.settings;
    if (!sl.error.empty()) {
      std::fprintf(stderr, "clearway: %s\n", sl.error.c_str());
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
    if (!opt.algorithm_given) (void)cw::visibility::parse_algorithm(settings.algorithm, opt.algorithm);
    settings.width = opt.width;
    settings.height = opt.height;
    if (!opt.camera.empty()) settings.camera = opt.camera;
    setup.scene = opt.scene;
    setup.vehicle = opt.vehicle;
    setup.algorithm = cw::visibility::to_string(opt.algorithm);
    if (settings.traffic_density && !opt.scene_given) setup.cars_per_km_per_lane = *settings.traffic_density;
  }

  cw::gfx::ContextDesc desc;
  desc.width = opt.width;
  desc.height = opt.height;
  desc.headless = opt.headless;
  desc.vsync = settings.vsync;
  desc.fullscreen = drive && settings.fullscreen;
  std::string error;
  auto gl = cw::gfx::GlContext::create(desc, error);
  if (!gl) {
    std::fprintf(stderr, "clearway: %s\n", error.c_str());
    return 1;
  }

  if (drive) {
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

  // Either a road scene or the smoke demo; both run one frame of their World per call.
  std::unique_ptr<cw::game::DemoScene> demo_scene;
  std::unique_ptr<cw::game::RoadScene> road_scene;
  if (opt.scene.empty()) {
    cw::game::DemoOptions demo;
    demo.seed = opt.seed;
    demo.cars = static_cast<std::uint32_t>(opt.cars);
    demo.algorithm = opt.algorithm;
    demo.shading = opt.shading;
    demo_scene = cw::game::DemoScene::create(*gl, demo, error);
  } else {
    // Headless runs and `demo` use the autopilot unless the scripted driver takes the wheel; a replay
    // drives what was recorded.
    if (opt.command != "replay" && !opt.scripted) setup.vehicle.clear();
    road_scene = cw::game::build_scene(*gl, setup, opt.algorithm, error);
    if (road_scene) road_scene->set_shading(opt.shading);
  }
  if (!demo_scene && !road_scene) {
    std::fprintf(stderr, "clearway: %s\n", error.c_str());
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
    gl->bind_target();
    if (!cw::gfx::write_png(path, gl->width(), gl->height(), gl->read_rgba(), error)) {
      std::fprintf(stderr, "clearway: %s\n", error.c_str());
      return false;
    }
    written.push_back(path);
    return true;
  };
  std::printf("clearway: %s, %dx%d, GL renderer: %s\n", gl->origin().c_str(), gl->width(), gl->height(),
              gl->renderer().c_str());
  if (opt.command == "replay") return replay(*gl, *road_scene, recording, opt.replay, png);
  // The scripted driver sets the player's controls before every fixed step, as a player's input does.
  cw::game::ScriptedDriver driver;
  if (opt.scripted && road_scene) {
    cw::game::RoadScene* scene = road_scene.get();
    road_scene->set_step_hooks(
        {[&driver, scene](std::uint64_t) { scene->set_player_controls(driver.step(*scene, 1.0 / 120.0)); }, {}});
  }
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  std::uint64_t k = 0;
  for (; frames < 0 || static_cast<long>(k) < frames; ++k) {
    if (gl->should_close()) break;
    std::int64_t dt_ns = frame_ns_60hz(k);
    if (!opt.headless) {
      const auto now = std::chrono::steady_clock::now();
      dt_ns = k == 0 ? dt_ns : std::chrono::duration_cast<std::chrono::nanoseconds>(now - last).count();
      last = now;
    }
    run_frame(dt_ns);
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
      if (!save((std::filesystem::path(opt.out) / name).string())) return 1;
    }
    if (opt.screenshot_at == static_cast<long>(k) &&
        !save((std::filesystem::path(opt.out) / ("frame_" + std::to_string(k) + ".png")).string())) {
      return 1;
    }
    if (!png.empty() && frames >= 0 && static_cast<long>(k) + 1 == frames && !save(png)) return 1;
    gl->present();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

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
  if (opt.print_schedule) std::fputs(world.schedule().describe().c_str(), stdout);
  return 0;
}
