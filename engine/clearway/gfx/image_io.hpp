// PNG input and output of RGBA8 frames (stb_image_write, from Debian's libstb).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cw::gfx {

// Writes `rgba` (width*height*4 bytes, top row first) to `path`. On failure returns false and sets
// `error` to a message naming the file.
bool write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba,
               std::string& error);

// Reads a PNG (any channel count) as RGBA8, top row first. False with `error` naming the file.
bool read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgba,
              std::string& error);

}  // namespace cw::gfx
