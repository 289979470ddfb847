// The camera rig: a CameraRig component on a camera entity makes it follow a car, from the driver's
// seat, the front bumper, behind (chase), or not at all (free), and shows the car's model for the view
// (from the driver's seat only the cockpit is drawn). The camera_rig system places every rig's camera
// once per frame, after the simulation has moved the cars.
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
};

// Places each rig's camera (its scene::Transform) and sets its car's model for the view.
void update_camera_rigs(ecs::World& world, const render::Renderer& renderer);

// Registers camera_rig in the late_update phase.
ecs::Status add_camera_rig_system(ecs::World& world, const render::Renderer& renderer);

}  // namespace cw::game
