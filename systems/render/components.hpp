// Components of the render system.
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>

#include "gfx/handle.hpp"

namespace cw::render {

// Something the renderer can draw: a mesh, a material from Renderer::add_material(), and a tint that
// multiplies the material's base colour (per instance, so tinted copies still batch).
struct Renderable {
  gfx::MeshId mesh;
  std::uint32_t material = 0;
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
