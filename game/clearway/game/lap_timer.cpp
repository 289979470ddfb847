#include "clearway/game/lap_timer.hpp"

#include <algorithm>
#include <cmath>

namespace cw::game {

LapCourse make_course(int road, int lane, double start_s, double finish_s, int checkpoints) {
  LapCourse c;
  c.road = road;
  c.with_s = lane < 0;
  const int n = std::max(checkpoints, 0) + 2;
  for (int i = 0; i < n; ++i) c.gates_s.push_back(start_s + (finish_s - start_s) * i / (n - 1));
  return c;
}

LapTimer::LapTimer(LapCourse course) : course_(std::move(course)) {}

LapTimer::Event LapTimer::update(int road, double s, double t) {
  if (!valid() || road != course_.road || !std::isfinite(s)) {
    have_prev_ = false;
    return Event::none;
  }
  // Distance along the direction of travel: gates are met in increasing order of `along`.
  const double along = course_.with_s ? s : -s;
  const double prev = prev_;
  const bool had = have_prev_;
  prev_ = along;
  have_prev_ = true;
  if (!had) return Event::none;
  auto crossed = [&](int gate) {
    const double g = course_.with_s ? course_.gates_s[static_cast<std::size_t>(gate)]
                                    : -course_.gates_s[static_cast<std::size_t>(gate)];
    return prev < g && along >= g;
  };
  if (!running_) {
    if (!crossed(0)) return Event::none;
    running_ = true;
    next_ = 1;
    start_t_ = t;
    splits_.clear();
    return Event::started;
  }
  if (!crossed(next_)) return Event::none;
  const double lap = t - start_t_;
  if (next_ + 1 < static_cast<int>(course_.gates_s.size())) {
    splits_.push_back(lap);
    ++next_;
    return Event::checkpoint;
  }
  last_ = lap;
  best_ = best_ < 0.0 ? lap : std::min(best_, lap);
  ++laps_;
  running_ = false;
  next_ = 0;
  return Event::finished;
}

}  // namespace cw::game
