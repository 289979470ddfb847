#include "clearway/gfx/image_io.hpp"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

namespace cw::gfx {

bool write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba,
               std::string& error) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) {
    error = path + ": image of " + std::to_string(rgba.size()) + " bytes does not match " +
            std::to_string(width) + "x" + std::to_string(height) + " RGBA";
    return false;
  }
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4)) {
    error = path + ": cannot write PNG (does the folder exist and is it writable?)";
    return false;
  }
  return true;
}

bool read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgba,
              std::string& error) {
  int channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!data) {
    error =
        path + ": cannot read image: " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown error");
    return false;
  }
  rgba.assign(data, data + static_cast<std::size_t>(width) * height * 4);
  stbi_image_free(data);
  return true;
}

}  // namespace cw::gfx
