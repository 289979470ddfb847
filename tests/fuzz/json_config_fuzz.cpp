// libFuzzer target: the JSON configuration files a user edits by hand, settings.json and input.json,
// through their parsers (platform/json_text.hpp underneath: nesting, number range, invalid UTF-8).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "clearway/hud/settings.hpp"
#include "clearway/input/input_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)cw::hud::parse_settings(text, "settings.json");
  (void)cw::input::parse_input_config(text, "input.json");
  return 0;
}
