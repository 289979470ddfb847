// Checkpoints and lap times on a course along one road (the `hills` stage): gates across the road at
// given s, crossed in the lane's direction of travel. The first gate starts the lap, the ones between are
// checkpoints (their split times are kept), the last one finishes it. Plain logic, fed the car's road
// position after every fixed step, so that a replay times the same laps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cw::game {

struct LapCourse {
  int road = -1;                // road index in the network
  bool with_s = true;           // the direction of travel: lanes with id < 0 drive with increasing s
  std::vector<double> gates_s;  // at least 2, in the order the car meets them (start first, finish last)
};

// A course from the scene file's "laps" object: `checkpoints` gates evenly between start and finish.
LapCourse make_course(int road, int lane, double start_s, double finish_s, int checkpoints);

class LapTimer {
 public:
  enum class Event : std::uint8_t { none, started, checkpoint, finished };

  LapTimer() = default;
  explicit LapTimer(LapCourse course);

  // The car at (road, s) after a step at simulated time t (s). A gate counts when the car passes it
  // forwards since the previous update on the course road; only the next gate of the lap counts, so
  // driving back and forth over a checkpoint does not count it twice, and a car off the course road
  // (or reset elsewhere) times nothing until it crosses the next gate.
  Event update(int road, double s, double t);
  // Forgets where the car was (after a reset or a teleport), so no gate counts as crossed by the jump.
  void forget_position() { have_prev_ = false; }

  bool valid() const { return course_.gates_s.size() >= 2 && course_.road >= 0; }
  bool running() const { return running_; }
  double current_s(double t) const { return running_ ? t - start_t_ : 0.0; }
  double last_s() const { return last_; }                      // < 0: no lap finished yet
  double best_s() const { return best_; }                      // < 0: no lap finished yet
  int checkpoint() const { return running_ ? next_ - 1 : 0; }  // gates passed after the start, this lap
  int checkpoints() const { return static_cast<int>(course_.gates_s.size()) - 1; }
  const std::vector<double>& splits_s() const { return splits_; }  // this lap's, from its start
  int laps() const { return laps_; }
  const LapCourse& course() const { return course_; }

 private:
  LapCourse course_;
  bool have_prev_ = false;
  double prev_ = 0.0;  // along the direction of travel
  bool running_ = false;
  int next_ = 0;  // the next gate to cross
  double start_t_ = 0.0;
  double last_ = -1.0, best_ = -1.0;
  int laps_ = 0;
  std::vector<double> splits_;
};

}  // namespace cw::game
