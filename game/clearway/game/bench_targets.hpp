// The culling targets (run time against error on this machine, README "Culling"), evaluated from the
// runs of one `clearway bench culling` call, so that a run says for itself which targets it met instead
// of leaving the arithmetic to its reader.
//
// Each target is asked at every speed. A figure at one speed is the median over the rounds (--repeat)
// of that round's value, and a value that compares two algorithms pairs their runs of the same round
// and speed, measured side by side in one process (a ratio of their p50 frame times). The verdict is
// taken on the worst speed: the target is met only if it is met at every speed that was run.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

// What the evaluation needs of one run.
struct TargetRun {
  std::string algorithm;  // visibility::to_string: "none", "vfc", "chc", "chc++", "adaptive", ...
  int round = 0;
  double speed_kmh = 0.0;
  double frame_p50_ms = 0.0;
  double frame_p95_ms = 0.0;
  double pixel_mean = 0.0;  // the run's mean pixel_error, a fraction of the frame's pixels
  double pixel_p95 = 0.0;   // its 95th percentile over the frames
  double ssim_mean = 1.0;
  double queries = 0.0;  // mean per frame
  // The run that stands for its algorithm: adaptive runs at further threshold levels or under a frame
  // budget are variants, not `adaptive` itself, and are left out of its rows.
  bool primary = true;
  double budget_ms = -1.0;  // > 0: an adaptive run under this frame budget (the budget rows use it)
};

struct TargetRow {
  std::string target;     // what is asked, e.g. "mean pixel_error at most 0.1 %"
  std::string algorithm;  // the algorithm it is asked of
  std::string unit;       // "x", "fps", "ms", "%" or "" (a plain number)
  double goal = 0.0;
  bool at_least = true;         // met when value >= goal (else when value <= goal)
  bool informative = false;     // a figure shown beside the targets, not judged (the oracle's bound)
  std::vector<double> speeds;   // km/h, ascending: where the figure was taken
  std::vector<double> figures;  // per speed, the median over the rounds; NaN where runs are missing
  double worst = 0.0;           // the worst of the figures; NaN when none was measured
  bool met() const;             // false when there is no figure
};

// The rows: adaptive's accuracy (mean and p95 pixel_error, mean SSIM) and speed (against chc++, and
// its frame rate), the frame budget's p95 frame time and the error it spends, chc++ against the oracle
// and its queries against chc's, and the oracle against none (the bound of any exact algorithm here).
std::vector<TargetRow> evaluate_targets(const std::vector<TargetRun>& runs, int rounds);

// The rows as a markdown table, one column per speed.
std::string targets_table(const std::vector<TargetRow>& rows);

}  // namespace cw::game
