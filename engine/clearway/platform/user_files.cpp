#include "clearway/platform/user_files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

FileRead read_text_file(const std::string& path, std::string& text) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return FileRead::missing;
  std::ifstream in(path, std::ios::binary);
  if (!in) return FileRead::unreadable;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return FileRead::ok;
}

Status write_file_atomically(const std::string& path, std::string_view contents) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  if (ec) return {Errc::bad_file, path + ": cannot create folder: " + ec.message()};
  const std::string tmp = path + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return {Errc::bad_file, tmp + ": cannot be written"};
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return {Errc::bad_file, path + ": cannot be replaced: " + ec.message()};
  }
  return Status::ok();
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
