#include "clearway/gfx/image_io.hpp"

#include <cstring>
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

namespace cw::gfx {

Status write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<std::size_t>(width) * height * 4) {
    return Status(Errc::bad_value, path + ": image of " + std::to_string(rgba.size()) +
                                       " bytes does not match " + std::to_string(width) + "x" +
                                       std::to_string(height) + " RGBA");
  }
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4))
    return Status(Errc::bad_file, path + ": cannot write PNG (does the folder exist and is it writable?)");
  return Status::ok();
}

Status read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgba) {
  int channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!data) {
    const char* reason = stbi_failure_reason();
    // stb_image's reason for a file it could not open (the terse and the user-facing spelling); any other
    // reason is about the file's content.
    const bool unopened = reason && (std::strcmp(reason, "can't fopen") == 0 ||
                                     std::strcmp(reason, "Unable to open file") == 0);
    return Status(unopened ? Errc::bad_file : Errc::bad_format,
                  path + ": cannot read image: " + (reason ? reason : "unknown error"));
  }
  rgba.assign(data, data + static_cast<std::size_t>(width) * height * 4);
  stbi_image_free(data);
  return Status::ok();
}

}  // namespace cw::gfx
