#include "clearway/visibility/adaptive.hpp"

#include <algorithm>
#include <cmath>

namespace cw::visibility {

double lookahead_distance(const Lookahead& la, double speed_mps) {
  const double v = std::isfinite(speed_mps) ? std::abs(speed_mps) : 0.0;
  const double hi = std::max(la.d_min_m, la.d_max_m);
  return std::clamp(la.d_min_m + v * la.t_la_s, la.d_min_m, hi);
}

double fog_hidden_distance(double fog_m, double contrast) {
  if (!(fog_m > 0.0) || !(contrast > 0.0) || !std::isfinite(fog_m)) return INFINITY;
  if (contrast >= 1.0) return 0.0;
  const double ln255 = std::log(255.0);
  return fog_m * std::sqrt(std::log(1.0 / contrast) / ln255);
}

double level_contrast(int level) {
  static constexpr std::array<double, kThresholdLevels> contrast = {7.0 / 255.0, 16.0 / 255.0, 32.0 / 255.0,
                                                                   64.0 / 255.0};
  return contrast[static_cast<std::size_t>(std::clamp(level, 1, kThresholdLevels) - 1)];
}

double effective_lookahead(const Lookahead& la, double speed_mps, double fog_m, int level, double scale) {
  const double d = std::max(lookahead_distance(la, speed_mps), fog_hidden_distance(fog_m, level_contrast(level)));
  return d * std::clamp(std::isfinite(scale) ? scale : 1.0, 0.0, 1.0);
}

const std::vector<ThresholdBand>& threshold_level(int level) {
  static const std::array<std::vector<ThresholdBand>, kThresholdLevels> levels = {{
      // Level 1: exact within 100 m, a pixel or two beyond.
      {{100.0, 0.0f, 0.0f}, {300.0, 1.0f, 0.002f}, {INFINITY, 2.0f, 0.005f}},
      // Level 2 (default): exact within 50 m.
      {{50.0, 0.0f, 0.0f}, {150.0, 2.0f, 0.005f}, {400.0, 4.0f, 0.01f}, {INFINITY, 8.0f, 0.02f}},
      // Level 3.
      {{50.0, 1.0f, 0.002f}, {150.0, 4.0f, 0.01f}, {400.0, 8.0f, 0.02f}, {INFINITY, 16.0f, 0.04f}},
      // Level 4: the most aggressive.
      {{30.0, 2.0f, 0.005f}, {100.0, 8.0f, 0.02f}, {300.0, 16.0f, 0.04f}, {INFINITY, 32.0f, 0.08f}},
  }};
  return levels[static_cast<std::size_t>(std::clamp(level, 1, kThresholdLevels) - 1)];
}

float band_threshold_px(const Cascade& c, double distance_m, double projected_px) {
  if (!c.enabled) return 0.0f;
  for (const ThresholdBand& b : threshold_level(c.level)) {
    if (distance_m < b.until_m) {
      if (!c.screen_relative) return b.threshold_px;
      return static_cast<float>(b.fraction * std::max(0.0, projected_px));
    }
  }
  return 0.0f;  // unreachable: the last band runs to infinity
}

int speed_aware_interval(int n0, double speed_mps, double yaw_rate_rps) {
  constexpr double kVRef = 30.0;   // m/s: at 108 km/h the interval halves
  constexpr double kYawRef = 0.5;  // rad/s: a brisk turn halves it too
  const double v = std::isfinite(speed_mps) ? std::abs(speed_mps) : 0.0;
  const double w = std::isfinite(yaw_rate_rps) ? std::abs(yaw_rate_rps) : 0.0;
  const double n = static_cast<double>(std::max(1, n0)) / (1.0 + v / kVRef + w / kYawRef);
  return std::max(1, static_cast<int>(std::lround(n)));
}

BudgetController::BudgetController() : BudgetController(Config{}) {}

BudgetController::BudgetController(const Config& config) : config_(config) {
  for (int level = 1; level <= kThresholdLevels; ++level) ladder_.push_back({level, 1.0});
  const double lo = std::clamp(config_.min_scale, 0.05, 1.0);
  for (double s = 0.9; s > lo - 1e-9; s -= 0.1) ladder_.push_back({kThresholdLevels, std::max(s, lo)});
  reset();
}

void BudgetController::reset() {
  average_ms_.assign(ladder_.size(), -1.0);
  rung_ = 0;
  frames_on_rung_ = 0;
  frames_since_probe_ = 0;
}

BudgetController::Setting BudgetController::update(double frame_ms) {
  if (!std::isfinite(frame_ms) || frame_ms < 0.0) return setting();  // a broken clock changes nothing
  double& avg = average_ms_[static_cast<std::size_t>(rung_)];
  avg = avg < 0.0 ? frame_ms : avg + config_.smoothing * (frame_ms - avg);
  ++frames_on_rung_;
  if (++frames_since_probe_ >= config_.reprobe_frames) {
    frames_since_probe_ = 0;
    for (int r = 0; r < rung_; ++r) average_ms_[static_cast<std::size_t>(r)] = -1.0;
  }
  if (frames_on_rung_ < config_.dwell_frames) return setting();
  const int last = static_cast<int>(ladder_.size()) - 1;
  if (avg > config_.budget_ms && rung_ < last) {
    ++rung_;
    frames_on_rung_ = 0;
  } else if (rung_ > 0) {
    const double below = average_ms_[static_cast<std::size_t>(rung_ - 1)];
    if (avg < config_.margin * config_.budget_ms && below < config_.margin * config_.budget_ms) {
      // `below` < 0 is an untried (or forgotten) rung: probe it.
      --rung_;
      frames_on_rung_ = 0;
    }
  }
  return setting();
}

}  // namespace cw::visibility
