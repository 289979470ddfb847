// libFuzzer target: a vehicle definition through its loader and, when it loads, the physics model built
// from it (the range and stability checks of physics/car.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "clearway/content/vehicle_def.hpp"
#include "file_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = cw::fuzz::input_file(data, size, ".json");
  cw::content::VehicleDef def;
  if (!cw::content::load_vehicle_def(path, def)) return 0;
  // A refusal is a result like any other here; only a crash, a hang or a sanitizer report fails.
  if (def.has_physics) (void)cw::content::vehicle_model(def);
  return 0;
}
