#include "clearway/game/scene_desc.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>

#include "clearway/content/json_fields.hpp"
#include "clearway/platform/json_text.hpp"

#ifndef CW_SOURCE_ASSETS
#define CW_SOURCE_ASSETS "assets"
#endif
#ifndef CW_INSTALL_ASSETS
#define CW_INSTALL_ASSETS ""
#endif

namespace cw::game {

using nlohmann::json;

namespace {

// A folder holding Clearway's assets: it has their scenes/ and roads/.
bool holds_assets(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_directory(p / "scenes", ec) && std::filesystem::is_directory(p / "roads", ec);
}

std::string& assets_dir_override() {
  static std::string dir;
  return dir;
}

}  // namespace

void set_assets_dir(std::string dir) {
  assets_dir_override() = std::move(dir);
}

std::string assets_dir() {
  if (!assets_dir_override().empty()) return assets_dir_override();
  // As an installed program finds its data: beside the executable (a moved or unpacked build), then
  // under its install prefix (bin/../share/clearway); then $CLEARWAY_ASSETS; then the prefix this library
  // was configured to install into (a program of its own, linked against the installed package); then
  // the source tree, for a run from the build tree.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    const std::filesystem::path dir = exe.parent_path();
    for (const std::filesystem::path& p : {dir / "assets", dir.parent_path() / "share" / "clearway"})
      if (holds_assets(p)) return p.string();
  }
  if (const char* env = std::getenv("CLEARWAY_ASSETS"); env && *env) return env;
  // An empty install prefix (a build without one) must not mean the working folder.
  if (*CW_INSTALL_ASSETS != '\0' && holds_assets(CW_INSTALL_ASSETS)) return CW_INSTALL_ASSETS;
  return CW_SOURCE_ASSETS;
}

