// Road surface meshes: per lane section, a triangle strip per lane, plus optional guardrail beams.
//
// Cross-sections are placed adaptively along s: at every section, geometry and elevation-record boundary,
// and in between at most `max_step` apart and close enough that the chord error of the lane edges (from
// the reference-line curvature seen at the outermost edge, κ/(1 − κt)) and of the elevation (z'') stays
// below `max_chord_error`. Every lane of a section uses the same cross-sections, so neighbouring strips
// share their edges exactly and the surface has no cracks. Points follow elevation and superelevation
// (query.hpp).
//
// Junctions: connecting roads overlap each other, and overlapping coplanar strips would leave depth ties
// to decide pixels (DESIGN.md §4). So each junction gets one floor instead, the convex hull of its
// connecting roads' lane edges, fanned from its centroid (at the mean height of the hull points).
//
// Texture coordinates: u runs across each lane from 0 at its inner edge (towards the centre lane) to 1 at
// its outer edge; v = s / texture_period (12 m by default), so a lane-marking texture with a 12 m period
// repeats along the road. Lane markings belong in that texture, never in coplanar decals (DESIGN.md §4).
#pragma once

#include <vector>

#include "road/network.hpp"
#include "road/tiles.hpp"

namespace cw::road {

struct SurfaceOptions {
  double max_step = 10.0;         // m between cross-sections
  double max_chord_error = 0.02;  // m
  double texture_period = 12.0;   // m of s per unit of v
  bool guardrails = true;         // along the outer edges of roads outside junctions
  bool junction_floors = true;    // one floor per junction instead of the connecting roads' lanes
  double guardrail_offset = 0.4;  // m beyond the outermost lane edge
  double guardrail_bottom = 0.5, guardrail_top = 0.8;  // m above the edge
  double guardrail_thickness = 0.1;                    // m
};

// Which mesh a lane of this type belongs to; false for lanes that are not drawn (type none).
bool lane_tile_kind(LaneType type, TileKind& kind);

// The cross-section positions s for [s0, s1] of `road` (both ends included).
std::vector<double> surface_samples(const Road& road, double s0, double s1, const SurfaceOptions& options);

struct RoadSurface {
  WorldMesh road, shoulder, junction, guardrail;  // engine frame
};

RoadSurface build_road_surface(const RoadNetwork& net, const SurfaceOptions& options = {});

}  // namespace cw::road
