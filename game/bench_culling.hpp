// `clearway bench culling`: run time against error for every visibility algorithm on one deterministic
// drive (issue 9). Each (algorithm, parameters, speed) run rebuilds the scene from the same seed and
// drives the same frames, so frame k is the same state for every algorithm; runs are never interleaved,
// since alternating algorithms frame by frame would mix their queries in flight. The ground truth (the
// `none` frame, DESIGN.md §5) is rendered after a frame's clock has stopped.
//
// Writes DIR/results.json (one object per run, and the targets of issue 8 judged from them),
// DIR/frames.csv (one row per frame per run), PNG plots through gnuplot when it is installed, and prints
// a markdown table with each run's ratios to none, vfc and oracle at the same speed, then the targets
// table (bench_targets.hpp). --repeat N runs the whole plan N times, one round after another.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

// Parses the arguments after `bench culling` and runs. Returns the process exit status.
int bench_culling_main(const std::vector<std::string>& args);

}  // namespace cw::game
