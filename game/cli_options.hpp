// The options of each command, with their checks (cli_options.cpp); cli.cpp builds the command line
// from them. Internal to the clearway executable.
#pragma once

#include "cli.hpp"

namespace CLI {
class App;
}

namespace cw::cli {

// Options shared by play, demo, replay (`replay`: the recording's FILE instead of the scene's choices)
// and the bare `clearway`.
void add_drive_options(CLI::App& app, DriveOptions& o, bool replay);
void add_culling_options(CLI::App& app, game::BenchCullingOptions& o);
void add_physics_options(CLI::App& app, physics::BenchOptions& o);
// `sumo`: set when --backend sumo is given; `so`: that backend's options.
void add_traffic_options(CLI::App& app, traffic::BenchOptions& o, bool& sumo, game::SumoBenchOptions& so);
void add_soak_options(CLI::App& app, game::SoakOptions& o);

// A conversion of a text whose check passed while parsing: it cannot fail, and if it does the check and
// the conversion disagree, which is a bug here (it aborts).
void checked(bool converted, const char* what);

}  // namespace cw::cli
