// The adaptive parts on their own (systems/clearway/visibility/adaptive.hpp): the look-ahead formula
// d(v) = clamp(d_min + v·t_la, d_min, d_max) (Mokhtar 2013), the cascaded threshold bands, the
// speed-aware re-query interval, and the frame-budget controller on a synthetic cost model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clearway/visibility/adaptive.hpp"

using namespace cw::visibility;

TEST(Lookahead, follows_the_formula_and_its_clamps) {
  Lookahead la;  // d_min 200 m, t_la 12 s, d_max 1200 m
  EXPECT_DOUBLE_EQ(lookahead_distance(la, 0.0), 200.0);
  EXPECT_DOUBLE_EQ(lookahead_distance(la, 25.0), 200.0 + 25.0 * 12.0);
  EXPECT_DOUBLE_EQ(lookahead_distance(la, -25.0), 500.0);  // reversing looks ahead too
  EXPECT_DOUBLE_EQ(lookahead_distance(la, 1000.0), 1200.0);
  EXPECT_DOUBLE_EQ(lookahead_distance(la, NAN), 200.0);
  // Monotone in speed.
  double last = 0.0;
  for (double v = 0.0; v < 120.0; v += 0.5) {
    const double d = lookahead_distance(la, v);
    EXPECT_GE(d, last);
    last = d;
  }
}

TEST(Lookahead, never_culls_nearer_than_the_fog_has_faded_objects_to_the_level_contrast) {
  // The renderer's fog leaves exp(−(ρ d)²) of a colour, ρ = √(ln 255) / fog (scene.frag): at the fog
  // distance 1/255, and at fog_hidden_distance exactly the contrast asked.
  const double fog = 1400.0, rho = std::sqrt(std::log(255.0)) / fog;
  EXPECT_NEAR(fog_hidden_distance(fog, 1.0 / 255.0), fog, 1e-9);
  for (int level = 1; level <= kThresholdLevels; ++level) {
    const double c = level_contrast(level);
    const double d = fog_hidden_distance(fog, c);
    EXPECT_NEAR(std::exp(-(rho * d) * (rho * d)), c, 1e-12) << "level " << level;
    if (level > 1) {
      EXPECT_GT(c, level_contrast(level - 1)) << "higher levels allow more contrast";
    }
  }
  EXPECT_DOUBLE_EQ(level_contrast(1), 7.0 / 255.0) << "level 1 stays under pixel_error's 8/255";
  EXPECT_TRUE(std::isinf(fog_hidden_distance(0.0, 0.1))) << "without fog nothing is hidden";
  EXPECT_TRUE(std::isinf(fog_hidden_distance(1000.0, 0.0)));
  EXPECT_EQ(fog_hidden_distance(1000.0, 1.0), 0.0);
  // The look-ahead used is the larger of d(v) and the fog's distance, times the budget's scale.
  Lookahead la;
  const double hidden2 = fog_hidden_distance(fog, level_contrast(2));  // 0.707 × 1400 = 990 m
  EXPECT_NEAR(hidden2, fog * std::sqrt(std::log(255.0 / 16.0) / std::log(255.0)), 1e-9);
  EXPECT_DOUBLE_EQ(effective_lookahead(la, 10.0, fog, 2, 1.0), hidden2) << "slow: the fog's distance";
  EXPECT_DOUBLE_EQ(effective_lookahead(la, 100.0, fog, 2, 1.0), 1200.0) << "fast: d(v), here d_max";
  EXPECT_DOUBLE_EQ(effective_lookahead(la, 10.0, fog, 2, 0.5), 0.5 * hidden2);
  EXPECT_TRUE(std::isinf(effective_lookahead(la, 10.0, 0.0, 2, 1.0))) << "no fog: no look-ahead culling";
}

TEST(Cascade, each_band_applies_its_threshold) {
  for (int level = 1; level <= kThresholdLevels; ++level) {
    const std::vector<ThresholdBand>& bands = threshold_level(level);
    ASSERT_FALSE(bands.empty());
    EXPECT_TRUE(std::isinf(bands.back().until_m)) << "level " << level << " must cover every distance";
    Cascade c;
    c.level = level;
    double from = 0.0;
    for (const ThresholdBand& b : bands) {
      // Just inside the band's near and far ends.
      EXPECT_EQ(band_threshold_px(c, from, 0.0), b.threshold_px) << "level " << level << " at " << from;
      const double inner = std::isinf(b.until_m) ? from + 1e4 : b.until_m - 1e-6;
      EXPECT_EQ(band_threshold_px(c, inner, 0.0), b.threshold_px) << "level " << level << " at " << inner;
      c.screen_relative = true;
      EXPECT_FLOAT_EQ(band_threshold_px(c, inner, 1000.0), b.fraction * 1000.0f);
      c.screen_relative = false;
      from = b.until_m;
    }
  }
  // Higher levels are never stricter than lower ones at any distance.
  for (double d = 0.0; d < 2000.0; d += 7.5) {
    for (int level = 2; level <= kThresholdLevels; ++level) {
      Cascade lo, hi;
      lo.level = level - 1;
      hi.level = level;
      EXPECT_GE(band_threshold_px(hi, d, 0.0), band_threshold_px(lo, d, 0.0)) << d;
    }
  }
  Cascade off;
  off.enabled = false;
  EXPECT_EQ(band_threshold_px(off, 5000.0, 1e6), 0.0f);
}

