// libFuzzer target: an OpenDRIVE document through the parser, and a network that loads through the
// locator's build and a projection (the work whose bounds the parser's limits guarantee).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_target.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cw::road::RoadNetwork net;
  if (!cw::road::parse_xodr(text, "fuzz.xodr", net)) return 0;
  const cw::road::RoadLocator locator(net);
  for (const cw::road::Road& r : net.roads) {
    const cw::road::RefPoint p = cw::road::reference_at(r, 0.5 * r.length);
    cw::road::RoadCoord c;
    (void)locator.project(p.x, p.y, c);  // the answer may be anything; it must not crash or hang
  }
  return 0;
}
