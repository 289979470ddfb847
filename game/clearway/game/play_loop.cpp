#include "clearway/game/play_loop.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <cstdio>
#include <memory>

#include "clearway/ecs/world.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/hud/hud.hpp"
#include "clearway/input/device_manager.hpp"
#include "clearway/input/glfw_input.hpp"
#include "clearway/input/hid_backend.hpp"
#include "clearway/input/input_config.hpp"
#include "clearway/game/frame_loop.hpp"
#include "clearway/game/lap_timer.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game {
namespace {

// SIGINT (Ctrl-C) and SIGTERM end the drive at the next frame, as closing the window does, so the
// recording gets its end line and the settings are saved.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

std::vector<std::string> json_stems_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The index of `name` in `list`, appending it when missing (a scene file given on the command line).
int index_in(std::vector<std::string>& list, const std::string& name) {
  const auto it = std::find(list.begin(), list.end(), name);
  if (it != list.end()) return static_cast<int>(it - list.begin());
  list.push_back(name);
  return static_cast<int>(list.size()) - 1;
}

// The HUD's algorithm choice (an index into visibility::kAlgorithms), kept in range.
visibility::Algorithm chosen_algorithm(const hud::HudControls& controls) {
  return visibility::kAlgorithms[static_cast<std::size_t>(
      std::clamp(controls.algorithm, 0, static_cast<int>(visibility::kAlgorithms.size()) - 1))];
}

}  // namespace

