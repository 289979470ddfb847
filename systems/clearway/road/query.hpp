// Point queries on one road, all in double precision, in the inertial frame (x east, y north, z up).
//
// A road point (s, t) lies on the cross-section through the reference point at s: the section is tilted
// by the superelevation φ(s) about the reference line (§8.4.1: positive φ lowers the right side), so
//   position = ref(s) + t·cos φ·n(s) + (0, 0, z(s) + t·sin φ),   n = (−sin hdg, cos hdg, 0).
// Lane boundaries are measured along the tilted section from the lane-offset curve (§9.3).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/vec3.hpp>
#include <vector>

#include "clearway/road/network.hpp"

namespace cw::road {

struct Pose {
  glm::dvec3 position{0.0};  // inertial (m)
  double heading = 0;        // rad, of the reference line at s
  double pitch = 0;          // rad, atan of the elevation slope dz/ds (positive climbs)
  double roll = 0;           // rad, the superelevation
  double curvature = 0;      // 1/m, of the reference line
};

// Index of the geometry covering s (clamped to the road).
std::size_t geometry_at(const Road& road, double s);

// The reference line at s, with heading and curvature. Inline, with pose_at(), since the traffic writes
// one pose per car and step.
inline RefPoint reference_at(const Road& road, double s) {
  if (road.geometry.empty()) return {};
  const Geometry& g = road.geometry.size() == 1 ? road.geometry.front() : road.geometry[geometry_at(road, s)];
  return g.eval(s - g.s);
}

// The pose of the road point (s, t); s is clamped to [0, length].
inline Pose pose_at(const Road& road, double s, double t) {
  s = std::clamp(s, 0.0, road.length);
  const RefPoint r = reference_at(road, s);
  const double phi = road.superelevation.eval(s);
  const double z = road.elevation.eval(s);
  // On a level and uncambered road (most of them) cos, sin and atan of ±0 are 1, ±0 and ±0 exactly, so
  // they are not called: the same bits, without three calls per point.
  const double lateral = phi == 0.0 ? t : t * std::cos(phi);
  const double sin_phi = phi == 0.0 ? phi : std::sin(phi);
  const double slope = road.elevation.slope(s);
  Pose p;
  p.position = {r.x - std::sin(r.hdg) * lateral, r.y + std::cos(r.hdg) * lateral, z + t * sin_phi};
  p.heading = r.hdg;
  p.pitch = slope == 0.0 ? slope : std::atan(slope);
  p.roll = phi;
  p.curvature = r.curvature;
  return p;
}
inline double elevation_at(const Road& road, double s) {
  return road.elevation.eval(s);
}

// Index of the lane section covering s (the last one whose s0 ≤ s).
std::size_t section_at(const Road& road, double s);
// Width of `lane` at road coordinate s (m, never negative).
double lane_width(const Lane& lane, double s);
// t of the inner and outer edges of lane `id` at s (inner is nearer the centre lane). False if absent.
bool lane_edges(const Road& road, std::size_t section, int id, double s, double& t_inner, double& t_outer);
// True when lane_edges(road, section, id, s, …) gives the same bits at every finite s: no lane offset or
// a constant non-zero one, and constant widths for the lanes from the centre out to `id`. A caller may
// then evaluate the edges once.
bool lane_edges_constant(const Road& road, std::size_t section, int id);
// t range [t_min, t_max] covered by all lanes of the road at s.
void road_extent(const Road& road, double s, double& t_min, double& t_max);

struct LaneHit {
  std::size_t section = 0;
  int lane = 0;  // the lane id; 0 when t lies outside every lane
  double t_inner = 0, t_outer = 0;
};
// The lane containing (s, t): the edges are half-open towards the outside.
LaneHit lane_at(const Road& road, double s, double t);

// The centre curve of a lane (midway between its edges) as a polyline of inertial points, sampled at most
// `step` m apart along s over the lane's section and including both section ends.
std::vector<glm::dvec3> lane_centre(const Road& road, std::size_t section, int id, double step = 1.0);

}  // namespace cw::road
