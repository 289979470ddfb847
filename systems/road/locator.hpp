// Projection of world points onto the road network: world (x, y[, z]) → (road, s, t).
//
// Built once per network: every road's reference line is sampled into chords at most `sample_step` m long,
// and each chord, grown by the road's lateral extent at its ends plus `margin`, is entered into a uniform
// grid of square cells. A query reads one cell, takes the nearest chord of each road found there as the
// starting s, and refines it by Newton's method on f(s) = (p − r(s))·T(s) = 0, whose derivative is
// −1 + κ·(p − r)·N (T, N the unit tangent and normal, κ the curvature). t follows from the horizontal
// offset along N divided by cos φ (superelevation, query.hpp). Among candidate roads the one whose lanes
// contain the point wins, then the nearest in z (when given), then the smallest |t|; candidates are
// refined nearest first and the search stops at the first road that contains the point within 0.5 m in z.
#pragma once

#include <cstdint>
#include <vector>

#include "road/lane_graph.hpp"
#include "road/network.hpp"

namespace cw::road {

struct RoadCoord {
  int road = -1;        // index into RoadNetwork::roads
  double s = 0, t = 0;  // m
  // How far (m, horizontally) the point lies outside the road's lanes: 0 inside, else the lateral excess
  // beyond the outermost lane edge plus any overshoot past the road's ends.
  double outside = 0;
  double dz = 0;  // z of the query minus the road surface there (0 for 2-D queries)
};

class RoadLocator {
 public:
  // Keeps a reference to `net`, which must outlive the locator and stay unchanged.
  explicit RoadLocator(const RoadNetwork& net, double sample_step = 2.0, double margin = 2.0);

  // The road point nearest to (x, y) among roads whose lanes plus `margin` reach it. False if none.
  bool project(double x, double y, RoadCoord& out) const;
  // The same with z: among overlapping roads (bridges, junctions at different heights) the nearest in z.
  bool project(double x, double y, double z, RoadCoord& out) const;

  double cell_size() const { return cell_; }
  std::size_t chord_count() const { return chords_.size(); }

 private:
  struct Chord {
    double x0, y0, x1, y1;
    double s0, s1;
    double reach;  // the road's lateral extent over the chord plus the margin (m)
    int road;
  };
  bool query(double x, double y, const double* z, RoadCoord& out) const;
  void refine(int road, double s_start, double x, double y, const double* z, RoadCoord& c) const;

  const RoadNetwork* net_;
  double margin_;
  double cell_ = 32.0;
  double min_x_ = 0, min_y_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<Chord> chords_;
  std::vector<std::uint32_t> cell_start_;  // CSR: chords of cell i are cell_chords_[cell_start_[i] .. [i+1])
  std::vector<std::uint32_t> cell_chords_;
};

// The lane under a point of the engine frame (y up): the lane of the road the locator projects it onto
// (3-D, so the nearer deck wins at a crossing), if the point lies within `max_outside` m of that road's
// lanes. False off every road, or on the centre line.
bool locate_lane(const RoadLocator& locator, const RoadNetwork& net, const glm::dvec3& engine_point,
                 double max_outside, LanePosition& out);

}  // namespace cw::road
