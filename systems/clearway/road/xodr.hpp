// Loading ASAM OpenDRIVE 1.6 files (.xodr) with pugixml, checked before use.
//
// Read: the planView (line, arc, spiral, poly3, paramPoly3 with both pRange values), elevationProfile,
// lateralProfile superelevation, laneOffset, laneSections with left/center/right lanes, cubic lane widths,
// lane types and lane links, road links (predecessor/successor with contactPoint), and junctions with
// connections and laneLinks. Ignored (not needed for driving or drawing roads): objects, signals, road
// marks, speed records, userData, lane heights and materials, geoReference.
//
// Errors end the load with a message naming the file, the line and the element:
//   "curve.xodr:12: <geometry> in road '0': negative length -5"
// for malformed XML, unknown geometry types, bad or missing numbers, negative lengths, a discontinuous
// reference line (consecutive geometries whose end and start differ by more than 1e-3 m in position or
// 1e-3 rad in heading), missing lanes (no laneSection, no center lane), and links to missing roads. On
// failure `out` is left empty.
#pragma once

#include <string>
#include <string_view>

#include "clearway/platform/status.hpp"
#include "clearway/road/network.hpp"

namespace cw::road {

// Largest gap tolerated between consecutive geometries of one road (m, and rad for heading).
inline constexpr double kContinuityTolerance = 1e-3;

// Fails with bad_file when the file cannot be read, bad_format when its content does not load.
Status load_xodr(const std::string& path, RoadNetwork& out);
// Parses `text` as if it were the file `name` (used in messages). Fails with bad_format.
Status parse_xodr(std::string_view text, const std::string& name, RoadNetwork& out);

}  // namespace cw::road
