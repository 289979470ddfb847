// Writers of the shipped scenes' road networks as OpenDRIVE 1.6 text (the project writes its own .xodr
// files; tools/xodr_gen.cpp is the command line). Every reference line is built geometry by geometry from
// the end point of the previous one as evaluated by road/geometry.hpp, so joins are exact; elevation is a
// C¹ piecewise cubic (Hermite segments) and superelevation follows curvature linearly over the spirals.
#pragma once

#include <cstdint>
#include <string>

namespace cw::road {

// Scene 1 of the thesis: an open straight highway, split into `segments` linked roads.
struct HighwayOptions {
  double length = 10000.0;      // m (≥ 10 km for the shipped scene)
  int lanes_per_direction = 3;  // 2–5
  double lane_width = 3.5;      // m
  double shoulder_width = 2.5;  // m, one per direction, outermost
  double median_width = 1.0;    // m, a median lane each side of the centre line
  int segments = 5;
};
std::string make_highway_xodr(const HighwayOptions& options = {});

// Scene 2: a hilly, winding two-lane road with crest curves, hairpins (tight arcs between spirals) and
// switchbacks, at least `min_length` m long.
struct HillsOptions {
  double min_length = 8000.0;  // m
  std::uint32_t seed = 7;
  double lane_width = 3.25;
  double shoulder_width = 1.0;
};
std::string make_hills_xodr(const HillsOptions& options = {});

// A street grid of nx × ny intersections `block` m apart, each a junction with straight, left and right
// connecting roads; two lanes plus sidewalks per street.
struct TownOptions {
  int nx = 4, ny = 4;
  double block = 120.0;         // m between intersection centres
  double junction_half = 12.0;  // m from an intersection centre to the street ends
  double lane_width = 3.25;
  double sidewalk_width = 2.0;
};
std::string make_town_xodr(const TownOptions& options = {});

}  // namespace cw::road