TEST(SpeedAwareInterval, shrinks_with_speed_and_yaw_rate_within_bounds) {
  EXPECT_EQ(speed_aware_interval(8, 0.0, 0.0), 8);
  EXPECT_EQ(speed_aware_interval(8, 30.0, 0.0), 4);  // v = v_ref halves it
  EXPECT_EQ(speed_aware_interval(8, 0.0, 0.5), 4);   // so does ω = ω_ref
  EXPECT_EQ(speed_aware_interval(8, 1e4, 10.0), 1);
  EXPECT_EQ(speed_aware_interval(0, 0.0, 0.0), 1);
  EXPECT_EQ(speed_aware_interval(8, NAN, NAN), 8);
  int last = 100;
  for (double v = 0.0; v < 80.0; v += 1.0) {
    const int n = speed_aware_interval(10, v, 0.1);
    EXPECT_LE(n, last);
    EXPECT_GE(n, 1);
    last = n;
  }
}

namespace {

// A synthetic cost model: frame time falls with each rung (more culling), plus seeded noise.
double cost_ms(const BudgetController::Setting& s, double base_ms, double noise, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, noise);
  const double level_gain = 1.0 - 0.12 * (s.level - 1);  // each level saves 12%
  const double la_gain = 0.4 + 0.6 * s.lookahead_scale;  // the look-ahead scales the rest
  return base_ms * level_gain * la_gain + n(rng);
}

struct Trace {
  std::vector<int> rungs;
  int changes_after(std::size_t from) const {
    int c = 0;
    for (std::size_t i = from + 1; i < rungs.size(); ++i) c += rungs[i] != rungs[i - 1];
    return c;
  }
};

Trace run(BudgetController& c, double base_ms, int frames, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  Trace t;
  for (int k = 0; k < frames; ++k) {
    const BudgetController::Setting s = c.setting();
    EXPECT_GE(s.level, 1);
    EXPECT_LE(s.level, kThresholdLevels);
    EXPECT_GE(s.lookahead_scale, c.config().min_scale - 1e-12);
    EXPECT_LE(s.lookahead_scale, 1.0);
    c.update(cost_ms(s, base_ms, noise, rng));
    t.rungs.push_back(c.rung());
  }
  return t;
}

}  // namespace

TEST(BudgetController, stays_exact_when_the_budget_is_met) {
  BudgetController c;
  const Trace t = run(c, 10.0, 600, 0.3, 1);  // 10 ms ≪ 16.7 ms
  EXPECT_EQ(c.rung(), 0);
  EXPECT_EQ(t.changes_after(0), 0);
}

TEST(BudgetController, climbs_until_the_budget_is_met_then_settles) {
  for (unsigned seed : {1u, 2u, 3u}) {
    BudgetController c;
    // 22 ms at rung 0: the model meets 16.7 ms at level 3 (22 · 0.76 = 16.7) or level 4 (14.1 ms).
    const Trace t = run(c, 22.0, 1200, 0.4, seed);
    const BudgetController::Setting s = c.setting();
    EXPECT_GE(s.level, 3) << "seed " << seed;
    EXPECT_DOUBLE_EQ(s.lookahead_scale, 1.0) << "it must not cut the look-ahead when levels suffice";
    // Settled: after the first 300 frames it changes at most on the periodic re-probe (every
    // reprobe_frames = 600 frames a probe down and a return up: two changes).
    EXPECT_LE(t.changes_after(300), 2 * (1200 - 300) / 600 + 2) << "seed " << seed << " oscillates";
  }
}

TEST(BudgetController, uses_the_lookahead_only_when_levels_are_not_enough_and_keeps_its_bounds) {
  BudgetController c;
  run(c, 40.0, 1500, 0.5, 7);  // far over budget: everything to the bound
  EXPECT_EQ(c.setting().level, kThresholdLevels);
  EXPECT_DOUBLE_EQ(c.setting().lookahead_scale, c.config().min_scale);
  EXPECT_EQ(c.rung(), c.rungs() - 1);
}

TEST(BudgetController, returns_to_exact_settings_when_the_load_drops) {
  BudgetController c;
  run(c, 30.0, 600, 0.3, 3);
  EXPECT_GT(c.rung(), 0);
  run(c, 8.0, 3000, 0.3, 4);  // the scene got light: within a few re-probes it is back at rung 0
  EXPECT_EQ(c.rung(), 0);
}

TEST(BudgetController, ignores_broken_clock_readings) {
  BudgetController c;
  for (int k = 0; k < 100; ++k) c.update(NAN);
  for (int k = 0; k < 100; ++k) c.update(-5.0);
  EXPECT_EQ(c.rung(), 0);
}
