#include "clearway/game/replay.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#ifndef CW_VERSION
#define CW_VERSION "0.0.0"
#endif

namespace cw::game {

const char* program_version() {
  return CW_VERSION;
}

PlayerControls player_controls_from(const input::DriverInput& in) {
  PlayerControls pc;
  pc.steer = in.steer;
  pc.throttle = in.throttle;
  pc.brake = in.brake;
  pc.handbrake = in.handbrake ? 1.0 : 0.0;
  pc.gear_up = in.gear_up;
  pc.gear_down = in.gear_down;
  pc.reset = in.reset;
  return pc;
}

input::RecordingHeader DriveSetup::header() const {
  input::RecordingHeader h;
  h.program = program_version();
  h.build = build_id();
  h.scene = scene;
  h.vehicle = vehicle;
  h.seed = seed < 0 ? 0 : static_cast<std::uint64_t>(seed);
  h.step_hz = static_cast<int>(kStepHz);
  h.settings["algorithm"] = algorithm;
  h.settings["seed"] = seed < 0 ? "scene" : std::to_string(seed);
  h.settings["pipeline"] = to_string(pipeline);
  if (cars_per_km_per_lane >= 0.0) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", cars_per_km_per_lane);  // round-trips the double exactly
    h.settings["cars_per_km_per_lane"] = b;
  }
  return h;
}

RoadSceneOptions DriveSetup::scene_options() const {
  RoadSceneOptions o;
  o.player_vehicle = vehicle;
  o.traffic_seed = seed;
  o.cars_per_km_per_lane = cars_per_km_per_lane;
  o.pipeline = pipeline;
  o.traffic_source = traffic;
  o.sumo_config = sumo_config;
  o.sumo_address = sumo_address;
  o.sumo_clients = sumo_clients;
  o.sumo_order = sumo_order;
  o.sumo_in_process = sumo_in_process;
  return o;
}

Status drive_setup_from(const input::RecordingHeader& h, const std::string& file, DriveSetup& out) {
  if (h.step_hz != static_cast<int>(kStepHz)) {
    return {Errc::bad_value, file + ": header field \"step_hz\": expected " + std::to_string(kStepHz) +
                                 ", got " + std::to_string(h.step_hz)};
  }
  if (h.scene.empty())
    return {Errc::bad_format, file + ": header field \"scene\": expected a scene name or file, got \"\""};
  DriveSetup d;
  d.scene = h.scene;
  d.vehicle = h.vehicle;
  d.seed = static_cast<long long>(h.seed);
  if (const auto it = h.settings.find("seed"); it != h.settings.end() && it->second == "scene") d.seed = -1;
  if (const auto it = h.settings.find("algorithm"); it != h.settings.end()) d.algorithm = it->second;
  d.pipeline = PipelineOrder::traffic_last;  // recorded before the setting existed
  if (const auto it = h.settings.find("pipeline"); it != h.settings.end() && !parse_pipeline_order(it->second, d.pipeline)) {
    return {Errc::bad_value,
            file + ": header field \"settings/pipeline\": expected design or traffic-last, got \"" +
                it->second + "\""};
  }
  if (const auto it = h.settings.find("cars_per_km_per_lane"); it != h.settings.end()) {
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 200.0) {
      return {Errc::bad_value, file +
                                   ": header field \"settings/cars_per_km_per_lane\": expected cars/km/lane "
                                   "from 0 to 200, got \"" +
                                   it->second + "\""};
    }
    d.cars_per_km_per_lane = v;
  }
  out = d;
  return Status::ok();
}

Status load_drive(const std::string& file, input::Recording& recording, DriveSetup& setup,
                  const LoadDriveOptions& options, std::string* notice) {
  input::RecordingReadOptions ro;
  if (!options.any_build) ro.expected_build = build_id();
  input::RecordingRead read = input::read_recording(file, ro);
  if (!read.ok()) {
    if (!read.other_build) return read.status;
    return {read.status.code(),
            read.status.message() + "; --any-build replays it anyway and reports where it diverges"};
  }
  if (notice) *notice = read.truncated;
  if (Status st = drive_setup_from(read.recording.header, file, setup); !st) return st;
  recording = std::move(read.recording);
  return Status::ok();
}

void DriveRecorder::attach(RoadScene& scene) {
  scene_ = &scene;
  StepHooks hooks;
  hooks.before = [this](std::uint64_t step) {
    const input::DriverInput in = next_;
    // Edges act in one step only: the rest of the frame gets the levels.
    next_.gear_up = next_.gear_down = next_.reset = next_.pause = false;
    next_.camera_next = next_.camera_prev = false;
    scene_->set_player_controls(player_controls_from(in));
    if (writer_.is_open()) {
      if (writer_.steps() == 0) first_step_ = step;
      writer_.append(in);
    }
  };
  hooks.after = [this](std::uint64_t step) {
    if (writer_.is_open() && (step - first_step_ + 1) % kHashEverySteps == 0)
      writer_.append_state_hash(scene_->state_hash());
  };
  scene.set_step_hooks(std::move(hooks));
}

void DriveRecorder::detach() {
  if (scene_) scene_->set_step_hooks({});
  scene_ = nullptr;
}

Status DriveRecorder::open(const std::string& path, const input::RecordingHeader& header) {
  return writer_.open(path, header);
}

void DriveRecorder::set_frame_input(const input::DriverInput& in) {
  // Edges not yet handed to a step (a paused frame runs none) stay pending.
  input::DriverInput n = in;
  n.gear_up = n.gear_up || next_.gear_up;
  n.gear_down = n.gear_down || next_.gear_down;
  n.reset = n.reset || next_.reset;
  next_ = n;
}

Status DriveRecorder::close() {
  return writer_.close();  // ok when it was not open
}

void DriveReplayer::attach(RoadScene& scene, const input::Recording& recording) {
  scene_ = &scene;
  recording_ = &recording;
  next_ = next_hash_ = 0;
  checked_ = matched_ = 0;
  divergence_.clear();
  first_step_ = scene.steps();
  StepHooks hooks;
  hooks.before = [this](std::uint64_t) {
    // Past the end of the recording the car gets no input (it coasts); callers stop at finished().
    const input::DriverInput in =
        next_ < recording_->steps.size() ? recording_->steps[next_] : input::DriverInput{};
    scene_->set_player_controls(player_controls_from(in));
    ++next_;
  };
  hooks.after = [this](std::uint64_t step) {
    const std::uint64_t k = step - first_step_;
    const std::vector<input::StateHashMark>& marks = recording_->hashes;
    while (next_hash_ < marks.size() && marks[next_hash_].step < k) ++next_hash_;
    if (next_hash_ >= marks.size() || marks[next_hash_].step != k) return;
    const std::uint64_t h = scene_->state_hash(), want = marks[next_hash_].hash;
    ++checked_;
    ++next_hash_;
    if (h == want) {
      ++matched_;
    } else if (divergence_.empty()) {
      char b[160];
      std::snprintf(b, sizeof b,
                    "step %" PRIu64 " (t = %.3f s): state hash %016" PRIx64 ", recorded %016" PRIx64, k,
                    static_cast<double>(k + 1) / static_cast<double>(kStepHz), h, want);
      divergence_ = b;
    }
  };
  scene.set_step_hooks(std::move(hooks));
}

void DriveReplayer::detach() {
  if (scene_) scene_->set_step_hooks({});
  scene_ = nullptr;
}

}  // namespace cw::game
