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

namespace {

// One `clearway play` session: the devices, the HUD and its model, the scene (rebuilt by a restart) and
// the recorder; before_frame() and after_frame() are the frame loop's hooks.
class PlaySession {
 public:
  PlaySession(gfx::GlContext& gl, const PlayOptions& options)
      : gl_(gl),
        options_(options),
        cfg_(input::load_input_config(input::default_config_path())),
        hid_(gl.window() ? input::make_hidapi_backend() : nullptr),
        devices_(hid_.get(), cfg_.config),
        setup_(options.setup),
        settings_(options.settings),
        loop_(loop_options(gl, options)) {}

  int run();

 private:
  static FrameLoopOptions loop_options(gfx::GlContext& gl, const PlayOptions& options) {
    // Frames take the wall time since the previous one, at most 0.25 s.
    FrameLoopOptions lo;
    lo.clock = FrameClock::wall;
    lo.frames = options.frames;
    lo.gl = &gl;
    return lo;
  }

  Status start();
  bool before_frame(FrameInfo& f);
  bool restart();  // false when the drive must end (its recording could not be closed)
  void apply_traffic_density();
  void apply_controls();
  bool after_frame(const FrameInfo& f);
  void fill_model(double dt, double frame_ms);
  void fill_lap();
  void fill_culling();
  bool write_screenshot();
  bool end_recording();
  void save();

