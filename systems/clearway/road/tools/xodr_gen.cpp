// clearway-xodrgen: writes the road networks of the shipped scenes (road/generator.hpp) as .xodr files,
// and checks each by loading it back.
//
//   clearway-xodrgen OUT_DIR [--lanes N]    writes OUT_DIR/highway.xodr, hills.xodr, town.xodr
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "clearway/road/generator.hpp"
#include "clearway/road/xodr.hpp"

namespace {

bool write_checked(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    std::fprintf(stderr, "%s: cannot write the file\n", path.c_str());
    return false;
  }
  cw::road::RoadNetwork net;
  if (cw::Status st = cw::road::load_xodr(path, net); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return false;
  }
  double length = 0;
  for (const cw::road::Road& r : net.roads) length += r.length;
  std::printf("wrote %s: %zu roads, %zu junctions, %.1f m of road\n", path.c_str(), net.roads.size(),
              net.junctions.size(), length);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::printf(
        "usage: clearway-xodrgen OUT_DIR [--lanes N]\n  writes highway.xodr (N = 2-5 lanes per direction, "
        "default 3), hills.xodr and town.xodr\n");
    return argc < 2 ? 2 : 0;
  }
  const std::string dir = argv[1];
  cw::road::HighwayOptions highway;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--lanes") == 0 && i + 1 < argc) {
      highway.lanes_per_direction = std::atoi(argv[++i]);
      if (highway.lanes_per_direction < 2 || highway.lanes_per_direction > 5) {
        std::fprintf(stderr, "--lanes: expected 2 to 5\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  const bool ok = write_checked(dir + "/highway.xodr", cw::road::make_highway_xodr(highway)) &&
                  write_checked(dir + "/hills.xodr", cw::road::make_hills_xodr()) &&
                  write_checked(dir + "/town.xodr", cw::road::make_town_xodr());
  return ok ? 0 : 1;
}
