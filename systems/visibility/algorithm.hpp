// The visibility algorithms, selectable at run time (DESIGN.md §4).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace cw::visibility {

enum class Algorithm : std::uint8_t {
  none,           // draw everything
  vfc,            // hierarchical view-frustum culling with plane masking (Assarsson & Möller 2000)
  stop_and_wait,  // front-to-back, query each node and wait for it (Hillesland et al. 2002)
  chc,            // coherent hierarchical culling (Bittner, Wimmer, Piringer, Purgathofer 2004)
  oracle,         // the exact visible set from an object-id render of the frame
};

inline constexpr std::array<Algorithm, 5> kAlgorithms = {
    Algorithm::none, Algorithm::vfc, Algorithm::stop_and_wait, Algorithm::chc, Algorithm::oracle};

const char* to_string(Algorithm a);
// Parses "none", "vfc", "stop-and-wait", "chc" or "oracle". False for anything else.
bool parse_algorithm(std::string_view text, Algorithm& out);

}  // namespace cw::visibility
