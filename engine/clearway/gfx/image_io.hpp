// PNG input and output of RGBA8 frames (stb_image_write, from Debian's libstb).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clearway/platform/status.hpp"

namespace cw::gfx {

// Writes `rgba` (width*height*4 bytes, top row first) to `path`. Failures name the file: Errc::bad_value
// when the size does not match the bytes, Errc::bad_file when it cannot be written.
Status write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba);

// Reads a PNG (any channel count) as RGBA8, top row first. Failures name the file: Errc::bad_file when it
// cannot be opened, Errc::bad_format when it is not an image stb_image reads.
Status read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgba);

}  // namespace cw::gfx
