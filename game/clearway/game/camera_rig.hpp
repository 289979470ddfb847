// The camera rig: a CameraRig component on a camera entity makes it follow a car, from the driver's
// seat, the front bumper, behind (chase), or not at all (free), and shows the car's model for the view
// (from the driver's seat only the cockpit is drawn). The camera_view system picks that model before the
// frame's steps; the camera_rig system places every rig's camera after the spatial update.
#pragma once

#include <cstdint>
#include <string_view>

#include <glm/vec3.hpp>

#include "clearway/ecs/entity.hpp"
#include "clearway/ecs/error.hpp"

namespace cw::ecs {
class World;
}
namespace cw::render {
class Renderer;
}

namespace cw::game {

// Which camera draws the frame. The driver's view is the default (and the one the culling benchmark and
// the thesis use); chase and bumper follow the player's car; free is a fly-through camera the game steers.
// culling is the top-down culling view: the culler works from the driver's eye as always, and the frame
// shows from above what it let through (culling_overlay.hpp).
enum class CameraMode : std::uint8_t { driver, chase, bumper, free, culling };
inline constexpr int kCameraModes = 5;
const char* to_string(CameraMode m);
// The mode named by to_string(); false for any other name.
bool parse_camera_mode(std::string_view name, CameraMode& out);

// The driver's eye above the car's origin, m.
inline constexpr double kDriverEyeM = 1.2;

struct CameraRig {
  ecs::Entity car;  // the car followed (its scene::Transform and render::Renderable)
  CameraMode mode = CameraMode::driver;
  std::uint32_t model_full = 0;     // the car's model seen from outside
  std::uint32_t model_cockpit = 0;  // and from the driver's seat
  glm::dvec3 free_position{0.0};    // the free camera's pose: world position, yaw and pitch in rad
  double free_yaw = 0.0, free_pitch = 0.0;
  bool boxes = false;  // the HUD's wireframe boxes: the hierarchy's traversal front over the driver's view
};

// The car's model for the rig's view: the cockpit from the driver's seat (and in the culling view), else
// the whole car.
std::uint32_t rig_model(const CameraRig& rig);
// Sets each rig's car's render::Renderable model for its view, and its spatial::LocalBounds to that
// model's box (the camera_view system, once per frame before the steps, so the car's world box is
// computed for the model it is drawn with).
void select_rig_models(ecs::World& world, const render::Renderer& renderer);
// Places each rig's camera (its scene::Transform) for its mode (the camera_rig system, once per frame
// after the spatial update).
void place_camera_rigs(ecs::World& world, const render::Renderer& renderer);
// Both, as a scene does once when it is built.
void update_camera_rigs(ecs::World& world, const render::Renderer& renderer);

}  // namespace cw::game
