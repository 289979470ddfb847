// `clearway bench physics`: the physics benchmark (not a test).
//
// Runs every integrator (semi-implicit Euler with the default sub-steps h ≤ 1/480 s and without them, RK4
// likewise) at every step 1/1000, 1/480, 1/240, 1/120, 1/60 and 1/30 s on two manoeuvres (manoeuvres.hpp):
// an ISO 3888-1 double lane change at 80 km/h and braking in a turn (R = 100 m, 80 km/h, then full brake).
// The driver's inputs are recorded once (closed loop, RK4 at 1/4000 s) and replayed by every run, so runs
// differ only by their integration. Measures, per run: the run time per simulated second (median of 5
// repeats, one thread; 1 with --quick, N with --repeats N; each repeat times every run once in turn, so
// that a slow spell of the machine falls on all runs alike, and the interquartile range over the repeats
// is reported as the timing noise) and the error against the reference (RK4 at 1/4000 s): max and RMS
// distance of the centre of mass every 0.1 s, and the final speed error. Then the targets: one player
// vehicle step at the default setting (µs, target ≤ 20) and one 120 Hz frame of 200 cars (ms, target ≤ 4).
// The verdict on the default also lists the runs with the same sub-step h (dt / sub-steps): they do the
// same work per simulated second and differ from it only in how often the controls are read.
//
// Prints a table, writes DIR/physics.csv, DIR/physics_targets.csv and, with gnuplot, DIR/physics_pareto.png
// (max position error against run time, log-log, the Pareto front and the default marked); DIR defaults to
// bench_out/physics. The default setting is the library's: euler, 1/120 s, sub-steps h ≤ 1/480 s. Returns
// 0, or 1 when a file cannot be written. The command line (game/cli.cpp) fills BenchOptions.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace cw::physics {

struct BenchOptions {
  std::string out_dir = "bench_out/physics";
  bool quick = false;  // one timed repeat per run instead of 5, fewer frames for the 200 cars
  int repeats = 0;     // timed repeats per run; 0: 5, or 1 with `quick`
};

int run_bench(const BenchOptions& options, std::ostream& out);

}  // namespace cw::physics