  gfx::GlContext& gl_;
  const PlayOptions& options_;
  // Input: the calibration file (defaults when missing; a malformed one is reported and not used).
  const input::InputConfigLoad cfg_;
  std::unique_ptr<input::HidBackend> hid_;
  input::InputDeviceManager devices_;
  hud::Hud hud_;
  hud::HudModel model_;
  std::vector<ecs::SystemStats> stats_;  // the schedule's timings, refilled in place every frame
  hud::HudControls controls_;
  bool have_hud_ = false;
  DriveSetup setup_;
  hud::Settings settings_;
  double scene_density_ = 0.0;  // the scene file's, cars/km/lane
  std::unique_ptr<RoadScene> scene_;
  float applied_density_ = 0.0f;
  bool applied_vsync_ = false;
  bool density_notice_shown_ = false;
  int laps_seen_ = 0;
  // The driver's input reaches the car one fixed step at a time through the recorder, recording or not,
  // so that a replay hands every step exactly what it had here.
  DriveRecorder recorder_;
  bool paused_ = false;
  bool failed_ = false;
  double now_s_ = 0.0;           // s since the drive began, for the devices' and the notices' timing
  std::string traffic_failure_;  // said once per drive
  FrameLoop loop_;
};

Status PlaySession::start() {
  const Status hud_started = options_.hud ? hud_.init(gl_.window()) : Status::ok();
  have_hud_ = options_.hud && hud_started;
  if (!hud_started) std::fprintf(stderr, "clearway: no HUD: %s\n", hud_started.message().c_str());
  if (!cfg_.status) {
    std::fprintf(stderr, "clearway: %s\n", cfg_.status.message().c_str());
    model_.notify(cfg_.status.message(), 8.0);
  }
  hud::apply_settings(settings_, controls_);
  model_.scenes = shipped_scenes();
  model_.vehicles = shipped_vehicles();
  controls_.scene = index_in(model_.scenes, setup_.scene);
  controls_.vehicle = index_in(model_.vehicles, setup_.vehicle);
  Result<std::unique_ptr<RoadScene>> built = build_scene(gl_, setup_, options_.algorithm, &scene_density_);
  if (!built) return built.status();
  scene_ = std::move(*built);
  scene_->set_shading(options_.shading);
  if (scene_->traffic_source() == TrafficSource::sumo)
    model_.notify("Traffic: " + scene_->traffic_description(), 6.0);
  const visibility::CullParams& p0 = scene_->cull_params();
  controls_.algorithm = static_cast<int>(p0.algorithm);
  controls_.threshold_level = p0.cascade.level;
  controls_.lookahead = p0.lookahead.enabled;
  controls_.budget = p0.budget;
  controls_.budget_ms = static_cast<float>(p0.budget_config.budget_ms);
  controls_.camera = std::clamp(controls_.camera, 0, kCameraModes - 1);
  controls_.traffic_density =
      static_cast<float>(setup_.cars_per_km_per_lane >= 0.0 ? setup_.cars_per_km_per_lane : scene_density_);
  applied_density_ = controls_.traffic_density;
  applied_vsync_ = controls_.vsync;
  gl_.set_vsync(controls_.vsync);
  gl_.set_fullscreen(controls_.fullscreen);

  recorder_.attach(*scene_);
  if (!options_.record.empty()) {
    if (Status st = recorder_.open(options_.record, setup_.header()); !st) return st;
    std::printf("clearway: recording the drive to %s\n", options_.record.c_str());
  }
  return Status::ok();
}

bool PlaySession::end_recording() {
  if (!recorder_.recording()) return true;
  const std::uint32_t n = recorder_.recorded_steps();
  if (const Status st = recorder_.close(); !st) {
    std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
    model_.notify(st.message(), 8.0);
    return false;
  }
  std::printf("clearway: recorded %u steps (%.1f s) to %s\n", n, static_cast<double>(n) / kStepHz,
              options_.record.c_str());
  return true;
}

void PlaySession::save() {
  hud::store_settings(controls_, static_cast<float>(scene_density_), settings_);
  settings_.scene = setup_.scene;
  settings_.vehicle = setup_.vehicle;
  if (options_.settings_path.empty()) return;
  if (const Status st = hud::save_settings(options_.settings_path, settings_); !st)
    std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
}

// Before each frame: the driver's input, the HUD's choices onto the scene, a restart.
bool PlaySession::before_frame(FrameInfo& f) {
  if (g_stop_signal) {
    std::printf("clearway: %s: ending the drive\n", g_stop_signal == SIGINT ? "interrupted" : "terminated");
    return false;
  }
  const long k = static_cast<long>(f.index);
  const double dt = f.dt_s;
  now_s_ = loop_.elapsed_s();

  input::PolledDevices polled;
  if (gl_.window()) polled = input::poll_glfw_devices(gl_.window());
  if (have_hud_ && hud_.wants_keyboard()) polled.keys = {};
  const input::DriverInput in = devices_.update(polled, now_s_, static_cast<float>(dt));
  if (in.pause) paused_ = !paused_;
  if (in.camera_next || in.camera_prev) {
    controls_.camera = (controls_.camera + (in.camera_next ? 1 : kCameraModes - 1)) % kCameraModes;
  }
  recorder_.set_frame_input(in);
  // Force feedback: the front tyres' aligning torque (physics: + turns left) as a rim torque (+ clockwise).
  devices_.send_aligning_torque(-scene_->steering_torque_nm());

  // The HUD's toggles act on the scene.
  if (options_.on_frame) options_.on_frame(k, controls_, *scene_);
  if (controls_.restart_requested && !restart()) return false;
  apply_traffic_density();
  apply_controls();
  if (controls_.resume_requested) paused_ = false;
  controls_.resume_requested = false;
  if (controls_.quit_requested) return false;
  if (paused_) f.sim_ns = 0;
  return true;
}

// The pause menu's restart: the chosen scene and vehicle, the same seed; a recording ends here.
bool PlaySession::restart() {
  controls_.restart_requested = false;
  DriveSetup next = setup_;
  next.scene = model_.scenes[static_cast<std::size_t>(
      std::clamp(controls_.scene, 0, static_cast<int>(model_.scenes.size()) - 1))];
  next.vehicle = model_.vehicles[static_cast<std::size_t>(
      std::clamp(controls_.vehicle, 0, static_cast<int>(model_.vehicles.size()) - 1))];
  next.cars_per_km_per_lane = -1.0;
  const bool overridden =
      next.scene == setup_.scene && controls_.traffic_density != static_cast<float>(scene_density_);
  if (overridden) next.cars_per_km_per_lane = controls_.traffic_density;
  const bool was_recording = recorder_.recording();
  if (!end_recording()) return false;
  if (was_recording) model_.notify("Recording ended at the restart: " + options_.record, 6.0);
  recorder_.detach();
  double density = 0.0;
  Result<std::unique_ptr<RoadScene>> fresh = build_scene(gl_, next, chosen_algorithm(controls_), &density);
  if (fresh) {
    scene_ = std::move(*fresh);
    scene_->set_shading(options_.shading);
    setup_ = next;
    scene_density_ = density;
    if (!overridden) controls_.traffic_density = static_cast<float>(density);
    applied_density_ = controls_.traffic_density;
    paused_ = false;
    laps_seen_ = 0;
    loop_.restart_clock();  // the time spent building is not driving time
    model_.notify("Restarted: " + setup_.scene + ", " + setup_.vehicle, 4.0);
    save();
  } else {
    std::fprintf(stderr, "clearway: %s\n", fresh.message().c_str());
    model_.notify("Cannot restart: " + fresh.message(), 8.0);
  }
  recorder_.attach(*scene_);
  return true;
}

// The traffic slider acts at once, except while recording: a recording holds one density.
void PlaySession::apply_traffic_density() {
  if (controls_.traffic_density == applied_density_) return;
  if (recorder_.recording()) {
    if (!density_notice_shown_)
      model_.notify("The traffic density is fixed while recording; restart to change it", 6.0);
    density_notice_shown_ = true;
  } else if (scene_->set_traffic_density(controls_.traffic_density)) {
    applied_density_ = controls_.traffic_density;
  } else if (scene_->traffic_source() == TrafficSource::sumo) {
    model_.notify("SUMO's routes set its traffic density (the scene's .rou.xml)", 6.0);
    applied_density_ = controls_.traffic_density;
  } else {
    model_.notify("This drive started without traffic: restart (pause menu) to add it", 6.0);
    applied_density_ = controls_.traffic_density;
  }
}

// The display and culling toggles onto the context and the scene.
void PlaySession::apply_controls() {
  if (controls_.vsync != applied_vsync_) {
    gl_.set_vsync(controls_.vsync);
    applied_vsync_ = controls_.vsync;
  }
  if (controls_.fullscreen != gl_.fullscreen()) {
    gl_.set_fullscreen(controls_.fullscreen);
    controls_.fullscreen = gl_.fullscreen();  // stays windowed where there is no monitor to fill
  }
  visibility::CullParams& p = scene_->cull_params();
  p.algorithm = chosen_algorithm(controls_);
  p.cascade.level = std::clamp(controls_.threshold_level, 1, 4);
  p.lookahead.enabled = controls_.lookahead;
  p.budget = controls_.budget;
  p.budget_config.budget_ms = controls_.budget_ms;
  scene_->set_lod(controls_.lod);
  scene_->set_wireframe_boxes(controls_.wireframe_boxes);
  scene_->set_camera(static_cast<CameraMode>(std::clamp(controls_.camera, 0, kCameraModes - 1)));
}

// After each frame: the HUD over it, and the screenshot.
bool PlaySession::after_frame(const FrameInfo& f) {
  if (const std::string why = scene_->traffic_failure(); !why.empty() && why != traffic_failure_) {
    traffic_failure_ = why;
    std::fprintf(stderr, "clearway: %s\n", why.c_str());
    model_.notify(why, 10.0);
  }
  if (have_hud_) {
    fill_model(f.dt_s, f.frame_ms);
    // The HUD is drawn at the window's resolution, over the frame scaled to it.
    gl_.show_frame();
    int fw = 0, fh = 0;
    gl_.framebuffer_size(fw, fh);
    hud_.frame(model_, controls_, fw, fh, f.dt_s);
  }
  const long k = static_cast<long>(f.index);
  if (!options_.screenshot.empty() && options_.frames >= 0 && k + 1 == options_.frames)
    return write_screenshot();
  return true;
}

// The HUD's model from the scene: driving, laps, timings, culling, notices.
void PlaySession::fill_model(double dt, double frame_ms) {
  model_.now_s = now_s_;
  model_.paused = paused_;
  model_.speed_kmh = static_cast<float>(scene_->ego_speed_kmh());
  model_.gear = scene_->player_gear();
  model_.rpm = static_cast<float>(scene_->player_rpm());
  model_.traffic_density = applied_density_;
  model_.traffic_source.clear();
  if (scene_->traffic_source() == TrafficSource::sumo)
    model_.traffic_source = "SUMO, " + std::to_string(scene_->cars()) + " cars";
  fill_lap();
  model_.frame_times.push(static_cast<float>(frame_ms));
  model_.fps = dt > 0 ? static_cast<float>(1.0 / dt) : 0.0f;
  // Rows are overwritten in place: their strings keep their capacity from frame to frame.
  scene_->world().schedule().stats(stats_);
  model_.systems.resize(stats_.size());
  for (std::size_t i = 0; i < stats_.size(); ++i) {
    hud::SystemTiming& row = model_.systems[i];
    row.name = stats_[i].name;
    row.phase = ecs::to_string(stats_[i].phase);
    row.mean_ms = stats_[i].mean_ms;
    row.max_ms = stats_[i].max_ms;
    row.ran = stats_[i].last == ecs::RunState::ran;
  }
  fill_culling();
  if (const std::string_view n = devices_.notice(now_s_); !n.empty()) {
    if (model_.notices.empty() || model_.notices.back().text != n) model_.notify(std::string(n), 5.0);
  }
  model_.input_device = devices_.device_name();
  model_.expire_notices();
}

void PlaySession::fill_lap() {
  const LapTimer* lap = scene_->laps();
  if (!lap) {
    model_.lap.reset();
    return;
  }
  // Filled in place: the splits keep their capacity from frame to frame.
  hud::LapTimes& t = model_.lap ? *model_.lap : model_.lap.emplace();
  const double sim = scene_->sim_time_s();
  t.current_s = lap->current_s(sim);
  t.last_s = lap->last_s();
  t.best_s = lap->best_s();
  t.checkpoint = lap->checkpoint();
  t.checkpoints = lap->checkpoints();
  t.splits_s = lap->splits_s();
  if (lap->laps() != laps_seen_) {
    laps_seen_ = lap->laps();
    char b[96];
    std::snprintf(b, sizeof b, "Lap %d: %.2f s%s - back to the start", laps_seen_, lap->last_s(),
                  lap->last_s() <= lap->best_s() ? " (best)" : "");
    model_.notify(b, 6.0);
  }
}

// The culling panel; with the ground-truth overlay on, the frame is measured against its reference.
void PlaySession::fill_culling() {
  const visibility::FrameMetrics m = scene_->metrics();
  hud::CullingStats& c = model_.culling;
  c.algorithm = visibility::to_string(scene_->cull_params().algorithm);
  c.queries = m.queries;
  c.rendered_objects = m.rendered_objects;
  c.visible_objects = -1;
  c.pixel_error = -1.0;
  c.pixel_error_px = -1;
  c.ssim = -1.0;
  c.popping = -1;
  c.cull_ms = m.cull_ms;
  c.wait_ms = m.wait_ms;
  c.lookahead_m = static_cast<float>(scene_->cull_stats().lookahead_m);
  c.threshold_level = scene_->cull_stats().threshold_level;
  if (!controls_.ground_truth_overlay) {
    c.history.clear();
    return;
  }
  visibility::FrameMetrics t = m;
  if (scene_->measure_truth(t)) {
    c.visible_objects = t.visible_objects;
    c.pixel_error = t.pixel_error;
    c.pixel_error_px = std::lround(t.pixel_error * gl_.width() * gl_.height());
    c.ssim = t.ssim;
    c.popping = t.popping_events;
    c.history.push(t.pixel_error, t.ssim);
  }
}

bool PlaySession::write_screenshot() {
  if (!have_hud_) gl_.show_frame();  // else the HUD is already drawn over the shown frame
  int sw = 0, sh = 0;
  const std::vector<std::uint8_t> shown = gl_.read_shown_rgba(sw, sh);
  if (const Status st = gfx::write_png(options_.screenshot, sw, sh, shown); !st) {
    std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
    failed_ = true;
    return false;
  }
  std::printf("clearway: wrote %s\n", options_.screenshot.c_str());
  return true;
}

int PlaySession::run() {
  if (Status st = start(); !st) {
    std::fprintf(stderr, "clearway: %s\n", st.message().c_str());
    return 1;
  }
  g_stop_signal = 0;
  const auto old_int = std::signal(SIGINT, on_stop_signal);
  const auto old_term = std::signal(SIGTERM, on_stop_signal);
  FrameHooks hooks;
  hooks.before = [this](FrameInfo& f) { return before_frame(f); };
  hooks.after = [this](const FrameInfo& f) { return after_frame(f); };
  const long k = static_cast<long>(loop_.run([this](std::int64_t ns) { scene_->frame(ns); }, hooks));
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  if (failed_) return 1;
  devices_.release_force();
  const bool recorded = end_recording();
  recorder_.detach();
  save();
  std::printf("clearway: played %ld frames in %.1f s, %u resets\n", k, loop_.elapsed_s(), scene_->resets());
  return recorded ? 0 : 1;
}

}  // namespace

int run_play(gfx::GlContext& gl, const PlayOptions& options) {
  PlaySession session(gl, options);
  return session.run();
}

}  // namespace cw::game
