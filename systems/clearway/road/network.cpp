// The names of network.hpp's enumerations as OpenDRIVE spells them (the schema's e_laneType and
// e_roadMarkType).
#include "clearway/road/network.hpp"

namespace cw::road {

const char* to_string(LaneType type) {
  switch (type) {
    case LaneType::none:
      return "none";
    case LaneType::driving:
      return "driving";
    case LaneType::shoulder:
      return "shoulder";
    case LaneType::border:
      return "border";
    case LaneType::stop:
      return "stop";
    case LaneType::restricted:
      return "restricted";
    case LaneType::parking:
      return "parking";
    case LaneType::median:
      return "median";
    case LaneType::sidewalk:
      return "sidewalk";
    case LaneType::biking:
      return "biking";
    case LaneType::curb:
      return "curb";
    case LaneType::entry:
      return "entry";
    case LaneType::exit:
      return "exit";
    case LaneType::on_ramp:
      return "onRamp";
    case LaneType::off_ramp:
      return "offRamp";
    case LaneType::connecting_ramp:
      return "connectingRamp";
    case LaneType::bidirectional:
      return "bidirectional";
    case LaneType::other:
      return "other";
  }
  return "other";
}

MarkType mark_type_from_string(const std::string& name) {
  if (name == "solid" || name == "solid solid" || name == "solid broken" || name == "broken solid")
    return MarkType::solid;
  if (name == "broken" || name == "broken broken" || name == "botts dots") return MarkType::broken;
  return MarkType::none;  // none, grass, curb, custom, edge, or unknown
}

LaneType lane_type_from_string(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(LaneType::other); ++i) {
    const auto t = static_cast<LaneType>(i);
    if (name == to_string(t)) return t;
  }
  return LaneType::other;
}

}  // namespace cw::road
