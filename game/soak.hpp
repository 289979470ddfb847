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
// allowed fraction, 2 on a usage error.
#pragma once

#include <string>
#include <vector>

namespace cw::game {

int soak_main(const std::vector<std::string>& args);

}  // namespace cw::game
