// PNG output of RGBA8 frames (stb_image_write, from Debian's libstb).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cw::gfx {

// Writes `rgba` (width*height*4 bytes, top row first) to `path`. On failure returns false and sets
// `error` to a message naming the file.
bool write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba,
               std::string& error);

}  // namespace cw::gfx
