// Where the user's files live, and positions in text files for error messages.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cw {

// $XDG_CONFIG_HOME/clearway/<file> when XDG_CONFIG_HOME is an absolute path (XDG Base Directory spec),
// else $HOME/.config/clearway/<file>; empty when neither is set.
std::string user_config_file(std::string_view file);

// "LINE:COLUMN", 1-based, of the byte at `offset` in `text` (clamped to its end): what an editor shows.
std::string text_position(std::string_view text, std::size_t offset);

}  // namespace cw
