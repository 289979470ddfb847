// Where the user's files live, and positions in text files for error messages.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "clearway/platform/status.hpp"

namespace cw {

// $XDG_CONFIG_HOME/clearway/<file> when XDG_CONFIG_HOME is an absolute path (XDG Base Directory spec),
// else $HOME/.config/clearway/<file>; empty when neither is set.
std::string user_config_file(std::string_view file);

// Reads a whole file into `text`: missing (or `path` empty), unreadable, or read.
enum class FileRead { missing, unreadable, ok };
FileRead read_text_file(const std::string& path, std::string& text);

// Replaces `path` with `contents`, creating its folder: written to a temporary in the same folder (named
// with the pid, so two running games do not collide) and renamed over the old file, so a reader never
// sees half a file. A failure (bad_file) names the file.
Status write_file_atomically(const std::string& path, std::string_view contents);

// "LINE:COLUMN", 1-based, of the byte at `offset` in `text` (clamped to its end): what an editor shows.
std::string text_position(std::string_view text, std::size_t offset);

}  // namespace cw
