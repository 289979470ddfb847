// libFuzzer target: a glTF file through the loader (JSON .gltf; the first byte picks .glb instead, so the
// binary container is fuzzed too). External buffers resolve beside the temporary file and are absent.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "clearway/assets/gltf.hpp"
#include "file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool glb = data[0] == 'g';  // "glTF" starts a .glb
  const std::string path = cw::fuzz::input_file(data, size, glb ? ".glb" : ".gltf");
  cw::assets::GltfOptions options;
  options.load_images = false;
  cw::assets::Model model;
  // A refusal is a result like any other here; only a crash, a hang or a sanitizer report fails.
  (void)cw::assets::load_gltf(path, options, model);
  return 0;
}
