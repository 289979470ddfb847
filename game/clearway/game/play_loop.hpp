// The interactive loop of `clearway play`: input devices (keyboard, gamepad, wheels with force feedback)
// drive the player's car; the HUD shows driving, timing and culling figures and its toggles act on the
// scene (algorithm, threshold level, look-ahead, frame budget, LOD, camera, traffic density, vsync,
// fullscreen); pause, the reset key, and the pause menu's restart with another scene or vehicle. The
// settings persist in the user's config folder (hud/settings.hpp); a drive can be recorded for replay.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clearway/hud/settings.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::gfx {
class GlContext;
}

namespace cw::game {

struct PlayOptions {
  long frames = -1;        // < 0: until the window closes
  std::string screenshot;  // written after the last frame when frames >= 0 (the window as shown, HUD too)
  bool hud = true;
  DriveSetup setup;  // the first drive: scene, vehicle, seed, density
  visibility::Algorithm algorithm = visibility::Algorithm::chcpp;
  render::Shading shading = render::Shading::per_vertex;
  // Record the drive to this file (input/recording.hpp); empty: no recording. A restart ends it.
  std::string record;
  // The settings file to keep the game's settings in (read by the caller, written at exit and on
  // restart); empty: settings are not saved.
  std::string settings_path;
  hud::Settings settings;  // as loaded, with the command line's choices applied
  // Called every frame before the controls act, as a user at the HUD would: tests script menu clicks and
  // sliders through it and look at the scene.
  std::function<void(long frame, hud::HudControls& controls, RoadScene& scene)> on_frame;
};

// Resolves setup.scene, builds it with `algorithm` and prints what was built and how long it took.
// `scene_density`, when given, receives the scene file's traffic density.
Result<std::unique_ptr<RoadScene>> build_scene(gfx::GlContext& gl, const DriveSetup& setup,
                                               visibility::Algorithm algorithm,
                                               double* scene_density = nullptr);

// Runs until the window closes (or `frames` frames). Returns the process exit status.
int run_play(gfx::GlContext& gl, const PlayOptions& options);

// The shipped scenes and vehicles (assets/scenes/*.json, assets/vehicles/*.json), by name, sorted.
std::vector<std::string> shipped_scenes();
std::vector<std::string> shipped_vehicles();

}  // namespace cw::game
