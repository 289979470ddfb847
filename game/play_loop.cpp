#include "play_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "ecs/world.hpp"
#include "gfx/gl_context.hpp"
#include "gfx/image_io.hpp"
#include "hud/hud.hpp"
#include "input/device_manager.hpp"
#include "input/glfw_input.hpp"
#include "input/hid_backend.hpp"
#include "input/input_config.hpp"
#include "replay.hpp"
#include "road_scene.hpp"
#include "visibility/culler.hpp"
#include "visibility/metrics.hpp"

namespace cw::game {

int run_play(gfx::GlContext& gl, RoadScene& scene, const PlayOptions& options) {
  using Clock = std::chrono::steady_clock;
  // Input: the calibration file (defaults when missing; a malformed one is reported and not used).
  const input::InputConfigLoad cfg = input::load_input_config(input::default_config_path());
  std::unique_ptr<input::HidBackend> hid = gl.window() ? input::make_hidapi_backend() : nullptr;
  input::InputDeviceManager devices(hid.get(), cfg.config);

  hud::Hud hud;
  hud::HudModel model;
  hud::HudControls controls;
  std::string error;
  const bool have_hud = options.hud && hud.init(gl.window(), error);
  if (options.hud && !have_hud) std::fprintf(stderr, "clearway: no HUD: %s\n", error.c_str());
  if (!cfg.error.empty()) {
    std::fprintf(stderr, "clearway: %s\n", cfg.error.c_str());
    model.notify(cfg.error, 8.0);
  }
  const visibility::CullParams& p0 = scene.cull_params();
  controls.algorithm = static_cast<int>(p0.algorithm);
  controls.threshold_level = p0.cascade.level;
  controls.lookahead = p0.lookahead.enabled;
  controls.budget = p0.budget;
  controls.budget_ms = static_cast<float>(p0.budget_config.budget_ms);
  controls.camera = static_cast<int>(scene.camera());

  // The driver's input reaches the car one fixed step at a time through the recorder, recording or not,
  // so that a replay hands every step exactly what it had here.
  DriveRecorder recorder;
  recorder.attach(scene);
  if (!options.record.empty()) {
    if (!recorder.open(options.record, options.record_header, error)) {
      std::fprintf(stderr, "clearway: %s\n", error.c_str());
      return 1;
    }
    std::printf("clearway: recording the drive to %s\n", options.record.c_str());
  }

  const auto start = Clock::now();
  auto last = start;
  bool paused = false;
  long k = 0;
  for (; options.frames < 0 || k < options.frames; ++k) {
    if (gl.should_close()) break;
    const auto now = Clock::now();
    const double now_s = std::chrono::duration<double>(now - start).count();
    const double dt = k == 0 ? 1.0 / 60.0 : std::chrono::duration<double>(now - last).count();
    last = now;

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
    devices.send_aligning_torque(-scene.steering_torque_nm());

    // The HUD's toggles act on the scene.
    visibility::CullParams& p = scene.cull_params();
    p.algorithm = static_cast<visibility::Algorithm>(std::clamp(controls.algorithm, 0, 6));
    p.cascade.level = std::clamp(controls.threshold_level, 1, 4);
    p.lookahead.enabled = controls.lookahead;
    p.budget = controls.budget;
    p.budget_config.budget_ms = controls.budget_ms;
    scene.set_lod(controls.lod);
    scene.set_camera(static_cast<CameraMode>(std::clamp(controls.camera, 0, kCameraModes - 1)));
    if (controls.resume_requested) paused = false;
    controls.resume_requested = false;
    if (controls.quit_requested) break;
    controls.restart_requested = false;  // the scene menu: restarting is not wired yet

    const auto t0 = Clock::now();
    scene.frame(paused ? 0 : static_cast<std::int64_t>(std::min(dt, 0.25) * 1e9));
    const double frame_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

    if (have_hud) {
      model.now_s = now_s;
      model.paused = paused;
      model.speed_kmh = static_cast<float>(scene.ego_speed_kmh());
      model.gear = scene.player_gear();
      model.rpm = static_cast<float>(scene.player_rpm());
      model.frame_times.push(static_cast<float>(frame_ms));
      model.fps = dt > 0 ? static_cast<float>(1.0 / dt) : 0.0f;
      // Rows are overwritten in place: their strings keep their capacity from frame to frame.
      const std::vector<ecs::SystemStats> stats = scene.world().schedule().stats();
      model.systems.resize(stats.size());
      for (std::size_t i = 0; i < stats.size(); ++i) {
        hud::SystemTiming& row = model.systems[i];
        row.name = stats[i].name;
        row.phase = ecs::to_string(stats[i].phase);
        row.mean_ms = stats[i].mean_ms;
        row.max_ms = stats[i].max_ms;
        row.ran = stats[i].last == ecs::RunState::ran;
      }
      const visibility::FrameMetrics m = scene.metrics();
      model.culling.algorithm = visibility::to_string(p.algorithm);
      model.culling.queries = m.queries;
      model.culling.rendered_objects = m.rendered_objects;
      model.culling.visible_objects = -1;
      model.culling.pixel_error = -1.0;
      model.culling.cull_ms = m.cull_ms;
      model.culling.wait_ms = m.wait_ms;
      model.culling.lookahead_m = static_cast<float>(scene.cull_stats().lookahead_m);
      model.culling.threshold_level = scene.cull_stats().threshold_level;
      if (controls.ground_truth_overlay) {
        visibility::FrameMetrics t = m;
        if (scene.measure_truth(t, error)) {
          model.culling.visible_objects = t.visible_objects;
          model.culling.pixel_error = t.pixel_error;
        }
      }
      if (const std::string_view n = devices.notice(now_s); !n.empty()) {
        if (model.notices.empty() || model.notices.back().text != n) model.notify(std::string(n), 5.0);
      }
      model.input_device = devices.device_name();
      model.expire_notices();
      gl.bind_target();
      hud.frame(model, controls, gl.width(), gl.height(), dt);
    }
    if (!options.screenshot.empty() && options.frames >= 0 && k + 1 == options.frames) {
      gl.bind_target();
      if (!gfx::write_png(options.screenshot, gl.width(), gl.height(), gl.read_rgba(), error)) {
        std::fprintf(stderr, "clearway: %s\n", error.c_str());
        return 1;
      }
      std::printf("clearway: wrote %s\n", options.screenshot.c_str());
    }
    gl.present();
  }
  devices.release_force();
  if (recorder.recording()) {
    const std::uint32_t n = recorder.recorded_steps();
    if (const std::string e = recorder.close(); !e.empty()) {
      std::fprintf(stderr, "clearway: %s\n", e.c_str());
      return 1;
    }
    std::printf("clearway: recorded %u steps (%.1f s) to %s\n", n, n / 120.0, options.record.c_str());
  }
  recorder.detach();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("clearway: played %ld frames in %.1f s, %u resets\n", k, wall, scene.resets());
  return 0;
}

}  // namespace cw::game
