// clearway's command line, for every command (CLI11): play, demo, replay, bench culling, bench physics,
// bench traffic and soak. Each command has --help, range checks on every number, and one style of error:
//   clearway bench culling: --repeat: expected a whole number from 1 to 100, got '0'
//   Try 'clearway bench culling --help'.
#pragma once

#include <string>

#include "clearway/game/bench_culling.hpp"
#include "clearway/game/bench_sumo.hpp"
#include "clearway/game/soak.hpp"
#include "clearway/physics/bench.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/traffic/bench.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::cli {

enum class Command { play, demo, replay, bench_culling, bench_physics, bench_traffic, soak };

// What play, demo and replay take: a drive, where it goes and how it is drawn.
struct DriveOptions {
  bool headless = false;
  std::string out = "out";
  long frames = -1;  // -1: the headless default (120), or until the window closes
  int width = 1280, height = 720;
  unsigned long long seed = 1;
  bool seed_given = false, algorithm_given = false, resolution_given = false, scene_given = false,
       vehicle_given = false;
  std::string camera;  // empty: the default
  long cars = 24;
  std::string screenshot;
  long screenshot_at = -1;
  bool print_schedule = false;
  bool any_build = false;
  std::string scene = "highway";  // empty: the smoke demo
  std::string record;             // play: record the drive here
  std::string replay;             // replay: the recording
  std::string vehicle = "sedan";
  bool autopilot = false;
  bool scripted = false;  // demo: --driver scripted
  bool hud = true;
  long seconds = -1;  // drive this long, writing a frame every second
  visibility::Algorithm algorithm = visibility::Algorithm::chcpp;
  render::Shading shading = render::Shading::per_vertex;
  // Traffic: "embedded" (the default), "sumo" (a SUMO server started here) or "sumo://HOST:PORT".
  std::string traffic = "embedded";
  std::string sumo_config;  // empty: the scene's
  int num_clients = 1, client_order = 1;
  bool traffic_given = false, clients_given = false;
};

struct CommandLine {
  Command command = Command::play;
  DriveOptions drive;
  game::BenchCullingOptions culling;
  physics::BenchOptions physics;
  traffic::BenchOptions traffic;
  bool traffic_sumo = false;  // bench traffic --backend sumo
  game::SumoBenchOptions sumo_bench;
  game::SoakOptions soak;
};

// The command's name as typed: "play", "bench culling", ...
const char* to_string(Command c);

// Parses argv into `out`. Returns -1 when the program should go on and run the command; otherwise the
// exit status: 0 after --help or --version (printed to stdout), 2 after a usage error (printed to
// stderr, in the style above).
int parse(int argc, const char* const* argv, CommandLine& out);

// A usage error found after parsing (a combination of options that cannot run): prints it in the same
// style for `command` and exits with status 2.
[[noreturn]] void usage_error(Command command, const std::string& message);

}  // namespace cw::cli
