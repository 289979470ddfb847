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
  chcpp,          // CHC++ (Mattausch, Bittner, Wimmer 2008)
  adaptive,       // the thesis: CHC++ (or CHC) + look-ahead distance + cascaded thresholds (Mokhtar 2013)
  oracle,         // the exact visible set from an object-id render of the frame
};

inline constexpr std::array<Algorithm, 7> kAlgorithms = {
    Algorithm::none,  Algorithm::vfc,      Algorithm::stop_and_wait, Algorithm::chc,
    Algorithm::chcpp, Algorithm::adaptive, Algorithm::oracle};

// The algorithms that draw exactly what `none` draws at threshold 0 (DESIGN.md §4).
inline bool is_conservative(Algorithm a) {
  return a == Algorithm::vfc || a == Algorithm::stop_and_wait || a == Algorithm::chc || a == Algorithm::chcpp;
}
// The algorithms that issue occlusion queries.
inline bool uses_queries(Algorithm a) {
  return a == Algorithm::stop_and_wait || a == Algorithm::chc || a == Algorithm::chcpp ||
         a == Algorithm::adaptive;
}

const char* to_string(Algorithm a);
// "none, vfc, stop-and-wait, chc, chc++, adaptive or oracle": for error messages and --help.
const char* algorithm_names();
// Parses "none", "vfc", "stop-and-wait", "chc", "chc++", "adaptive" or "oracle". False for anything else.
bool parse_algorithm(std::string_view text, Algorithm& out);

}  // namespace cw::visibility
