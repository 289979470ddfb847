// `clearway soak`: a long headless drive that checks the simulation stays sound, for `make soak`.
//
// The scripted driver (scripted_driver.hpp) drives the player's car, with full physics, through a scene's
// traffic for N simulated minutes at 60 frames a second (two 120 Hz steps each), at a small resolution
// since only the simulation is under test. The minutes are a run of drives of a few minutes each, every
// one in a fresh scene with the next traffic seed (no shipped road is 30 minutes long). After every fixed step it checks that no car on physics and no
// AI car has a non-finite state, and counts the AI-AI collisions (traffic::TrafficSim::count_collisions).
// Once a simulated minute it prints the resident memory (/proc/self/statm), judged within each drive
// against the end of its first minute (when its pools have reached their size) and reported across
// drives. Exit status 1 when any NaN or collision was seen or memory grew within a drive by more than the
// allowed fraction, 2 when the scene cannot be built. The command line (game/cli.cpp) fills SoakOptions.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

struct SoakOptions {
  double minutes = 30.0;       // simulated minutes in all
  std::string scene = "highway";
  long long seed = -1;         // the first drive's traffic seed; < 0: the scene's
  double drive_minutes = 3.0;  // minutes of each scripted drive, every one in a fresh scene
  double max_growth_pct = 1.0;  // allowed growth of resident memory within a drive after its first minute
};

int run_soak(const SoakOptions& options);

}  // namespace cw::game
