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
// Texture coordinates: v = s / texture_period (12 m by default), so a lane-marking texture with a 12 m
// period repeats along the road. Lane markings belong in that texture, never in coplanar decals
// (DESIGN.md §4). The texture is an atlas of kMarkColumns lane variants side by side, one per pair
// (inner mark, outer mark); u runs across each lane from its inner edge (towards the centre lane) to its
// outer edge inside its variant's column (mark_atlas_u). A lane draws its own <roadMark> on its outer
// edge; lanes ±1 also draw half of the centre lane's mark on their inner edge, so the two halves make one
// line on t = 0. Roads without any <roadMark> get the usual markings: broken between driving lanes of
// one direction, solid at the outer edge of the outermost driving lane and on the centre line.
#pragma once

#include <cstdint>
#include <vector>

#include "clearway/road/network.hpp"
#include "clearway/road/tiles.hpp"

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

// The marking texture's layout: column inner·3 + outer (MarkType values), each column's outer fraction
// kMarkMargin on both sides left plain, so that filtering does not bleed a neighbour column's line in.
inline constexpr int kMarkColumns = 9;
inline constexpr float kMarkMargin = 1.0f / 32.0f;
// Where u ∈ [0, 1] across a lane with these marks lies in the atlas.
float mark_atlas_u(MarkType inner, MarkType outer, float u);
// The marking atlas as RGBA8, kMarkColumns × column_width by height texels, v along s over one texture
// period: asphalt with a 12 cm line (of a 3.5 m lane) at the outer edge, solid or broken 4 m in 12 m, and
// half a line at the inner edge for the centre line. A column's margins repeat its edge texels.
std::vector<std::uint8_t> lane_marking_texture(int column_width, int height);
// The marks lane `lane` of section `sec` of `road` draws at s: on its inner and its outer edge.
void lane_marks_at(const Road& road, const LaneSection& sec, const Lane& lane, double s, MarkType& inner,
                   MarkType& outer);

// Which mesh a lane of this type belongs to; false for lanes that are not drawn (type none).
bool lane_tile_kind(LaneType type, TileKind& kind);

// The cross-section positions s for [s0, s1] of `road` (both ends included).
std::vector<double> surface_samples(const Road& road, double s0, double s1, const SurfaceOptions& options);

struct RoadSurface {
  WorldMesh road, shoulder, junction, guardrail;  // engine frame
};

RoadSurface build_road_surface(const RoadNetwork& net, const SurfaceOptions& options = {});

}  // namespace cw::road
