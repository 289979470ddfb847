// Barrier boxes along the road network's guardrails, so that cars stop at the rails the road surface
// draws (road/surface.hpp: along the outer edge of each side of every road outside junctions, offset
// `guardrail_offset` beyond the outermost lane edge).
//
// Each rail line is sampled along s at the surface's cross-section rule (road::surface_samples, with the
// step capped at `max_length`): at every lane-section and geometry boundary, and close enough that the
// chord error stays under the surface's `max_chord_error`. Between two samples lies one box (engine frame):
//   axes[0]  across the rail, pointing away from the road (outwards);
//   axes[1]  up, square to the rail's direction (which follows the road's grade);
//   axes[2]  along the chord between the samples' inner-face points.
// Its inner face is the rail's inner face; it reaches `thickness` outwards and from `below` under the lane
// edge's height up to the rail's top, and `overlap` past each sample along the rail so that joints have
// no gap. It is thicker and taller than the drawn beam (0.1 m, 0.5–0.8 m) on purpose: a car can neither
// pass under the beam nor cross the box within one sub-step (at 250 km/h and the collision sub-steps of
// step_cars, a car moves under 0.1 m per sub-step). Contacts push across the rail only (Barrier::
// across_only), so a car slides along a rail without catching on the joints.
#pragma once

#include <vector>

#include "clearway/physics/barriers.hpp"
#include "clearway/road/network.hpp"
#include "clearway/road/surface.hpp"

namespace cw::physics {

struct GuardrailBoxOptions {
  double max_length = 4.0;  // m along the rail per box
  double thickness = 0.6;   // m, from the rail's inner face outwards
  double below = 0.3;       // m under the lane edge's height (into the ground)
  double overlap = 0.05;    // m past each end sample along the rail
};

// The boxes of every guardrail that build_road_surface(net, surface) draws; none when
// surface.guardrails is false.
std::vector<Barrier> guardrail_barriers(const road::RoadNetwork& net,
                                        const road::SurfaceOptions& surface = {},
                                        const GuardrailBoxOptions& options = {});

}  // namespace cw::physics
