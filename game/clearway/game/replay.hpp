// Record and replay of a drive: `clearway play --record FILE`, `clearway replay FILE` and
// `clearway bench culling --replay FILE`.
//
// The simulation is deterministic given the scene, the vehicle, the traffic seed and the driver's input
// at every fixed step (120 Hz), whatever the frame rate: so a recording holds exactly those
// (input/recording.hpp), plus the state hash (RoadScene::state_hash) after every 120th step. The driver's
// input reaches the car through the scene's step hooks both when playing and when replaying, so a replay
// hands each step the very input the recorded step had, and the hashes match second by second.
#pragma once

#include <cstdint>
#include <string>

#include "clearway/ecs/fixed_step.hpp"
#include "clearway/input/driver_input.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/game/road_scene.hpp"

namespace cw::game {

// The program version a recording carries; a recording from another version is refused.
const char* program_version();
// What this build was compiled from (cmake/build_id.cmake): the git commit, with a hash of any changes on
// top of it; recordings carry it, and a replay from another build is refused unless asked for.
const char* build_id();

// The player's controls for one step from the driver's input (input +1 steers right).
PlayerControls player_controls_from(const input::DriverInput& in);

// What a drive needs to be rebuilt: the scene (a shipped name or a file), the vehicle (empty: the
// autopilot drives), the traffic seed (< 0: the scene's) and the traffic density (< 0: the scene's).
struct DriveSetup {
  std::string scene = "highway";
  std::string vehicle = "sedan";
  long long seed = -1;
  double cars_per_km_per_lane = -1.0;
  std::string algorithm = "chc++";  // informative: culling does not change the drive
  // The order the drive's systems ran in: settings "pipeline"; a recording without it was made before
  // traffic ran ahead of physics, and replays in that order (pipeline.hpp).
  PipelineOrder pipeline = PipelineOrder::design;
  // Where the traffic comes from (RoadSceneOptions): drives with SUMO's traffic are not recorded.
  TrafficSource traffic = TrafficSource::embedded;
  std::string sumo_config, sumo_address;
  int sumo_clients = 1, sumo_order = 1;
  bool sumo_in_process = false;

  input::RecordingHeader header() const;
  // The scene options for this drive (the algorithm is the caller's).
  RoadSceneOptions scene_options() const;
};

// Reads a header back into a setup. Errors name the file and the setting.
Status drive_setup_from(const input::RecordingHeader& header, const std::string& file, DriveSetup& out);
// How load_drive treats a recording.
struct LoadDriveOptions {
  bool any_build = false;  // accept a recording from another build (its replay reports where it diverges)
};
// Reads a recording made by this build and the setup to rebuild its drive. Errors name the file: another
// build (unless options.any_build), a corrupt log, a bad setting. A log cut short after a state hash loads
// up to that hash, with `notice` saying so.
Status load_drive(const std::string& file, input::Recording& recording, DriveSetup& setup,
                  const LoadDriveOptions& options = {}, std::string* notice = nullptr);

// The fixed step a recording is made at (its header's step_hz), and how often a state hash is logged.
inline constexpr std::uint32_t kStepHz = ecs::FixedStep::kDefaultRateHz;
inline constexpr std::uint64_t kHashEverySteps = kStepHz;  // one second

// Feeds the driver's input to the scene, one step at a time, and optionally records it. Each frame the
// game calls set_frame_input(); the first step that runs gets the frame's edges (gear, reset), the
// following steps of that frame the levels only. Edges of frames that ran no step (pause) are kept for
// the next step that runs.
class DriveRecorder {
 public:
  // Hooks the scene's steps. The recorder must outlive the scene's frames (or detach() first).
  void attach(RoadScene& scene);
  void detach();
  // Starts writing FILE from the next step. A failure names the file.
  Status open(const std::string& path, const input::RecordingHeader& header);
  void set_frame_input(const input::DriverInput& in);
  // Writes the end line and closes (ok when nothing is being recorded); a failure names the file.
  Status close();
  bool recording() const { return writer_.is_open(); }
  std::uint32_t recorded_steps() const { return writer_.steps(); }

 private:
  RoadScene* scene_ = nullptr;
  input::DriverInput next_;
  input::RecordingWriter writer_;
  std::uint64_t first_step_ = 0;  // the scene's step index of the recording's step 0
};

// Drives the scene with a recording's inputs and compares the state hash wherever the recording has one.
class DriveReplayer {
 public:
  void attach(RoadScene& scene, const input::Recording& recording);
  void detach();
  // Every recorded step has run.
  bool finished() const { return next_ >= recording_->steps.size(); }
  bool diverged() const { return !divergence_.empty(); }
  // "step S (t = X s): state hash H, recorded R" for the first mismatch, or "".
  const std::string& divergence() const { return divergence_; }
  std::uint32_t hashes_checked() const { return checked_; }
  std::uint32_t hashes_matched() const { return matched_; }
  std::size_t steps_fed() const { return next_; }

 private:
  RoadScene* scene_ = nullptr;
  const input::Recording* recording_ = nullptr;
  std::size_t next_ = 0;       // the next recorded step to feed
  std::size_t next_hash_ = 0;  // the next entry of recording_->hashes
  std::uint64_t first_step_ = 0;
  std::uint32_t checked_ = 0, matched_ = 0;
  std::string divergence_;
};

}  // namespace cw::game
