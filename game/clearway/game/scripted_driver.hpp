// A scripted, human-like driver at the wheel of the player's car: it plays the game through the same
// controls a person uses (RoadScene::set_player_controls), so that a test or `clearway demo --driver
// scripted` drives a scene as a player would and shows what happens at the wheel.
//
// The script, in order (each phase ends on its condition or after its time limit):
//   brake        full brake to a standstill
//   launch       full throttle from a standstill to 80 km/h
//   cruise       80 km/h in lane
//   lane change  into the next lane (left where there is one, else right), and back after 4 s
//   full brake   to a standstill
//   rear-end     catch the car ahead in the lane and run into it 30 km/h faster than it goes
//   pressed      30 s of light throttle against the car that was hit
//   reverse      "down" at a standstill selects reverse: 4 s of reverse at half throttle, then brake
//   drive        60 km/h in lane for the rest of the drive, following the car ahead (slowing to keep
//                4 m + 1.2 s of its speed behind it, and stopping in a queue)
// Steering follows the lane by pure pursuit (Coulter 1992): the point of the lane centre a speed-
// dependent distance ahead (RoadScene::lane_target), steered towards with a gain on its bearing. Speed is
// held with a proportional throttle and brake. Deterministic: the same scene and seed give the same drive.
#pragma once

#include <cstdint>
#include <string>

#include "clearway/game/road_scene.hpp"

namespace cw::game {

class ScriptedDriver {
 public:
  enum class Phase : std::uint8_t { brake, launch, cruise, lane_change, full_brake, rear_end, pressed, reverse, drive };
  static const char* name(Phase p);

  // The controls for the next `dt` seconds of the drive (call once per fixed step or per frame).
  PlayerControls step(const RoadScene& scene, double dt);
  Phase phase() const { return phase_; }
  double time_s() const { return t_; }
  // True once the rear-end phase has made contact (the struck car went to physics).
  bool rear_ended() const { return rear_ended_; }

 private:
  void next(Phase p);
  // Lane keeping towards `aim` (world, m) and a proportional hold of `target_mps`.
  PlayerControls hold_speed(const RoadScene::DriverView& v, const glm::dvec3& aim, double target_mps) const;

  Phase phase_ = Phase::brake;
  double t_ = 0.0;        // s since the start
  double in_phase_ = 0.0;  // s since the phase began
  double side_ = 1.0;      // +1: the lane change goes left, −1: right
  int start_lane_ = 0;     // the lane a lane change leaves
  bool changed_ = false;   // the car is in the next lane
  double changed_at_ = 0.0;
  bool returning_ = false;  // the change back has begun
  double reverse_from_ = 0.0;
  std::uint32_t handovers_at_start_ = 0;
  bool rear_ended_ = false;
  bool reverse_selected_ = false;
};

}  // namespace cw::game
