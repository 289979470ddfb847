// libFuzzer target: a scene file (assets/scenes/*.json) through its loader and validation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "file_fuzz.hpp"
#include "clearway/game/road_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cw::fuzz::input_file(data, size, ".json");
  cw::game::SceneDesc desc;
  // A refusal is a result like any other here; only a crash, a hang or a sanitizer report fails.
  (void)cw::game::load_scene_desc(path, desc);
  return 0;
}
