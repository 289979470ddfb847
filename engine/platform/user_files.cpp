#include "platform/user_files.hpp"

#include <algorithm>
#include <cstdlib>

namespace cw {

std::string user_config_file(std::string_view file) {
  std::string path;
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg != nullptr && xdg[0] == '/') {
    path.append(xdg).append("/clearway/");
  } else if (const char* home = std::getenv("HOME"); home != nullptr && home[0] != '\0') {
    path.append(home).append("/.config/clearway/");
  } else {
    return {};
  }
  return path.append(file);
}

std::string text_position(std::string_view text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  const std::size_t end = std::min(offset, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line).append(":").append(std::to_string(col));
}

}  // namespace cw
