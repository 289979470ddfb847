// Components of the render system.
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>

#include "clearway/gfx/handle.hpp"

namespace cw::render {

// Something the renderer can draw: a model registered with Renderer::add_model() or add_mesh() (all of
// its parts and LOD levels), and a tint that multiplies every part's base colour (per instance, so tinted
// copies still batch).
struct Renderable {
  std::uint32_t model = 0;
  glm::vec4 tint{1.0f};
};

// A perspective camera; its pose is the entity's scene::Transform (looking down −z of its rotation).
struct Camera {
  float fov_y_deg = 60.0f;  // vertical field of view
  float near_m = 0.1f;
  float far_m = 3000.0f;
};

// Marks the camera the renderer draws from. With several, the first in the pool wins.
struct ActiveCamera {};

}  // namespace cw::render
