#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "clearway/game/replay.hpp"
#include "clearway/platform/address.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/visibility/adaptive.hpp"
#include "cli_options.hpp"

namespace cw::cli {
namespace {

constexpr const char* kDescription =
    "Runs the Clearway driving simulator: a scene on an OpenDRIVE road network with lane-following traffic, "
    "culled by the chosen visibility algorithm and drawn by the renderer. 'play' (the default) puts you at "
    "the wheel of a car with full physics; 'demo' and headless runs let the autopilot (or, with --driver "
    "scripted, a scripted driver) drive.";

constexpr std::size_t kHelpWidth = 100;   // characters per line of --help
constexpr std::size_t kOptionColumn = 30;  // where option descriptions start

// `text` broken at spaces into lines of at most `width` characters, joined by "\n".
std::string wrap(const std::string& text, std::size_t width) {
  std::string out, line;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

// CLI11's help, with descriptions wrapped to the line width (CLI11 2.1 indents after each "\n" itself).
class Formatter : public CLI::Formatter {
 public:
  Formatter() { column_width(kOptionColumn); }
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap(opt->get_description(), kHelpWidth - kOptionColumn);
  }
  std::string make_description(const CLI::App* app) const override {
    const std::string d = app->get_description();
    return d.empty() ? std::string{} : wrap(d, kHelpWidth) + "\n";
  }
  std::string make_footer(const CLI::App* app) const override {
    const std::string f = app->get_footer();
    return f.empty() ? std::string{} : wrap(f, kHelpWidth) + "\n";
  }
};

// A subcommand's one-line summary (its entry in its parent's list) and the paragraph its own --help
// opens with.
CLI::App* add_command(CLI::App& parent, const std::string& name, const std::string& summary,
                      const std::string& paragraph = "") {
  CLI::App* sub = parent.add_subcommand(name, summary);
  if (!paragraph.empty()) sub->footer(paragraph);
  sub->set_help_flag("-h,--help", "show this text");
  return sub;
}

bool has_command(const CLI::App& app, std::string_view name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == name) return true;
  return false;
}

// The deepest command being parsed when an error came ("bench culling", "replay", or "" for the top).
std::string parsing_path(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    if (sub->parsed()) {
      const std::string rest = parsing_path(*sub);
      return sub->get_name() + (rest.empty() ? "" : " " + rest);
    }
  }
  return {};
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  const std::string prog = path.empty() ? "clearway" : "clearway " + path;
  std::fprintf(stderr, "%s: %s\nTry '%s --help'.\n", prog.c_str(), message.c_str(), prog.c_str());
  std::exit(2);
}

}  // namespace

const char* to_string(Command c) {
  switch (c) {
    case Command::play:
      return "play";
    case Command::demo:
      return "demo";
    case Command::replay:
      return "replay";
    case Command::bench_culling:
      return "bench culling";
    case Command::bench_physics:
      return "bench physics";
    case Command::bench_traffic:
      return "bench traffic";
    case Command::soak:
      return "soak";
  }
  return "?";
}

void usage_error(Command command, const std::string& message) {
  fail(command == Command::play ? "" : to_string(command), message);
}

