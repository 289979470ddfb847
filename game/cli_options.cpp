// The options of each command and how their values are checked (cli.cpp parses with them). Each
// option converts its text where it is declared, once its check has passed.
#include "cli_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "clearway/game/bench_culling.hpp"
#include "clearway/game/bench_sumo.hpp"
#include "clearway/game/soak.hpp"
#include "clearway/physics/bench.hpp"
#include "clearway/traffic/bench.hpp"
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

}  // namespace

void checked(bool converted, const char* what) {
  if (!converted) {
    std::fprintf(stderr, "clearway: internal error: %s passed its check but did not convert\n", what);
    std::abort();
  }
}

// Options that the run needs to know were given say so where they are declared.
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
         "the exchange with a context subscription over TraCI and in process, and the highway's frame time "
         "beside the embedded traffic's)")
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
  app.add_option("--threads", o.threads,
                 "embedded: threads for the poses' second timing (default 0: one per core)")
      ->type_name("N")
      ->check(validator(whole(0, 256)));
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

}  // namespace cw::cli
