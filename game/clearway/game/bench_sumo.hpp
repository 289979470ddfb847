// `clearway bench traffic --backend sumo`: what SUMO traffic costs (a benchmark, not a test).
//
// For each size (default 1,000, 10,000 and 50,000 vehicles) on a generated grid (sumo/grid_scenario.hpp):
//   - SUMO's step: standalone `sumo` runs of W and W + S steps, (t(W + S) − t(W)) / S, so loading and
//     inserting are not counted;
//   - the exchange, the game's (the ego written with moveToXY, one step, the vehicles within --radius m
//     read back), over TraCI from a server and with libsumo in this process, timed in parts: the ego's
//     command, the step through the link, the context on its own
//     (fetched apart from the step, so its cost is not lost in SUMO's step-to-step spread), one plain
//     round trip, and reading the answer; what it adds to SUMO's step is the command, the context less
//     the round trip (in the game it rides on the step's answer) and the reading;
// medians over S steps, each on its own server (or simulation) started with the same seed. Then the
// frame: the highway scene at --resolution (1280×720) with adaptive culling, driven by the autopilot at
// 100 km/h, once with the embedded traffic and once with SUMO's (assets/sumo/highway.sumocfg) over each
// link, in alternating rounds in this one process; the p50 frame time of each and its ratio to the
// embedded traffic's. Prints a table and writes DIR/sumo.csv.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

struct SumoBenchOptions {
  std::string out_dir = "out/bench";
  std::vector<int> sizes{1000, 10000, 50000};
  long steps = 100;        // timed SUMO steps per size
  long warmup_steps = 50;  // SUMO steps before timing (insertion settles)
  double radius_m = 600.0;
  int frames = 300;        // timed frames per round of the frame comparison (0: none)
  int rounds = 3;
  int width = 1280, height = 720;
  bool in_process = true;  // also libsumo in this process (skipped, with a note, when the module is not built)
};

// 0 when every run worked, 1 when one failed (the message says which), 2 when a file cannot be written.
int run_bench_sumo(SumoBenchOptions options);

}  // namespace cw::game