Status load_scene_desc(const std::string& path, SceneDesc& out) {
  json j;
  if (Status st = platform::read_json_file(path, j, "cannot open the scene file"); !st) return st;
  if (!j.is_object()) return {Errc::bad_format, path + ": not a JSON object"};
  content::JsonFields r(path);
  SceneDesc d;
  const json *terrain = nullptr, *traffic = nullptr, *spawn = nullptr;
  double seed = 1, tseed = 1, lane = -1;
  bool ok = r.string(j, "", "name", d.name, true) && r.string(j, "", "description", d.description, false) &&
            r.string(j, "", "road", d.road, true) && r.string(j, "", "sumo", d.sumo, false) &&
            r.object(j, "", "terrain", terrain) &&
            r.object(j, "", "traffic", traffic) && r.object(j, "", "spawn", spawn) &&
            r.number(j, "", "time_of_day_h", 0, 24, d.time_of_day_h) &&
            r.number(j, "", "fog_m", 0, 1e5, d.fog_m);
  if (ok && terrain) {
    ok = r.boolean(*terrain, "/terrain", "enabled", d.terrain) &&
         r.number(*terrain, "/terrain", "seed", 0, 4e9, seed) &&
         r.number(*terrain, "/terrain", "amplitude_m", 0, 500, d.terrain_amplitude_m) &&
         r.number(*terrain, "/terrain", "wavelength_m", 10, 1e5, d.terrain_wavelength_m);
  }
  if (ok && traffic) {
    ok = r.number(*traffic, "/traffic", "cars_per_km_per_lane", 0, 200, d.cars_per_km_per_lane) &&
         r.number(*traffic, "/traffic", "van_fraction", 0, 1, d.van_fraction) &&
         r.number(*traffic, "/traffic", "truck_fraction", 0, 1, d.truck_fraction) &&
         r.number(*traffic, "/traffic", "radius_m", 0, 1e5, d.traffic_radius_m) &&
         r.number(*traffic, "/traffic", "seed", 0, 4e9, tseed);
  }
  if (ok && traffic && d.van_fraction + d.truck_fraction > 1.0)
    ok = r.fail("/traffic/truck_fraction", "expected van_fraction + truck_fraction <= 1", Errc::bad_value);
  if (ok && spawn) {
    ok = r.string(*spawn, "/spawn", "road", d.spawn_road, false) &&
         r.number(*spawn, "/spawn", "s_m", 0, 1e7, d.spawn_s_m) &&
         r.number(*spawn, "/spawn", "lane", -20, 20, lane) &&
         r.number(*spawn, "/spawn", "speed_kmh", 0, 400, d.spawn_speed_kmh);
  }
  if (ok) {
    if (const auto it = j.find("props"); it != j.end()) {
      if (!it->is_array()) {
        ok = r.fail("/props", "expected an array of prop rows");
      } else {
        for (std::size_t i = 0; ok && i < it->size(); ++i) {
          const std::string p = "/props/" + std::to_string(i);
          const json& e = (*it)[i];
          if (!e.is_object()) {
            ok = r.fail(p, "expected an object");
            break;
          }
          SceneDesc::PropRow row;
          ok = r.string(e, p, "kind", row.kind, true) && r.number(e, p, "spacing_m", 2, 1e4, row.spacing_m) &&
               r.number(e, p, "setback_m", 0, 1e3, row.setback_m);
          if (ok && row.kind != "building" && row.kind != "tree" && row.kind != "noise_barrier") {
            ok = r.fail(p + "/kind",
                        "expected \"building\", \"tree\" or \"noise_barrier\", got \"" + row.kind + "\"");
          }
          if (ok) d.props.push_back(row);
        }
      }
    }
  }
  if (ok) {
    const json* laps = nullptr;
    double lap_lane = -1, gates = 0;
    ok = r.object(j, "", "laps", laps);
    if (ok && laps) {
      d.laps.enabled = true;
      ok = r.string(*laps, "/laps", "road", d.laps.road, true) &&
           r.number(*laps, "/laps", "lane", -20, 20, lap_lane) &&
           r.number(*laps, "/laps", "start_s_m", 0, 1e7, d.laps.start_s_m) &&
           r.number(*laps, "/laps", "finish_s_m", 0, 1e7, d.laps.finish_s_m) &&
           r.number(*laps, "/laps", "checkpoints", 0, 100, gates);
      if (ok && (lap_lane == 0 || lap_lane != std::floor(lap_lane)))
        ok = r.fail("/laps/lane", "expected a non-zero whole lane id, got " + std::to_string(lap_lane),
                    Errc::bad_value);
      if (ok && gates != std::floor(gates))
        ok = r.fail("/laps/checkpoints", "expected a whole number, got " + std::to_string(gates),
                    Errc::bad_value);
      // The finish lies ahead of the start in the lane's direction of travel (lanes < 0 drive with s).
      if (ok &&
          (lap_lane < 0 ? d.laps.finish_s_m <= d.laps.start_s_m : d.laps.finish_s_m >= d.laps.start_s_m))
        ok = r.fail("/laps/finish_s_m", std::string("expected the finish ") +
                                            (lap_lane < 0 ? "beyond" : "before") + " start_s_m in lane " +
                                            std::to_string(static_cast<int>(lap_lane)) +
                                            "'s direction of travel");
      d.laps.lane = static_cast<int>(lap_lane);
      d.laps.checkpoints = static_cast<int>(gates);
    }
  }
  if (ok) {
    if (const auto it = j.find("systems"); it != j.end()) {
      if (!it->is_array()) {
        ok = r.fail("/systems", "expected an array of system names");
      } else {
        for (std::size_t i = 0; ok && i < it->size(); ++i) {
          if (!(*it)[i].is_string()) {
            ok = r.fail("/systems/" + std::to_string(i), "expected a string");
          } else {
            d.systems.push_back((*it)[i].get<std::string>());
          }
        }
      }
    }
  }
  if (!ok) return r.status();
  if (lane == 0 || lane != std::floor(lane))
    return {Errc::bad_value,
            path + ": /spawn/lane: expected a non-zero whole lane id, got " + std::to_string(lane)};
  d.terrain_seed = static_cast<std::uint32_t>(seed);
  d.traffic_seed = static_cast<std::uint32_t>(tseed);
  d.spawn_lane = static_cast<int>(lane);
  // A relative road path is relative to the assets folder (the scene file's parent's parent).
  if (!std::filesystem::path(d.road).is_absolute()) {
    d.road = (std::filesystem::path(path).parent_path().parent_path() / d.road).string();
  }
  if (!d.sumo.empty() && !std::filesystem::path(d.sumo).is_absolute()) {
    d.sumo = (std::filesystem::path(path).parent_path().parent_path() / d.sumo).string();
  }
  out = std::move(d);
  return Status::ok();
}

Status resolve_scene(const std::string& scene_or_file, SceneDesc& out) {
  namespace fs = std::filesystem;
  const fs::path p(scene_or_file);
  if (p.extension() == ".xodr") {
    out = SceneDesc{};
    out.name = p.stem().string();
    out.road = scene_or_file;
    out.spawn_lane = -1;
    out.spawn_speed_kmh = 50.0;
    return Status::ok();
  }
  if (p.extension() == ".json") return load_scene_desc(scene_or_file, out);
  const fs::path shipped = fs::path(assets_dir()) / "scenes" / (scene_or_file + ".json");
  if (!fs::exists(shipped)) {
    return {Errc::bad_file, "no scene named '" + scene_or_file + "' (looked for " + shipped.string() +
                                "); expected highway, hills, town, a .json scene file or a .xodr road file"};
  }
  return load_scene_desc(shipped.string(), out);
}

}  // namespace cw::game
