// The interactive loop of `clearway play`: input devices (keyboard, gamepad, wheels with force feedback)
// drive the player's car; the HUD shows driving, timing and culling figures and its toggles act on the
// scene (algorithm, threshold level, look-ahead, frame budget, LOD, camera); pause and the reset key.
#pragma once

#include <string>

#include "input/recording.hpp"

namespace cw::gfx {
class GlContext;
}

namespace cw::game {

class RoadScene;

struct PlayOptions {
  long frames = -1;        // < 0: until the window closes
  std::string screenshot;  // written after the last frame when frames >= 0
  bool hud = true;
  // Record the drive to this file (input/recording.hpp) with this header; empty: no recording.
  std::string record;
  input::RecordingHeader record_header;
};

// Runs until the window closes (or `frames` frames). Returns the process exit status.
int run_play(gfx::GlContext& gl, RoadScene& scene, const PlayOptions& options);

}  // namespace cw::game
