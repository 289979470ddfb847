// clearway-assetgen: writes the default vehicles and props as .glb files. The build runs it, so the
// generated models live in build/assets/ and are never committed.
#include <cstdio>
#include <filesystem>
#include <string>

#include "clearway/content/vehicle_shapes.hpp"

int main(int argc, char** argv) {
  std::string out = "assets";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::puts(
          "usage: clearway-assetgen [--out DIR]\n\nWrites DIR/vehicles/{sedan,van,truck}.glb and "
          "DIR/props/{tree,noise_barrier,building}.glb (default DIR: assets).");
      return 0;
    }
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "clearway-assetgen: unknown option '%s'; try --help\n", a.c_str());
      return 2;
    }
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(out) / "vehicles", ec);
  fs::create_directories(fs::path(out) / "props", ec);
  struct Item {
    const char* path;
    cw::assets::Model model;
  };
  const Item items[] = {{"vehicles/sedan.glb", cw::content::make_vehicle(cw::content::sedan())},
                        {"vehicles/van.glb", cw::content::make_vehicle(cw::content::van())},
                        {"vehicles/truck.glb", cw::content::make_vehicle(cw::content::truck())},
                        {"props/tree.glb", cw::content::make_tree()},
                        {"props/noise_barrier.glb", cw::content::make_noise_barrier()},
                        {"props/building.glb", cw::content::make_building()}};
  for (const Item& it : items) {
    const std::string path = (fs::path(out) / it.path).string();
    if (const cw::Status st = cw::assets::write_glb(path, it.model); !st) {
      std::fprintf(stderr, "clearway-assetgen: %s\n", st.message().c_str());
      return 1;
    }
    std::printf("clearway-assetgen: %s (%u triangles)\n", path.c_str(), it.model.triangles());
  }
  return 0;
}
