// `clearway bench traffic`: the traffic benchmark (not a test).
//
// For each size, that many cars on a closed 3-lane ring (ring.hpp) at 20 cars/km/lane, 30% vans, stepped
// at the game's 1/120 s: the median wall time of one step (IDM, MOBIL, integration, lane lists) and of
// the poses of every car (what the ECS system writes into transforms) on one thread and on --threads,
// the step plus the poses on --threads, and vehicle updates per second next to SUMO's published figure.
// Then the long run: --hour-cars cars (2,000) for --hour-seconds simulated seconds (3,600), with
// collisions and NaNs checked every step, mean speed and flow. Prints a table and writes
// DIR/traffic.csv (DIR defaults to out/bench). Returns 0, 1 on a collision or NaN in the long run, 2 when
// a file cannot be written. The command line (game/cli_options.cpp) fills BenchOptions.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace cw::traffic {

struct BenchOptions {
  std::string out_dir = "out/bench";
  std::vector<int> sizes{1000, 10000, 50000};  // cars on the ring, one timed run each
  long steps = 600;                            // timed steps per size
  long hour_seconds = 3600;                    // simulated seconds of the long run
  long hour_cars = 2000;                       // cars in the long run
  unsigned threads = 0;                        // for the poses' second timing (0: one per core)
};

int run_bench(const BenchOptions& options, std::ostream& out);

}  // namespace cw::traffic
