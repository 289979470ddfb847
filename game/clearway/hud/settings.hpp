// The game's window and play settings, kept between runs as JSON.
//
// Where: $XDG_CONFIG_HOME/clearway/settings.json, else ~/.config/clearway/settings.json
// (default_settings_path()). A missing file gives the defaults. A malformed one gives the defaults too,
// plus an error naming the file, the JSON path and what was expected; loading never writes, so a bad file
// is left as it is until the user fixes it (or the game saves over it on purpose). Every key is optional;
// unknown keys are errors (a typo must not be lost silently). Saving writes a temporary file in the same
// folder and renames it over the old one, creating the folder first.
//
//   {
//     "version": 1,
//     "width": 1280, "height": 720,          // window size in pixels, 160..16384
//     "fullscreen": false, "vsync": true,
//     "scene": "highway", "vehicle": "sedan", // the last ones driven (names; the game checks they exist)
//     "algorithm": "chc++",                   // none, vfc, stop-and-wait, chc, chc++, adaptive or oracle
//     "camera": "chase",                      // driver, chase, bumper, free or culling
//     "show_hud": true,
//     "traffic_density": null                 // cars/km/lane 0..60 overriding the scene's, or null
//   }
#pragma once

#include <optional>
#include <string>

#include "clearway/hud/hud.hpp"
#include "clearway/platform/status.hpp"

namespace cw::hud {

struct Settings {
  int width = 1280;  // px
  int height = 720;  // px
  bool fullscreen = false;
  bool vsync = true;
  std::string scene = "highway";
  std::string vehicle = "sedan";
  std::string algorithm = "chc++";  // a kAlgorithmNames entry
  std::string camera = "chase";   // a kCameraNames entry
  bool show_hud = true;
  std::optional<float> traffic_density;  // cars/km/lane; nullopt: the scene's own

  bool operator==(const Settings&) const = default;
};

struct SettingsLoad {
  Settings settings;   // the file's settings, or the defaults when it is missing or malformed
  bool found = false;  // the file exists
  // ok, or why the defaults are used: "FILE: /json/path: expected ..., got ...; using default settings"
  Status status;
};

// $XDG_CONFIG_HOME/clearway/settings.json (when XDG_CONFIG_HOME is an absolute path), else
// $HOME/.config/clearway/settings.json; empty if neither is set.
std::string default_settings_path();

SettingsLoad load_settings(const std::string& path);
SettingsLoad parse_settings(const std::string& text, const std::string& file_name);

std::string settings_to_json(const Settings& settings);
// Writes the file (creating its folder) through a temporary and a rename; a failure names the file.
Status save_settings(const std::string& path, const Settings& settings);

// Settings <-> the HUD's controls: algorithm, camera, vsync, fullscreen, show_hud and the traffic
// density (when overridden). scene and vehicle are names here and indices there: the game maps them.
void apply_settings(const Settings& settings, HudControls& controls);
// Copies the controls back; the density is stored as an override only when it differs from
// `scene_density` (the scene's own) or was overridden already.
void store_settings(const HudControls& controls, float scene_density, Settings& settings);

}  // namespace cw::hud
