#include "clearway/platform/status.hpp"

namespace cw {

const char* to_string(Errc code) {
  switch (code) {
    case Errc::ok:
      return "ok";
    case Errc::stale_entity:
      return "stale entity";
    case Errc::missing_component:
      return "missing component";
    case Errc::duplicate_component:
      return "duplicate component";
    case Errc::entity_limit:
      return "entity limit reached";
    case Errc::duplicate_system:
      return "duplicate system";
    case Errc::unknown_system:
      return "unknown system";
    case Errc::bad_phase:
      return "bad phase";
    case Errc::group_conflict:
      return "group conflict";
    case Errc::missing_resource:
      return "missing resource";
    case Errc::non_finite_box:
      return "non-finite box";
    case Errc::out_of_range:
      return "box out of range";
    case Errc::inverted_box:
      return "inverted box";
    case Errc::stale_proxy:
      return "stale proxy";
    case Errc::invalid_tree:
      return "invalid tree";
    case Errc::bad_value:
      return "bad value";
    case Errc::bad_file:
      return "bad file";
    case Errc::bad_format:
      return "bad format";
    case Errc::unavailable:
      return "unavailable";
  }
  return "unknown error";
}

}  // namespace cw
