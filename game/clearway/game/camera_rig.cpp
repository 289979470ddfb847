#include "clearway/game/camera_rig.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "clearway/ecs/world.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"

namespace cw::game {

bool parse_camera_mode(std::string_view name, CameraMode& out) {
  for (int m = 0; m < kCameraModes; ++m) {
    if (name == to_string(static_cast<CameraMode>(m))) {
      out = static_cast<CameraMode>(m);
      return true;
    }
  }
  return false;
}

const char* to_string(CameraMode m) {
  switch (m) {
    case CameraMode::driver:
      return "driver";
    case CameraMode::chase:
      return "chase";
    case CameraMode::bumper:
      return "bumper";
    case CameraMode::free:
      return "free";
    case CameraMode::culling:
      return "culling";
  }
  return "?";
}

namespace {

void place(const CameraRig& rig, const scene::Transform& car, const render::Renderer& renderer,
           scene::Transform& c) {
  // A camera looks along its −z; the car's front is +z: turn by π about the car's up axis.
  const glm::quat view_rot = car.rotation * glm::angleAxis(std::numbers::pi_v<float>, glm::vec3(0, 1, 0));
  const glm::dvec3 up = glm::dvec3(car.rotation * glm::vec3(0, 1, 0));
  const glm::dvec3 fwd = glm::dvec3(car.rotation * glm::vec3(0, 0, 1));
  // The car's extent from its model (m from its origin): front and rear bumper, roof.
  double front_m = 2.3, rear_m = 2.3, roof_m = 1.45;
  if (const render::RenderModel* m = renderer.model(rig.model_full); m && !m->bounds.empty()) {
    front_m = m->bounds.max.z;
    rear_m = -m->bounds.min.z;
    roof_m = m->bounds.max.y;
  }
  switch (rig.mode) {
    case CameraMode::culling:  // the culler works from the driver's eye; the culling overlay shows it from above
    case CameraMode::driver: {
      c.position = car.position + up * kDriverEyeM;
      // Yaw and pitch of the body, without its roll: a driver's head stays level in a turn.
      const double yaw = std::atan2(-fwd.x, -fwd.z);
      const double pitch = std::asin(std::clamp(fwd.y, -1.0, 1.0));
      c.rotation = glm::angleAxis(static_cast<float>(yaw), glm::vec3(0, 1, 0)) *
                   glm::angleAxis(static_cast<float>(pitch) - 0.03f, glm::vec3(1, 0, 0));
      break;
    }
    case CameraMode::bumper:
      c.position = car.position + up * 0.6 + fwd * (front_m + 0.15);  // just ahead of the front bumper
      c.rotation = view_rot;
      break;
    case CameraMode::chase: {
      // 4.7 m behind the rear bumper and 1.15 m above the roof (7 m and 2.6 m for the sedan), looking
      // slightly down at the car; the heading follows the car's yaw only, so the camera does not roll.
      const glm::dvec3 flat = glm::normalize(glm::dvec3(fwd.x, 0.0, fwd.z) + glm::dvec3(1e-9, 0, 0));
      c.position = car.position - flat * (rear_m + 4.7) + glm::dvec3(0, roof_m + 1.15, 0);
      const double yaw = std::atan2(-flat.x, -flat.z);
      c.rotation =
          glm::angleAxis(static_cast<float>(yaw), glm::vec3(0, 1, 0)) * glm::angleAxis(-0.2f, glm::vec3(1, 0, 0));
      break;
    }
    case CameraMode::free:
      c.position = rig.free_position;
      c.rotation = glm::angleAxis(static_cast<float>(rig.free_yaw), glm::vec3(0, 1, 0)) *
                   glm::angleAxis(static_cast<float>(rig.free_pitch), glm::vec3(1, 0, 0));
      break;
  }
}

}  // namespace

std::uint32_t rig_model(const CameraRig& rig) {
  // From the driver's seat (and in the culling view, which culls from there) only the cockpit is drawn.
  return rig.mode == CameraMode::driver || rig.mode == CameraMode::culling ? rig.model_cockpit : rig.model_full;
}

void select_rig_models(ecs::World& world, const render::Renderer& renderer) {
  world.view<CameraRig>().each([&](const CameraRig& rig) {
    render::Renderable* look = world.try_get<render::Renderable>(rig.car);
    if (!look) return;
    look->model = rig_model(rig);
    // The car's own box follows its model, so its world box is the drawn model's.
    const render::RenderModel* m = renderer.model(look->model);
    if (spatial::LocalBounds* local = world.try_get<spatial::LocalBounds>(rig.car); local && m)
      local->box = m->bounds;
  });
}

void place_camera_rigs(ecs::World& world, const render::Renderer& renderer) {
  world.view<CameraRig, scene::Transform>().each([&](const CameraRig& rig, scene::Transform& camera) {
    const scene::Transform* car = world.try_get<scene::Transform>(rig.car);
    if (!car) return;
    place(rig, *car, renderer, camera);
  });
}

void update_camera_rigs(ecs::World& world, const render::Renderer& renderer) {
  select_rig_models(world, renderer);
  place_camera_rigs(world, renderer);
}

}  // namespace cw::game
