// A network address written as HOST:PORT, optionally behind a scheme ("sumo://HOST:PORT"): the one
// reading the command line and the SUMO link share, so both accept and refuse the same texts.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

namespace cw::platform {

// Splits `text` (after `scheme`, when it starts with it) at its last ':' into a non-empty host and a
// port from 1 to 65535. False when either is missing or the port is not such a number.
inline bool parse_host_port(std::string_view text, std::string_view scheme, std::string& host, int& port) {
  if (text.starts_with(scheme)) text.remove_prefix(scheme.size());
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 >= text.size()) return false;
  const std::string_view p = text.substr(colon + 1);
  int value = 0;
  const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
  if (ec != std::errc() || end != p.data() + p.size() || value < 1 || value > 65535) return false;
  host = std::string(text.substr(0, colon));
  port = value;
  return true;
}

}  // namespace cw::platform