Result<std::unique_ptr<RoadScene>> build_scene(gfx::GlContext& gl, const DriveSetup& setup,
                                               visibility::Algorithm algorithm, double* scene_density) {
  SceneDesc desc;
  if (Status st = resolve_scene(setup.scene, desc); !st) return st;
  if (scene_density) *scene_density = desc.cars_per_km_per_lane;
  RoadSceneOptions ro = setup.scene_options();
  ro.algorithm = algorithm;
  const auto t0 = std::chrono::steady_clock::now();
  Result<std::unique_ptr<RoadScene>> scene = RoadScene::create(gl, desc, ro);
  if (scene) {
    std::printf("clearway: scene '%s' (%s): %u tiles, %u props, %u cars, built in %.2f s\n",
                desc.name.c_str(), desc.road.c_str(), (*scene)->tiles(), (*scene)->props(), (*scene)->cars(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if ((*scene)->traffic_source() == TrafficSource::sumo)
      std::printf("clearway: traffic: %s; its cars appear after the first exchange (0.1 s)\n",
                  (*scene)->traffic_description().c_str());
  }
  return scene;
}

std::vector<std::string> shipped_scenes() {
  return json_stems_in(std::filesystem::path(assets_dir()) / "scenes");
}
std::vector<std::string> shipped_vehicles() {
  return json_stems_in(std::filesystem::path(assets_dir()) / "vehicles");
}

int run_play(gfx::GlContext& gl, const PlayOptions& options) {
  // Input: the calibration file (defaults when missing; a malformed one is reported and not used).
  const input::InputConfigLoad cfg = input::load_input_config(input::default_config_path());
  std::unique_ptr<input::HidBackend> hid = gl.window() ? input::make_hidapi_backend() : nullptr;
  input::InputDeviceManager devices(hid.get(), cfg.config);

  hud::Hud hud;
  hud::HudModel model;
  std::vector<ecs::SystemStats> stats;  // the schedule's timings, refilled in place every frame
  hud::HudControls controls;
  const Status hud_started = options.hud ? hud.init(gl.window()) : Status::ok();
  const bool have_hud = options.hud && hud_started;
  if (!hud_started) std::fprintf(stderr, "clearway: no HUD: %s\n", hud_started.message().c_str());
  if (!cfg.status) {
    std::fprintf(stderr, "clearway: %s\n", cfg.status.message().c_str());
    model.notify(cfg.status.message(), 8.0);
  }
  DriveSetup setup = options.setup;
  hud::Settings settings = options.settings;
  hud::apply_settings(settings, controls);
  model.scenes = shipped_scenes();
  model.vehicles = shipped_vehicles();
  controls.scene = index_in(model.scenes, setup.scene);
  controls.vehicle = index_in(model.vehicles, setup.vehicle);
  double scene_density = 0.0;
  Result<std::unique_ptr<RoadScene>> built = build_scene(gl, setup, options.algorithm, &scene_density);
  if (!built) {
    std::fprintf(stderr, "clearway: %s\n", built.message().c_str());
    return 1;
  }
  std::unique_ptr<RoadScene> scene_owner = std::move(*built);
  RoadScene* scene = scene_owner.get();
  scene->set_shading(options.shading);
  if (scene->traffic_source() == TrafficSource::sumo) model.notify("Traffic: " + scene->traffic_description(), 6.0);
  const visibility::CullParams& p0 = scene->cull_params();
  controls.algorithm = static_cast<int>(p0.algorithm);
  controls.threshold_level = p0.cascade.level;
  controls.lookahead = p0.lookahead.enabled;
  controls.budget = p0.budget;
  controls.budget_ms = static_cast<float>(p0.budget_config.budget_ms);
  controls.camera = std::clamp(controls.camera, 0, kCameraModes - 1);
  controls.traffic_density =
      static_cast<float>(setup.cars_per_km_per_lane >= 0.0 ? setup.cars_per_km_per_lane : scene_density);
  float applied_density = controls.traffic_density;
  bool applied_vsync = controls.vsync;
  gl.set_vsync(controls.vsync);
  gl.set_fullscreen(controls.fullscreen);
  bool density_notice_shown = false;
  int laps_seen = 0;

  // The driver's input reaches the car one fixed step at a time through the recorder, recording or not,
  // so that a replay hands every step exactly what it had here.
  DriveRecorder recorder;
  recorder.attach(*scene);
  if (!options.record.empty()) {
    if (Status st = recorder.open(options.record, setup.header()); !st) {
      std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
      return 1;
    }
    std::printf("clearway: recording the drive to %s\n", options.record.c_str());
  }
  auto end_recording = [&]() -> bool {
    if (!recorder.recording()) return true;
    const std::uint32_t n = recorder.recorded_steps();
    if (const Status st = recorder.close(); !st) {
      std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
      model.notify(st.message(), 8.0);
      return false;
    }
    std::printf("clearway: recorded %u steps (%.1f s) to %s\n", n, static_cast<double>(n) / kStepHz,
                options.record.c_str());
    return true;
  };
  auto save = [&] {
    hud::store_settings(controls, static_cast<float>(scene_density), settings);
    settings.scene = setup.scene;
    settings.vehicle = setup.vehicle;
    if (options.settings_path.empty()) return;
    if (const Status st = hud::save_settings(options.settings_path, settings); !st)
      std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
  };

  bool paused = false;
  bool failed = false;
  double now_s = 0.0;  // s since the drive began, for the devices' and the notices' timing
  g_stop_signal = 0;
  const auto old_int = std::signal(SIGINT, on_stop_signal);
  const auto old_term = std::signal(SIGTERM, on_stop_signal);
  // Frames take the wall time since the previous one, at most 0.25 s.
  FrameLoopOptions lo;
  lo.clock = FrameClock::wall;
  lo.frames = options.frames;
  lo.gl = &gl;
  FrameLoop loop(lo);
  FrameHooks hooks;
  // Before each frame: the driver's input, the HUD's choices onto the scene, a restart.
  hooks.before = [&](FrameInfo& f) {
    if (g_stop_signal) {
      std::printf("clearway: %s: ending the drive\n", g_stop_signal == SIGINT ? "interrupted" : "terminated");
      return false;
    }
    const long k = static_cast<long>(f.index);
    const double dt = f.dt_s;
    now_s = loop.elapsed_s();

    input::PolledDevices polled;
    if (gl.window()) polled = input::poll_glfw_devices(gl.window());
    if (have_hud && hud.wants_keyboard()) polled.keys = {};
    const input::DriverInput in = devices.update(polled, now_s, static_cast<float>(dt));
    if (in.pause) paused = !paused;
    if (in.camera_next || in.camera_prev) {
      controls.camera = (controls.camera + (in.camera_next ? 1 : kCameraModes - 1)) % kCameraModes;
    }
    recorder.set_frame_input(in);
    // Force feedback: the front tyres' aligning torque (physics: + turns left) as a rim torque (+ clockwise).
    devices.send_aligning_torque(-scene->steering_torque_nm());

    // The HUD's toggles act on the scene.
    if (options.on_frame) options.on_frame(k, controls, *scene);
    // The pause menu's restart: the chosen scene and vehicle, the same seed; a recording ends here.
    if (controls.restart_requested) {
      controls.restart_requested = false;
      DriveSetup next = setup;
      next.scene = model.scenes[static_cast<std::size_t>(
          std::clamp(controls.scene, 0, static_cast<int>(model.scenes.size()) - 1))];
      next.vehicle = model.vehicles[static_cast<std::size_t>(
          std::clamp(controls.vehicle, 0, static_cast<int>(model.vehicles.size()) - 1))];
      next.cars_per_km_per_lane = -1.0;
      const bool overridden =
          next.scene == setup.scene && controls.traffic_density != static_cast<float>(scene_density);
      if (overridden) next.cars_per_km_per_lane = controls.traffic_density;
      const bool was_recording = recorder.recording();
      if (!end_recording()) return false;
      if (was_recording) model.notify("Recording ended at the restart: " + options.record, 6.0);
      recorder.detach();
      double density = 0.0;
      Result<std::unique_ptr<RoadScene>> fresh = build_scene(gl, next, chosen_algorithm(controls), &density);
      if (fresh) {
        scene_owner = std::move(*fresh);
        scene = scene_owner.get();
        scene->set_shading(options.shading);
        setup = next;
        scene_density = density;
        if (!overridden) controls.traffic_density = static_cast<float>(density);
        applied_density = controls.traffic_density;
        paused = false;
        laps_seen = 0;
        loop.restart_clock();  // the time spent building is not driving time
        model.notify("Restarted: " + setup.scene + ", " + setup.vehicle, 4.0);
        save();
      } else {
        std::fprintf(stderr, "clearway: %s\n", fresh.message().c_str());
        model.notify("Cannot restart: " + fresh.message(), 8.0);
      }
      recorder.attach(*scene);
    }
    // The traffic slider acts at once, except while recording: a recording holds one density.
    if (controls.traffic_density != applied_density) {
      if (recorder.recording()) {
        if (!density_notice_shown)
          model.notify("The traffic density is fixed while recording; restart to change it", 6.0);
        density_notice_shown = true;
      } else if (scene->set_traffic_density(controls.traffic_density)) {
        applied_density = controls.traffic_density;
      } else if (scene->traffic_source() == TrafficSource::sumo) {
        model.notify("SUMO's routes set its traffic density (the scene's .rou.xml)", 6.0);
        applied_density = controls.traffic_density;
      } else {
        model.notify("This drive started without traffic: restart (pause menu) to add it", 6.0);
        applied_density = controls.traffic_density;
      }
    }
    if (controls.vsync != applied_vsync) {
      gl.set_vsync(controls.vsync);
      applied_vsync = controls.vsync;
    }
    if (controls.fullscreen != gl.fullscreen()) {
      gl.set_fullscreen(controls.fullscreen);
      controls.fullscreen = gl.fullscreen();  // stays windowed where there is no monitor to fill
    }

    visibility::CullParams& p = scene->cull_params();
    p.algorithm = chosen_algorithm(controls);
    p.cascade.level = std::clamp(controls.threshold_level, 1, 4);
    p.lookahead.enabled = controls.lookahead;
    p.budget = controls.budget;
    p.budget_config.budget_ms = controls.budget_ms;
    scene->set_lod(controls.lod);
    scene->set_wireframe_boxes(controls.wireframe_boxes);
    scene->set_camera(static_cast<CameraMode>(std::clamp(controls.camera, 0, kCameraModes - 1)));
    if (controls.resume_requested) paused = false;
    controls.resume_requested = false;
    if (controls.quit_requested) return false;
    if (paused) f.sim_ns = 0;
    return true;
  };
  // After each frame: the HUD over it, and the screenshot.
  std::string traffic_failure;  // said once per drive
  hooks.after = [&](const FrameInfo& f) {
    const long k = static_cast<long>(f.index);
    const double dt = f.dt_s;
    const double frame_ms = f.frame_ms;
    visibility::CullParams& p = scene->cull_params();
    if (const std::string why = scene->traffic_failure(); !why.empty() && why != traffic_failure) {
      traffic_failure = why;
      std::fprintf(stderr, "clearway: %s\n", why.c_str());
      model.notify(why, 10.0);
    }

    if (have_hud) {
      model.now_s = now_s;
      model.paused = paused;
      model.speed_kmh = static_cast<float>(scene->ego_speed_kmh());
      model.gear = scene->player_gear();
      model.rpm = static_cast<float>(scene->player_rpm());
      model.traffic_density = applied_density;
      model.traffic_source.clear();
      if (scene->traffic_source() == TrafficSource::sumo)
        model.traffic_source = "SUMO, " + std::to_string(scene->cars()) + " cars";
      if (const LapTimer* lap = scene->laps(); !lap) {
        model.lap.reset();
      } else {
        // Filled in place: the splits keep their capacity from frame to frame.
        hud::LapTimes& t = model.lap ? *model.lap : model.lap.emplace();
        const double sim = scene->sim_time_s();
        t.current_s = lap->current_s(sim);
        t.last_s = lap->last_s();
        t.best_s = lap->best_s();
        t.checkpoint = lap->checkpoint();
        t.checkpoints = lap->checkpoints();
        t.splits_s = lap->splits_s();
        if (lap->laps() != laps_seen) {
          laps_seen = lap->laps();
          char b[96];
          std::snprintf(b, sizeof b, "Lap %d: %.2f s%s - back to the start", laps_seen, lap->last_s(),
                        lap->last_s() <= lap->best_s() ? " (best)" : "");
          model.notify(b, 6.0);
        }
      }
      model.frame_times.push(static_cast<float>(frame_ms));
      model.fps = dt > 0 ? static_cast<float>(1.0 / dt) : 0.0f;
      // Rows are overwritten in place: their strings keep their capacity from frame to frame.
      scene->world().schedule().stats(stats);
      model.systems.resize(stats.size());
      for (std::size_t i = 0; i < stats.size(); ++i) {
        hud::SystemTiming& row = model.systems[i];
        row.name = stats[i].name;
        row.phase = ecs::to_string(stats[i].phase);
        row.mean_ms = stats[i].mean_ms;
        row.max_ms = stats[i].max_ms;
        row.ran = stats[i].last == ecs::RunState::ran;
      }
      const visibility::FrameMetrics m = scene->metrics();
      model.culling.algorithm = visibility::to_string(p.algorithm);
      model.culling.queries = m.queries;
      model.culling.rendered_objects = m.rendered_objects;
      model.culling.visible_objects = -1;
      model.culling.pixel_error = -1.0;
      model.culling.pixel_error_px = -1;
      model.culling.ssim = -1.0;
      model.culling.popping = -1;
      model.culling.cull_ms = m.cull_ms;
      model.culling.wait_ms = m.wait_ms;
      model.culling.lookahead_m = static_cast<float>(scene->cull_stats().lookahead_m);
      model.culling.threshold_level = scene->cull_stats().threshold_level;
      if (!controls.ground_truth_overlay) model.culling.history.clear();
      if (controls.ground_truth_overlay) {
        visibility::FrameMetrics t = m;
        if (scene->measure_truth(t)) {
          model.culling.visible_objects = t.visible_objects;
          model.culling.pixel_error = t.pixel_error;
          model.culling.pixel_error_px = std::lround(t.pixel_error * gl.width() * gl.height());
          model.culling.ssim = t.ssim;
          model.culling.popping = t.popping_events;
          model.culling.history.push(t.pixel_error, t.ssim);
        }
      }
      if (const std::string_view n = devices.notice(now_s); !n.empty()) {
        if (model.notices.empty() || model.notices.back().text != n) model.notify(std::string(n), 5.0);
      }
      model.input_device = devices.device_name();
      model.expire_notices();
      // The HUD is drawn at the window's resolution, over the frame scaled to it.
      gl.show_frame();
      int fw = 0, fh = 0;
      gl.framebuffer_size(fw, fh);
      hud.frame(model, controls, fw, fh, dt);
    }
    if (!options.screenshot.empty() && options.frames >= 0 && k + 1 == options.frames) {
      if (!have_hud) gl.show_frame();  // else the HUD is already drawn over the shown frame
      int sw = 0, sh = 0;
      const std::vector<std::uint8_t> shown = gl.read_shown_rgba(sw, sh);
      if (const Status st = gfx::write_png(options.screenshot, sw, sh, shown); !st) {
        std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
        failed = true;
        return false;
      }
      std::printf("clearway: wrote %s\n", options.screenshot.c_str());
    }
    return true;
  };
  const long k = static_cast<long>(loop.run([&](std::int64_t ns) { scene->frame(ns); }, hooks));
  if (failed) {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
    return 1;
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  devices.release_force();
  const bool recorded = end_recording();
  recorder.detach();
  save();
  const double wall = loop.elapsed_s();
  std::printf("clearway: played %ld frames in %.1f s, %u resets\n", k, wall, scene->resets());
  return recorded ? 0 : 1;
}

}  // namespace cw::game
