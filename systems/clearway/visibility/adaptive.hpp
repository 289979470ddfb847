// The thesis's adaptive parts (Mokhtar 2013, ch. 3–4) and two extensions, as pure functions and a small
// controller, so each can be tested and benchmarked on its own:
//   1. look-ahead distance culling from the ego car's speed, d(v) = clamp(d_min + v·t_la, d_min, d_max),
//      bounded below by the distance where the scene's fog has faded an object to a contrast the
//      threshold level allows (fog_hidden_distance): what lies beyond d is culled, and whatever it was
//      still worth on screen is error that the metrics of DESIGN.md §5 charge;
//   2. cascaded visibility thresholds: levels 1–4, each a list of (distance band, pixels), or a
//      screen-relative mode where the threshold is a fraction of the node's projected box area;
//   3. (beyond the thesis) a frame-budget controller that moves along a ladder of (level, look-ahead
//      scale) settings ordered by error, to hold a target frame time with the least error;
//   4. (beyond the thesis) a speed-aware CHC++ re-query interval n_av(v, ω).
// The fog is the scene's weather: nothing here changes it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace cw::visibility {

// Look-ahead distance. Defaults from driver preview: AASHTO's decision sight distance is 10–14.5 s of
// travel at highway speeds (A Policy on Geometric Design of Highways and Streets, 2011, §3.2.3), so
// t_la = 12 s; d_min = 200 m is about the stopping sight distance at 100 km/h (§3.2.2: 185 m), so even a
// slow car sees what it must be able to stop for. d_max caps it (a scene sets it to its fog distance,
// beyond which nothing is visible anyway).
struct Lookahead {
  bool enabled = true;
  double d_min_m = 200.0;
  double t_la_s = 12.0;
  double d_max_m = 1200.0;
};

// d(v) in m for a speed in m/s (negative speeds count as their magnitude: reversing also looks ahead).
double lookahead_distance(const Lookahead& la, double speed_mps);

// The distance (m) beyond which the renderer's exp² fog, exp(−(ρ d)²) with ρ = √(ln 255) / fog_m
// (assets/shaders/scene.frag), leaves at most `contrast` (0..1) of an object's colour against the fog:
// d = fog_m · √(ln(1/contrast) / ln 255). Drawn or not, an object wholly beyond it changes no pixel by
// more than `contrast` × max|lit − sky| in any channel: the pixel shows mix(sky, lit, c) against what
// lies behind it, mix(sky, lit', c') with c' ≤ c (it is further away). Infinite
// without fog (fog_m ≤ 0) or for a contrast ≤ 0; 0 for a contrast of 1 or more.
double fog_hidden_distance(double fog_m, double contrast);

// The contrast a threshold level lets the look-ahead cull at (of full scale): level 1 culls only what the
// fog has faded below 7/255, so with lit colours up to 8/7 of the sky's range a pixel changes by under 8
// levels before rounding and at most 8 after, which pixel_error (> 8/255) does not count: level 1's
// look-ahead costs no pixel_error. Levels 2–4 allow 16, 32 and 64/255.
double level_contrast(int level);  // level clamped to 1..4

// The look-ahead distance actually used at `level`: max(d(v), fog_hidden_distance(fog_m, contrast)),
// times `scale` (the budget controller's, ≤ 1).
double effective_lookahead(const Lookahead& la, double speed_mps, double fog_m, int level, double scale);

// One band of a cascade: nodes whose nearest point is closer than `until_m` (and beyond the previous
// band) use `threshold_px` (absolute mode) or `fraction` of their projected box area (screen-relative).
struct ThresholdBand {
  double until_m;
  float threshold_px;
  float fraction;
};

// Levels 1 (most accurate) to 4 (most aggressive). Near bands stay at 0 px at levels 1–2 because a
// car within 50 m that pops is the most visible error a driver can see; far bands tolerate a few
// pixels because fog has already faded them (at half the fog distance exp² fog leaves 25% of the
// colour). The last band of each level runs to infinity.
inline constexpr int kThresholdLevels = 4;
const std::vector<ThresholdBand>& threshold_level(int level);  // level clamped to 1..4

struct Cascade {
  bool enabled = true;
  int level = 2;
  bool screen_relative = false;
};

// The threshold in pixels for a node whose nearest point is `distance_m` from the eye and whose box
// projects to about `projected_px` pixels. In screen-relative mode the band's fraction applies.
float band_threshold_px(const Cascade& c, double distance_m, double projected_px);

// n_av for the ego motion: the base interval shrinks as speed and yaw rate grow, since the visible set
// changes faster: n_av = max(1, round(n0 / (1 + v/v_ref + |ω|/ω_ref))), v_ref = 30 m/s, ω_ref = 0.5 rad/s.
int speed_aware_interval(int n0, double speed_mps, double yaw_rate_rps);

// Frame-budget control. The settings form a ladder ordered by error: rung 0 is level 1 with the full
// look-ahead; each rung up raises the threshold level, then shortens the look-ahead scale, down to the
// bounds. The controller keeps an exponential average of the frame time seen on each rung; it climbs
// when the average exceeds the budget and descends only when the rung below is expected (from its own
// average, or untried) to fit within the budget with a margin. A rung found too expensive is marked,
// so the controller settles instead of oscillating between two rungs that straddle the budget.
class BudgetController {
 public:
  struct Setting {
    int level;
    double lookahead_scale;  // multiplies d(v), within [min_scale, 1]
  };
  struct Config {
    double budget_ms = 16.7;
    double margin = 0.9;       // descend only if the rung below is expected under margin × budget
    int dwell_frames = 15;     // frames on a rung before the next decision
    double min_scale = 0.5;    // the look-ahead is never cut below half of d(v)
    double smoothing = 0.2;    // weight of a new frame in the averages
    int reprobe_frames = 600;  // after this long (10 s at 60 Hz) the averages of cheaper-error rungs
                               // are forgotten, so a scene that got lighter is noticed
  };

  BudgetController();
  explicit BudgetController(const Config& config);
  // Feeds the frame time of the frame that ran with setting(); returns the setting for the next frame.
  Setting update(double frame_ms);
  Setting setting() const { return ladder_[rung_]; }
  int rung() const { return rung_; }
  int rungs() const { return static_cast<int>(ladder_.size()); }
  const Config& config() const { return config_; }
  void reset();

 private:
  Config config_;
  std::vector<Setting> ladder_;
  std::vector<double> average_ms_;  // per rung; < 0 while untried
  int rung_ = 0;
  int frames_on_rung_ = 0;
  int frames_since_probe_ = 0;
};

}  // namespace cw::visibility