int parse(int argc, const char* const* argv, CommandLine& out) {
  CLI::App app(kDescription, "clearway");
  app.formatter(std::make_shared<Formatter>());
  app.set_help_flag("-h,--help", "show this text");
  app.set_version_flag("--version", std::string("clearway ") + game::program_version() + " (build " +
                                        game::build_id() + ")",
                       "print the version and the build id");
  app.require_subcommand(0, 1);
  // An option given twice takes its last value, as before CLI11 (and so a value can be overridden).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  DriveOptions& d = out.drive;

  add_drive_options(app, d, false);
  CLI::App* play = add_command(app, "play", "drive in a window (the default; needs a display)");
  add_drive_options(*play, d, false);
  CLI::App* demo = add_command(app, "demo", "the same drive, meant for --headless runs that write frames");
  add_drive_options(*demo, d, false);
  CLI::App* replay = add_command(
      app, "replay", "replay a recorded drive and check that it reproduces it bit for bit",
      "Replays a drive recorded with 'clearway play --record FILE' and checks that it reproduces it bit for bit "
      "(the state hash, second by second). Exit status 1 if it does not.");
  add_drive_options(*replay, d, true);

  CLI::App* bench = add_command(app, "bench", "the benchmarks: culling, physics and traffic");
  bench->require_subcommand(1);
  CLI::App* culling = add_command(
      *bench, "culling", "run time against error of every visibility algorithm",
      "Runs every chosen visibility algorithm over the same deterministic drive and measures run time against "
      "error. Each run rebuilds the scene from the seed, drives --frames frames at one speed (after --warmup "
      "frames that every run drives too but are not counted) and renders the ground truth off the clock.");
  add_culling_options(*culling, out.culling);
  CLI::App* physics = add_command(
      *bench, "physics", "vehicle physics run time against error per integrator and step",
      "Every integrator (semi-implicit Euler and RK4, with and without sub-steps) at steps 1/1000 ... 1/30 s on an "
      "ISO 3888-1 double lane change and braking in a turn at 80 km/h: run time per simulated second and "
      "trajectory error against RK4 at 1/4000 s; then one player step and 200 cars per 120 Hz frame.");
  add_physics_options(*physics, out.physics);
  CLI::App* traffic = add_command(
      *bench, "traffic", "traffic AI step time at 1,000 to 50,000 cars, and a long run",
      "For each size, that many cars on a closed 3-lane ring at 20 cars/km/lane: the median time of one 1/120 s "
      "step and of the cars' poses over --steps steps; then --hour-cars cars for --hour-seconds simulated "
      "seconds, checked for collisions and NaN every step. With --backend sumo: for each size a generated SUMO "
      "grid with that many vehicles (SUMO's step, and the game's exchange with a --radius context "
      "subscription over TraCI and in process), then the highway's p50 frame time with SUMO's traffic over "
      "each beside the embedded one's.");
  add_traffic_options(*traffic, out.traffic, out.traffic_sumo, out.sumo_bench);
  CLI::App* soak = add_command(
      app, "soak", "a long headless drive checked for NaN, AI collisions and memory growth",
      "A long headless drive that checks the simulation stays sound: scripted drives, one after another, at the "
      "wheel of a sedan with full physics in the scene's traffic. After every 120 Hz step: no NaN in any car, no "
      "AI-AI collision. Every simulated minute: resident memory, judged within each drive against the end of its "
      "first minute, and reported across drives. Exit status 0 when the drive stayed sound, 1 when it did not, "
      "2 on a usage error. ('make soak' drives 30 minutes.)");
  add_soak_options(*soak, out.soak);

  // A command name CLI11 does not know would read as a stray argument; name what is expected instead.
  if (argc > 1 && argv[1][0] != '-' && !has_command(app, argv[1]))
    fail("", "unknown command '" + std::string(argv[1]) + "'; expected play, demo, replay, bench or soak");
  if (argc > 1 && std::string_view(argv[1]) == "bench") {
    const std::string what = argc > 2 ? argv[2] : "";
    const bool help = what == "--help" || what == "-h";
    if (!help && (what.empty() || what[0] == '-' || !has_command(*bench, what)))
      fail("bench", "expected 'bench culling', 'bench physics' or 'bench traffic', got " +
                        (what.empty() ? std::string("nothing") : "'" + what + "'"));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    fail(parsing_path(app), e.what());
  }

  // Which command ran. Every option has already written its value where it was declared.
  out.command = Command::play;
  if (demo->parsed()) out.command = Command::demo;
  if (replay->parsed()) out.command = Command::replay;
  if (culling->parsed()) out.command = Command::bench_culling;
  if (physics->parsed()) out.command = Command::bench_physics;
  if (traffic->parsed()) out.command = Command::bench_traffic;
  if (soak->parsed()) out.command = Command::soak;

  // What no single option can check: combinations, and what depends on the command.
  if (out.command == Command::play || out.command == Command::demo || out.command == Command::replay) {
    if (out.command == Command::replay && d.replay.empty())
      usage_error(Command::replay, "expected the recording to replay, e.g. 'clearway replay drive.cwrec'");
    if (d.screenshot_at >= 0) {
      const long frames = d.frames >= 0    ? d.frames
                          : d.seconds >= 0 ? d.seconds * 60
                          : d.headless     ? 120  // the headless default, as main() runs it
                                           : -1;
      if (frames >= 0 && d.screenshot_at >= frames)
        usage_error(out.command, "--screenshot-at: frame " + std::to_string(d.screenshot_at) +
                                     " is past the last frame (" + std::to_string(frames - 1) + ")");
    }
    if (d.scripted && out.command != Command::demo)
      usage_error(out.command, "--driver: only 'clearway demo' takes a driver ('play' is driven by you)");
    if (d.scripted && d.scene.empty()) usage_error(out.command, "--driver scripted: needs a road scene, not --smoke");
    if (!d.sumo_config.empty() && !d.traffic_given) d.traffic = "sumo";
    const bool sumo = d.traffic != "embedded";
    if (!sumo && !d.sumo_config.empty())
      usage_error(out.command, "--sumo-config: SUMO's configuration is for --traffic sumo, not --traffic embedded");
    if (!sumo && d.clients_given)
      usage_error(out.command, "--num-clients and --client-order: drivers sharing a SUMO server; add --traffic sumo "
                               "or --traffic sumo://HOST:PORT");
    if (d.traffic == "libsumo" && d.clients_given)
      usage_error(out.command, "--num-clients and --client-order: drivers sharing a SUMO server; --traffic libsumo "
                               "runs SUMO in this process, for one driver (use --traffic sumo)");
    if (d.client_order > d.num_clients)
      usage_error(out.command, "--client-order " + std::to_string(d.client_order) + ": expected 1 to --num-clients (" +
                                   std::to_string(d.num_clients) + ")");
    if (sumo && d.scene.empty()) usage_error(out.command, "--traffic " + d.traffic + ": needs a road scene, not --smoke");
    if (sumo && !d.record.empty())
      usage_error(out.command, "--record: records drives with the embedded traffic; SUMO's is another program's "
                               "state, which a replay cannot rebuild");
    std::string host;
    int port = 0;
    // The address is checked here, so a typo is a usage error rather than a failed connection.
    if (d.traffic.starts_with("sumo://") && !platform::parse_host_port(d.traffic, "sumo://", host, port))
      usage_error(out.command, "--traffic: expected sumo://HOST:PORT with a port from 1 to 65535, got '" + d.traffic + "'");
  }
  return -1;
}

}  // namespace cw::cli
