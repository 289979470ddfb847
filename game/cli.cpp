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

namespace cw::cli {
namespace {

// ---- Validators: each returns "" for a good value, else what was expected and what came. CLI11 puts the
// option's name in front ("--frames: expected ...").

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string range_text(double lo, double hi) {
  std::ostringstream s;
  s.precision(10);
  s << lo << " to " << hi;
  return s.str();
}

// A whole number in [lo, hi], digits only (no sign unless negative, no exponent, nothing after).
bool parse_whole(const std::string& text, double lo, double hi, long long& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno || *end != '\0') return false;
  out = v;
  return static_cast<double>(v) >= lo && static_cast<double>(v) <= hi;
}

bool parse_number(const std::string& text, double lo, double hi, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return v >= lo && v <= hi;
}

using Check = std::function<std::string(const std::string&)>;

Check whole(double lo, double hi) {
  return [lo, hi](const std::string& text) -> std::string {
    long long v = 0;
    if (parse_whole(text, lo, hi, v)) return {};
    return "expected a whole number from " + range_text(lo, hi) + ", got " + quoted(text);
  };
}

Check number(double lo, double hi) {
  return [lo, hi](const std::string& text) -> std::string {
    double v = 0;
    if (parse_number(text, lo, hi, v)) return {};
    return "expected a number from " + range_text(lo, hi) + ", got " + quoted(text);
  };
}

Check algorithm_name() {
  return [](const std::string& text) -> std::string {
    visibility::Algorithm a{};
    if (visibility::parse_algorithm(text, a)) return {};
    return std::string("expected ") + visibility::algorithm_names() + ", got " + quoted(text);
  };
}

Check one_of(std::vector<std::string> names) {
  return [names = std::move(names)](const std::string& text) -> std::string {
    for (const std::string& n : names)
      if (n == text) return {};
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i)
      list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return "expected " + list + ", got " + quoted(text);
  };
}

bool parse_resolution(const std::string& text, int& w, int& h) {
  char tail = 0;
  return std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) == 2 && w > 0 && h > 0 && w <= 16384 && h <= 16384;
}

