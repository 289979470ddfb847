// The performance targets of issue 8, evaluated from the runs of one `clearway bench culling` call, so
// that a run says for itself which targets it met instead of leaving the arithmetic to its reader.
//
// Every figure pairs runs of the same round and speed, measured side by side in one process: a ratio is
// the reference's median frame time over the algorithm's at one speed, and the figure is the median of
// those ratios over the speeds. With --repeat, each round gives its own figure and the verdict is taken
// on the median over the rounds, since one round on a shared machine can be off by 15–50 %.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

// What the evaluation needs of one run.
struct TargetRun {
  std::string algorithm;  // visibility::to_string: "none", "vfc", "chc++", "adaptive", "oracle", ...
  int round = 0;
  double speed_kmh = 0.0;
  double frame_p50_ms = 0.0;
  double pixel_error = 0.0;  // the run's mean pixel_error, a fraction of the frame's pixels
  // The run that stands for its algorithm: adaptive runs at further threshold levels or under a frame
  // budget are variants, not `adaptive` itself, and are left out.
  bool primary = true;
};

struct TargetRow {
  std::string target;     // what is asked, e.g. "frame time: at least 5x faster than none"
  std::string algorithm;  // the algorithm it is asked of
  std::string unit;       // "x", "fps" or "%"
  double goal = 0.0;
  bool at_least = true;        // met when value >= goal (else when value <= goal)
  bool applies = true;         // false: asked only of another scene (2x vfc is for hills)
  bool informative = false;    // a bound shown beside the targets, not a target (the oracle's ratio)
  std::vector<double> rounds;  // the figure in each round; NaN where the runs it needs are missing
  double median = 0.0;         // over the rounds that have a figure; NaN when none has
  bool met() const;            // false when there is no figure
};

// The rows for `scene` (its name, e.g. "hills"): chc++ and adaptive against none, vfc and oracle, the
// adaptive frame rate and pixel error, and the oracle against none, the bound on what any exact
// algorithm can reach on this machine. `rounds` is the number of rounds run (1 without --repeat).
std::vector<TargetRow> evaluate_targets(const std::vector<TargetRun>& runs, const std::string& scene,
                                        int rounds);

// The rows as a markdown table, one column per round when there is more than one.
std::string targets_table(const std::vector<TargetRow>& rows, int rounds);

}  // namespace cw::game
