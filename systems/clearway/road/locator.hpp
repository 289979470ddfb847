// Projection of world points onto the road network: world (x, y[, z]) → (road, s, t).
//
// Built once per network: every road's reference line is sampled into chords at most `sample_step` m long,
// and each chord, grown by the road's lateral extent at its ends plus `margin`, is entered into a uniform
// grid of square cells (at least 8 m, about a third of a grown chord's side; the answer does not depend on
// the cell size). A query reads one cell, takes the nearest chord of each road found there as the starting s,
// and refines it by Newton's method on f(s) = (p − r(s))·T(s) = 0, whose derivative is −1 + κ·(p − r)·N (T, N
// the unit tangent and normal, κ the curvature). t follows from the horizontal offset along N divided by cos
// φ (superelevation, query.hpp). Among candidate roads the one whose lanes contain the point wins, then the
// nearest in z (when given), then the smallest |t|; candidates are refined nearest first and the search stops
// at the first road that contains the point within 0.5 m in z.
#pragma once

#include <cstdint>
#include <vector>

#include "clearway/road/lane_graph.hpp"
#include "clearway/road/network.hpp"

namespace cw::road {

struct RoadCoord {
  int road = -1;        // index into RoadNetwork::roads
  double s = 0, t = 0;  // m
  // How far (m, horizontally) the point lies outside the road's lanes: 0 inside, else the lateral excess
  // beyond the outermost lane edge plus any overshoot past the road's ends.
  double outside = 0;
  double dz = 0;  // z of the query minus the road surface there (0 for 2-D queries)
};

// The road surface at a projected point, from the projection's own evaluation of the road there: the
// position is pose_at(road, s, t).position bit for bit, and the cosines and sines are those of its heading
// and superelevation (what pose_at's callers would compute from its Pose).
struct RoadFrame {
  glm::dvec3 position{0.0};  // inertial (m)
  double cos_heading = 1, sin_heading = 0;
  double cos_roll = 1, sin_roll = 0;
};

class RoadLocator {
 public:
  // Keeps a reference to `net`, which must outlive the locator and stay unchanged.
  explicit RoadLocator(const RoadNetwork& net, double sample_step = 2.0, double margin = 2.0);

  // The road point nearest to (x, y) among roads whose lanes plus `margin` reach it. False if none.
  bool project(double x, double y, RoadCoord& out) const;
  // The same with z: among overlapping roads (bridges, junctions at different heights) the nearest in z.
  bool project(double x, double y, double z, RoadCoord& out) const;
  // The same, with the surface frame at the answer (cheaper than pose_at afterwards: nothing is evaluated
  // twice).
  bool project(double x, double y, double z, RoadCoord& out, RoadFrame& frame) const;
  // The same, and in `clear` how far (m, horizontally) the point may move and still have only the found
  // road within reach: every other road's chords stay out of reach and one of its own stays in. For a point
  // that near, reproject() from this answer is what project() would answer (to Newton's tolerance, 1e-10 m
  // in s: only its starting s differs). 0 when several roads were within reach.
  bool project(double x, double y, double z, RoadCoord& out, RoadFrame& frame, double& clear) const;
  // Newton on road `near.road` from `near.s` for (x, y, z), accepted on the same terms as project().
  bool reproject(const RoadCoord& near, double x, double y, double z, RoadCoord& out, RoadFrame& frame) const;

  // reference_at(road, s): each geometry's constants (a spiral's start Fresnel integrals, a line's
  // direction) come from Geometry::prepare().
  RefPoint reference(int road, double s) const;

  double cell_size() const { return cell_; }
  std::size_t chord_count() const { return chords_.size(); }

 private:
  struct Chord {
    double bx0, by0, bx1, by1;  // the chord's box grown by `reach` (and a µm): outside it, it is out of reach
    double x0, y0, ex, ey;      // start, and end − start
    double len2;                // ex² + ey²
    double s0, ds;              // s at the start, s1 − s0
    double reach, reach2;  // the road's lateral extent over the chord plus the margin (m), and its square
    int road;
  };
  bool query(double x, double y, const double* z, RoadCoord& out, RoadFrame* frame, double* clear) const;
  void refine(int road, double s_start, double x, double y, const double* z, RoadCoord& c,
              RoadFrame* frame) const;

  const RoadNetwork* net_;
  double margin_;
  double cell_ = 8.0;  // grown at construction (locator.cpp)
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
