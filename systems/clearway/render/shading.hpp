// Where the renderer evaluates the sun's Lambert term (assets/shaders/scene.vert). A header of its own so
// that options structs can name it without the renderer's header.
#pragma once

#include <cstdint>
#include <string>

namespace cw::render {

// Fog is per fragment in both.
enum class Shading : std::uint8_t {
  per_vertex,  // Gouraud: exact on flat faces; the default, and about 20 % faster on llvmpipe
  per_pixel,   // the reference: lighting from the interpolated normal at every fragment
};
const char* to_string(Shading s);
// Parses "vertex" or "pixel"; false for anything else.
bool parse_shading(const std::string& text, Shading& out);

}  // namespace cw::render
