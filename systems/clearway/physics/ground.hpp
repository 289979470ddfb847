// What the suspension rays hit. Engine frame (y up), double precision.
//
// A Ground answers one ray cast: the first surface point along `dir` (unit) from `origin` within `max_dist`,
// with its unit normal and friction coefficient (multiplies the tyre's own μ; 0 is a frictionless surface).
// It is one small interface because the implementations differ in kind: an analytic plane for tests, the
// road network and terrain for scenes.
#pragma once

#include <glm/vec3.hpp>
#include <memory>

#include "clearway/road/locator.hpp"

namespace cw::road {
struct Heightfield;
}  // namespace cw::road

namespace cw::physics {

struct GroundHit {
  glm::dvec3 point{0.0};
  glm::dvec3 normal{0, 1, 0};
  double distance = 0;  // m along the ray
  double mu = 1.0;
};

class Ground {
 public:
  virtual ~Ground() = default;
  virtual bool raycast(const glm::dvec3& origin, const glm::dvec3& dir, double max_dist,
                       GroundHit& hit) const = 0;
};

// An infinite plane through `point` with unit `normal` (a flat road, or an incline) and friction `mu`.
class PlaneGround final : public Ground {
 public:
  PlaneGround(const glm::dvec3& point = glm::dvec3(0.0), const glm::dvec3& normal = {0, 1, 0},
              double mu = 1.0);
  // A plane through `point` rising along +z by `grade` (rise over run, 0.1 for a 10% slope).
  static PlaneGround incline(double grade, double mu = 1.0, const glm::dvec3& point = glm::dvec3(0.0));
  bool raycast(const glm::dvec3& origin, const glm::dvec3& dir, double max_dist,
               GroundHit& hit) const override;
  const glm::dvec3& normal() const { return normal_; }
  // Height (y) of the plane above (x, z).
  double height(double x, double z) const;

 private:
  glm::dvec3 point_, normal_;
  double mu_;
};

// The road network's surface where a lane (or its shoulder margin) lies under the ray, else the terrain
// heightfield (bilinear), else nothing. The hit is found by intersecting the ray with the surface's tangent
// plane at the ray's foot, refined up to twice until the foot moves less than 0.1 mm across (exact for
// planar patches, sub-millimetre on road curvature). The refinements re-project from the first query's road
// point while the foot stays where the locator says no other road can come within reach (the same answer to
// Newton's tolerance, without the broad phase); nothing is kept between calls.
// Keeps references: the network, locator and heightfield must outlive it.
class RoadGround final : public Ground {
 public:
  RoadGround(const road::RoadNetwork& net, const road::RoadLocator& locator, const road::Heightfield* terrain,
             double road_mu = 1.0, double terrain_mu = 0.7);
  bool raycast(const glm::dvec3& origin, const glm::dvec3& dir, double max_dist,
               GroundHit& hit) const override;

 private:
  // Where the first of a ray's queries landed on a road, for the next ones.
  struct Near {
    double x = 0, y = 0;  // the query's inertial point
    // How far it may move with the same candidate road (RoadLocator::project): positive only when that
    // query found a road, so 0 also means "no road to re-project from".
    double clear = 0;
    road::RoadCoord at;
  };
  // Surface point, normal and μ under engine (x, z) near height y; false off every surface.
  bool surface(double x, double y, double z, glm::dvec3& point, glm::dvec3& normal, double& mu,
               Near& near) const;
  const road::RoadNetwork* net_;
  const road::RoadLocator* locator_;
  const road::Heightfield* terrain_;
  double road_mu_, terrain_mu_;
};

}  // namespace cw::physics
