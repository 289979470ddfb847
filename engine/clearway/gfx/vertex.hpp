// Vertex and instance layouts shared by meshes, the renderer and the shaders (attribute locations are the
// `location` numbers in the GLSL sources under systems/clearway/render/).
#pragma once

#include <cstdint>

namespace cw::gfx {

// 32 bytes: position (m, object space), normal (unit), texture coordinate.
struct Vertex {
  float position[3];  // location 0
  float normal[3];    // location 1
  float uv[2];        // location 2
};
static_assert(sizeof(Vertex) == 32);

// 96 bytes per drawn instance: the object-to-camera-relative transform (column-major), a colour that
// multiplies the material's base colour, and the object id written by the id pass.
struct Instance {
  float model[16];   // locations 3–6, one column each
  float colour[4];   // location 7
  std::uint32_t id;  // location 8 (integer attribute)
  std::uint32_t pad[3];
};
static_assert(sizeof(Instance) == 96);

}  // namespace cw::gfx