Check resolution() {
  return [](const std::string& text) -> std::string {
    int w = 0, h = 0;
    if (parse_resolution(text, w, h)) return {};
    return "expected WIDTHxHEIGHT such as 1280x720 (each 1 to 16384), got " + quoted(text);
  };
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// A comma-separated list of at least one item, each passing `item`.
Check list_of(Check item, std::string what) {
  return [item = std::move(item), what = std::move(what)](const std::string& text) -> std::string {
    const std::vector<std::string> items = split(text);
    if (items.empty()) return "expected a comma-separated list of " + what + ", got " + quoted(text);
    for (const std::string& i : items)
      if (std::string e = item(i); !e.empty()) return e;
    return {};
  };
}

// A conversion of a text whose check passed while parsing: it cannot fail, and if it does the check and
// the conversion disagree, which is a bug here.
void checked(bool converted, const char* what) {
  if (!converted) {
    std::fprintf(stderr, "clearway: internal error: %s passed its check but did not convert\n", what);
    std::abort();
  }
}

CLI::Validator validator(Check check) {
  return CLI::Validator([check = std::move(check)](std::string& text) { return check(text); }, "");
}

// ---- Options shared by play, demo, replay and the bare `clearway`.


// A checked comma-separated list, converted item by item.
template <typename T, typename Convert>
std::vector<T> list_values(const std::string& text, Convert convert) {
  std::vector<T> out;
  for (const std::string& item : split(text)) out.push_back(convert(item));
  return out;
}
int to_int(const std::string& s) {
  return std::atoi(s.c_str());
}
double to_double(const std::string& s) {
  return std::strtod(s.c_str(), nullptr);
}

// Each option converts its text where it is declared, once its check has passed; options that the run
// needs to know were given say so there too.
void add_drive_options(CLI::App& app, DriveOptions& o, bool replay) {
  app.add_flag("--headless", o.headless, "render off-screen through EGL; needs no display");
  app.add_option("--out", o.out, "headless: folder for the output frames (default: out)")->type_name("DIR");
  app.add_option("--frames", o.frames,
                 "frames to run; headless default 120 (2 s at 60 fps), in a window: until it is closed")
      ->type_name("N")
      ->check(validator(whole(1, 1e7)));
  app.add_option_function<std::string>(
         "--resolution",
         [&o](const std::string& v) {
           checked(parse_resolution(v, o.width, o.height), "--resolution");
           o.resolution_given = true;
         },
         "frame size in pixels (default 1280x720)")
      ->type_name("WxH")
      ->check(validator(resolution()));
  app.add_option("--seed", o.seed, "traffic seed (default: the scene's; 1 in the smoke demo)")
      ->type_name("N")
      ->check(validator(whole(0, 2e9)))
      ->each([&o](const std::string&) { o.seed_given = true; });
  auto* scene = app.add_option("--scene", o.scene,
                               "drive a scene: highway, hills, town (assets/scenes/*.json) or a scene .json file")
                    ->type_name("NAME|FILE")
                    ->each([&o](const std::string&) { o.scene_given = true; });
  auto* road = app.add_option_function<std::string>(
                      "--road",
                      [&o](const std::string& v) {
                        o.scene = v;
                        o.scene_given = true;
                      },
                      "drive any OpenDRIVE road network with default terrain and traffic")
                   ->type_name("FILE.xodr")
                   ->check(validator([](const std::string& text) -> std::string {
                     if (std::filesystem::path(text).extension() == ".xodr") return {};
                     return "expected a .xodr file, got " + quoted(text);
                   }));
  auto* smoke = app.add_flag_callback(
      "--smoke",
      [&o] {
        o.scene.clear();
        o.scene_given = true;
      },
      "the smoke demo: cars on an endless three-lane strip, no road network");
  scene->excludes(road)->excludes(smoke);
  road->excludes(smoke);
  app.add_option("--cars", o.cars, "number of traffic cars in the smoke demo (default 24)")
      ->type_name("N")
      ->check(validator(whole(0, 100'000)));
  app.add_option("--vehicle", o.vehicle,
                 "the car you drive: a shipped name (assets/vehicles/NAME.json, default sedan) or the path of a "
                 "vehicle .json of your own, its model beside it")
      ->type_name("NAME|FILE")
      ->each([&o](const std::string&) { o.vehicle_given = true; });
  app.add_flag("--autopilot", o.autopilot, "play: let the autopilot drive instead of you");
  app.add_option_function<std::string>(
         "--driver", [&o](const std::string& v) { o.scripted = v == "scripted"; },
         "demo: who drives: autopilot (the default: the ego car follows its lane, kinematic) or "
                 "scripted (a scripted driver at the wheel of --vehicle, through the player's controls: a "
                 "standstill start, full braking, a lane change, a rear-end into traffic, 30 s pressed "
                 "against it, reverse; it prints its phase every second)")
      ->type_name("NAME")
      ->check(validator(one_of({"autopilot", "scripted"})));
  app.add_flag_callback("--no-hud", [&o] { o.hud = false; }, "play: no heads-up display");
  app.add_option("--record", o.record,
                 "play: record the drive (inputs, scene, vehicle, seed, build) for 'clearway replay'; written "
                 "as it goes, and finished on Ctrl-C, SIGTERM or closing the window")
      ->type_name("FILE");
  app.add_option("--seconds", o.seconds,
                 "drive N seconds (60 frames each), writing DIR/second_NNNN.png every second and a summary "
                 "(distance, fps, culling figures)")
      ->type_name("N")
      ->check(validator(whole(0, 100'000)));
  app.add_option("--camera", o.camera,
                 "driver (the default headless), chase (play's default), bumper, free or culling (the top-down "
                 "culling view: frustum, look-ahead, hierarchy nodes by state, culled cars)")
      ->type_name("NAME")
      ->check(validator(one_of({"driver", "chase", "bumper", "free", "culling"})));
  app.add_option_function<std::string>(
         "--algorithm",
         [&o](const std::string& v) {
           checked(visibility::parse_algorithm(v, o.algorithm), "--algorithm");
           o.algorithm_given = true;
         },
         "visibility: none, vfc, stop-and-wait, chc, chc++ (the default: the fastest at no error in "
                 "'clearway bench culling' on this machine), adaptive or oracle")
      ->type_name("NAME")
      ->check(validator(algorithm_name()));
  app.add_option_function<std::string>(
         "--shading", [&o](const std::string& v) { checked(render::parse_shading(v, o.shading), "--shading"); },
         "vertex (default) or pixel: where the sun's Lambert term is evaluated; per vertex is exact "
                 "on flat faces and about 20 % faster on llvmpipe, per pixel is the reference")
      ->type_name("MODE")
      ->check(validator(one_of({"vertex", "pixel"})));
  app.add_option("--screenshot", o.screenshot,
                 "save the last frame as PNG (default headless: DIR/smoke.png; a window needs --frames)")
      ->type_name("FILE");
  app.add_option("--screenshot-at", o.screenshot_at, "also save frame K (0-based) as DIR/frame_K.png")
      ->type_name("K")
      ->check(validator(whole(0, 1e7)));
  app.add_flag("--print-schedule", o.print_schedule, "print the system pipeline with per-system timings at exit");
  if (!replay) {
    app.add_option("--traffic", o.traffic,
                   "where the AI traffic comes from: embedded (the default: Clearway's IDM/MOBIL), sumo (a SUMO "
                   "server started here on --sumo-config, or the scene's), sumo://HOST:PORT (a running SUMO "
                   "server, one driver of --num-clients) or libsumo (SUMO in this process, on --sumo-config or "
                   "the scene's)")
        ->type_name("SOURCE")
        ->check(validator([](const std::string& text) -> std::string {
          if (text == "embedded" || text == "sumo" || text == "libsumo" || text.starts_with("sumo://")) return {};
          return "expected embedded, sumo, sumo://HOST:PORT or libsumo, got " + quoted(text);
        }))
        ->each([&o](const std::string&) { o.traffic_given = true; });
    app.add_option("--sumo-config", o.sumo_config,
                   "the SUMO configuration for --traffic sumo or libsumo (default: the scene's; the highway ships "
                   "assets/sumo/highway.sumocfg); given alone, it means --traffic sumo")
        ->type_name("FILE.sumocfg")
        ->check(validator([](const std::string& text) -> std::string {
          if (std::filesystem::path(text).extension() == ".sumocfg") return {};
          return "expected a .sumocfg file, got " + quoted(text);
        }));
    app.add_option("--num-clients", o.num_clients,
                   "SUMO: drivers sharing one SUMO server (default 1); a server started here waits for all of "
                   "them, each connecting with sumo://HOST:PORT and its own --client-order")
        ->type_name("N")
        ->check(validator(whole(1, 64)))
        ->each([&o](const std::string&) { o.clients_given = true; });
    app.add_option("--client-order", o.client_order,
                   "SUMO: this driver's place among --num-clients, 1 to N (default 1)")
        ->type_name("K")
        ->check(validator(whole(1, 64)))
        ->each([&o](const std::string&) { o.clients_given = true; });
  }
  if (replay) {
    app.add_option("FILE", o.replay, "the recording ('clearway play --record FILE')")->type_name("");
    app.add_flag("--any-build", o.any_build,
                 "replay a recording made by another build, reporting where it diverges (by default only the "
                 "build that recorded a drive replays it)");
  }
}

void add_culling_options(CLI::App& app, game::BenchCullingOptions& o) {
  app.add_option("--scene", o.scene, "highway (default), hills, town, or a scene .json file")->type_name("NAME|FILE");
  app.add_option_function<std::string>(
         "--algorithms",
         [&o](const std::string& v) {
           o.algorithms = list_values<visibility::Algorithm>(v, [](const std::string& name) {
             visibility::Algorithm a{};
             checked(visibility::parse_algorithm(name, a), "--algorithms");
             return a;
           });
         },
                 "comma-separated (default: none,vfc,stop-and-wait,chc,chc++,adaptive,oracle)")
      ->type_name("LIST")
      ->check(validator(list_of(algorithm_name(), "algorithms")));
  app.add_option_function<std::string>(
         "--speeds", [&o](const std::string& v) { o.speeds = list_values<double>(v, to_double); },
         "ego speeds in km/h (default: 30,60,90,120,150)")
      ->type_name("LIST")
      ->check(validator(list_of(number(0, 400), "speeds in km/h")));
  app.add_option("--frames", o.frames, "measured frames per run (default 120)")
      ->type_name("N")
      ->check(validator(whole(1, 1e6)));
  app.add_option("--warmup", o.warmup, "frames driven before measuring (default 10)")
      ->type_name("N")
      ->check(validator(whole(0, 1e5)));
  app.add_option_function<std::string>(
         "--resolution",
         [&o](const std::string& v) { checked(parse_resolution(v, o.width, o.height), "--resolution"); },
         "(default 1280x720)")
      ->type_name("WxH")
      ->check(validator(resolution()));
  app.add_option("--seed", o.seed, "traffic seed (default: the scene's)")->type_name("N")->check(validator(whole(0, 4e9)));
  app.add_option_function<std::string>(
         "--levels", [&o](const std::string& v) { o.levels = list_values<int>(v, to_int); }, "threshold levels for adaptive runs, 1-4 (default: 2)")
      ->type_name("LIST")
      ->check(validator(list_of(whole(1, visibility::kThresholdLevels), "levels")));
  app.add_option_function<std::string>(
         "--lookahead", [&o](const std::string& v) { o.lookahead = v == "on"; }, "adaptive look-ahead distance culling (default on)")
      ->type_name("on|off")
      ->check(validator(one_of({"on", "off"})));
  app.add_option("--budget", o.budget_ms, "adaptive: also hold this frame budget with the controller (default: off)")
      ->type_name("MS")
      ->check(validator(number(1, 1000)));
  app.add_option_function<std::string>(
         "--oracle-thresholds", [&o](const std::string& v) { o.oracle_thresholds = list_values<int>(v, to_int); },
                 "also run the oracle drawing only objects that cover more than each of these many pixels (e.g. "
                 "16,64,256): the fastest any culler could be for that error")
      ->type_name("LIST")
      ->check(validator(list_of(whole(1, 1e7), "pixel counts")));
  app.add_option("--truth-every", o.truth_every, "ground truth on every K-th frame (default 4; 1 = every frame)")
      ->type_name("K")
      ->check(validator(whole(1, 1e6)));
  app.add_option("--repeat", o.repeat,
                 "run the whole plan N times over, one round after another (default 1): the targets table gives "
                 "each round's figure and judges their median")
      ->type_name("N")
      ->check(validator(whole(1, 100)));
  app.add_option_function<std::string>(
         "--shading", [&o](const std::string& v) { checked(render::parse_shading(v, o.shading), "--shading"); },
         "vertex (default) or pixel: where lighting is evaluated")
      ->type_name("MODE")
      ->check(validator(one_of({"vertex", "pixel"})));
  app.add_option("--replay", o.replay,
                 "drive a recording ('clearway play --record FILE') instead of the autopilot: its scene, vehicle, "
                 "seed and inputs; --speeds does not apply, each run reports the drive's mean speed, and "
                 "--frames is capped at the recording's length")
      ->type_name("FILE");
  app.add_option("--out", o.out, "output folder (default: bench_out/culling)")->type_name("DIR");
  app.add_flag_callback("--no-plots", [&o] { o.plots = false; }, "do not run gnuplot");
}

void add_physics_options(CLI::App& app, physics::BenchOptions& o) {
  app.add_option("--out", o.out_dir,
                 "where physics.csv, physics_targets.csv and physics_pareto.png go (default: bench_out/physics)")
      ->type_name("DIR");
  app.add_flag("--quick", o.quick, "one timed repeat per run instead of 5, fewer frames for the 200 cars");
  app.add_option("--repeats", o.repeats, "timed repeats per run (default 5); each repeat times every run once, in turn")
      ->type_name("N")
      ->check(validator(whole(1, 1000)));
}

void add_traffic_options(CLI::App& app, traffic::BenchOptions& o, bool& sumo, game::SumoBenchOptions& so) {
  app.add_option_function<std::string>(
         "--backend", [&sumo](const std::string& v) { sumo = v == "sumo"; },
         "embedded (the default: Clearway's IDM/MOBIL on a ring) or sumo (SUMO on generated grids: its step, "
         "the TraCI exchange with a context subscription, and the highway's frame time beside the embedded "
         "traffic's)")
      ->type_name("NAME")
      ->check(validator(one_of({"embedded", "sumo"})));
  app.add_option_function<std::string>(
         "--out", [&o, &so](const std::string& v) { o.out_dir = so.out_dir = v; },
         "where traffic.csv (sumo: sumo.csv) goes (default: out/bench)")
      ->type_name("DIR");
  app.add_option_function<std::string>(
         "--sizes", [&o, &so](const std::string& v) { o.sizes = so.sizes = list_values<int>(v, to_int); },
         "cars (sumo: vehicles), one timed run each (default: 1000,10000,50000)")
      ->type_name("LIST")
      ->check(validator(list_of(whole(1, 1e6), "car counts")));
  app.add_option_function<std::string>(
         "--steps", [&o, &so](const std::string& v) { o.steps = so.steps = std::atol(v.c_str()); },
         "timed steps per size (default 600; sumo: SUMO steps, default 100)")
      ->type_name("N")
      ->check(validator(whole(1, 1e8)));
  app.add_option("--hour-seconds", o.hour_seconds, "embedded: simulated seconds of the long run (default 3600)")
      ->type_name("S")
      ->check(validator(whole(1, 1e7)));
  app.add_option("--hour-cars", o.hour_cars, "embedded: cars in the long run (default 2000)")
      ->type_name("N")
      ->check(validator(whole(1, 1e6)));
  app.add_option("--radius", so.radius_m, "sumo: the context subscription's radius around the ego in m (default 600)")
      ->type_name("M")
      ->check(validator(whole(10, 1e5)));
  app.add_option("--warmup-steps", so.warmup_steps, "sumo: SUMO steps before timing (default 50)")
      ->type_name("N")
      ->check(validator(whole(0, 1e6)));
  app.add_option("--frames", so.frames,
                 "sumo: timed frames of the highway per round and traffic source (default 300; 0: no frame "
                 "comparison)")
      ->type_name("N")
      ->check(validator(whole(0, 1e6)));
  app.add_option("--rounds", so.rounds, "sumo: rounds of the frame comparison, alternating the sources (default 3)")
      ->type_name("N")
      ->check(validator(whole(1, 100)));
  app.add_option_function<std::string>(
         "--resolution", [&so](const std::string& v) { checked(parse_resolution(v, so.width, so.height), "--resolution"); },
         "sumo: frame size of the frame comparison (default 1280x720)")
      ->type_name("WxH")
      ->check(validator(resolution()));
}

void add_soak_options(CLI::App& app, game::SoakOptions& o) {
  app.add_option("--minutes", o.minutes, "simulated minutes to drive (default 30; fractions allowed, at least 1/60)")
      ->type_name("N")
      ->check(validator(number(1.0 / 60.0, 24 * 60)));
  app.add_option("--scene", o.scene, "a shipped scene (default highway)")->type_name("NAME");
  app.add_option("--seed", o.seed, "the first drive's traffic seed (default 1); each next drive takes the next")
      ->type_name("N")
      ->check(validator(whole(0, 4294967295.0)));
  app.add_option("--drive-minutes", o.drive_minutes,
                 "minutes of each scripted drive (default 3): the script takes about 2, then the car drives on "
                 "in traffic; every drive starts in a fresh scene")
      ->type_name("N")
      ->check(validator(number(1.0 / 60.0, 24 * 60)));
  app.add_option("--max-growth", o.max_growth_pct,
                 "allowed growth of resident memory after the first minute, in % (default 1)")
      ->type_name("PCT")
      ->check(validator(number(0, 1000)));
}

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
      "grid with that many vehicles (SUMO's step, a bare TraCI step, the game's exchange with a --radius "
      "context subscription), then the highway's p50 frame time with SUMO's traffic beside the embedded one's.");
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
