#include "clearway/physics/ground.hpp"

#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/road/locator.hpp"
#include "clearway/road/network.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/terrain.hpp"

namespace cw::physics {

PlaneGround::PlaneGround(const glm::dvec3& point, const glm::dvec3& normal, double mu)
    : point_(point), normal_(glm::normalize(normal)), mu_(mu) {}

PlaneGround PlaneGround::incline(double grade, double mu, const glm::dvec3& point) {
  // Height y = grade · z: the normal is (0, 1, −grade) normalised.
  return PlaneGround(point, glm::dvec3(0.0, 1.0, -grade), mu);
}

double PlaneGround::height(double x, double z) const {
  // n·(p − p0) = 0 solved for y.
  return point_.y - (normal_.x * (x - point_.x) + normal_.z * (z - point_.z)) / normal_.y;
}

bool PlaneGround::raycast(const glm::dvec3& origin, const glm::dvec3& dir, double max_dist,
                          GroundHit& hit) const {
  const double denom = glm::dot(normal_, dir);
  if (denom > -1e-9) return false;  // parallel or from below
  const double t = glm::dot(normal_, point_ - origin) / denom;
  if (t < 0 || t > max_dist) return false;
  hit.distance = t;
  hit.point = origin + t * dir;
  hit.normal = normal_;
  hit.mu = mu_;
  return true;
}

RoadGround::RoadGround(const road::RoadNetwork& net, const road::RoadLocator& locator,
                       const road::Heightfield* terrain, double road_mu, double terrain_mu)
    : net_(&net), locator_(&locator), terrain_(terrain), road_mu_(road_mu), terrain_mu_(terrain_mu) {}

bool RoadGround::surface(double x, double y, double z, glm::dvec3& point, glm::dvec3& normal, double& mu,
                         Near& near) const {
  const glm::dvec3 in = road::from_engine({x, y, z});
  road::RoadCoord rc;
  road::RoadFrame f;
  bool on = false;
  const double mx = in.x - near.x, my = in.y - near.y;
  if (mx * mx + my * my < near.clear * near.clear) {
    on = locator_->reproject(near.at, in.x, in.y, in.z, rc, f);
  } else {
    double clear = 0;
    on = locator_->project(in.x, in.y, in.z, rc, f, clear);
    near.x = in.x;
    near.y = in.y;
    near.clear = clear;
    near.at = rc;
  }
  if (on && rc.outside < 0.5) {
    const road::Road& r = net_->roads[static_cast<std::size_t>(rc.road)];
    // pose_at(r, s, t) without evaluating the road again: the locator's frame is the same point and angles.
    const double pitch = std::atan(r.elevation.slope(rc.s));
    // Tangent along s (heading, pitch) and across (superelevation φ tilts the lateral axis).
    const double ch = f.cos_heading, sh = f.sin_heading;
    const glm::dvec3 ts(ch * std::cos(pitch), sh * std::cos(pitch), std::sin(pitch));
    const glm::dvec3 tt(-sh * f.cos_roll, ch * f.cos_roll, f.sin_roll);
    glm::dvec3 n = glm::normalize(glm::cross(ts, tt));
    if (n.z < 0) n = -n;
    point = road::to_engine(f.position);
    normal = road::to_engine(n);
    mu = road_mu_;
    return true;
  }
  if (!terrain_ || terrain_->nx < 2 || terrain_->ny < 2) return false;
  const road::Heightfield& h = *terrain_;
  const double fx = (in.x - h.x0) / h.spacing, fy = (in.y - h.y0) / h.spacing;
  if (!(fx >= 0 && fy >= 0 && fx <= h.nx - 1 && fy <= h.ny - 1)) return false;
  const int i = std::min(static_cast<int>(fx), h.nx - 2), j = std::min(static_cast<int>(fy), h.ny - 2);
  const double u = fx - i, v = fy - j;
  const double h00 = h.at(i, j), h10 = h.at(i + 1, j), h01 = h.at(i, j + 1), h11 = h.at(i + 1, j + 1);
  const double zz = (1 - v) * ((1 - u) * h00 + u * h10) + v * ((1 - u) * h01 + u * h11);
  const double dzdx = ((1 - v) * (h10 - h00) + v * (h11 - h01)) / h.spacing;
  const double dzdy = ((1 - u) * (h01 - h00) + u * (h11 - h10)) / h.spacing;
  point = road::to_engine({in.x, in.y, zz});
  normal = road::to_engine(glm::normalize(glm::dvec3(-dzdx, -dzdy, 1.0)));
  mu = terrain_mu_;
  return true;
}

bool RoadGround::raycast(const glm::dvec3& origin, const glm::dvec3& dir, double max_dist,
                         GroundHit& hit) const {
  glm::dvec3 foot = origin;
  glm::dvec3 p, n;
  double mu = 1;
  double t = 0;
  Near near;
  for (int iter = 0; iter < 3; ++iter) {
    if (!surface(foot.x, foot.y, foot.z, p, n, mu, near)) return false;
    const double denom = glm::dot(n, dir);
    if (denom > -1e-9) return false;
    t = glm::dot(n, p - origin) / denom;
    const glm::dvec3 next = origin + t * dir;
    // Converged when the foot stays within 0.1 mm across: the tangent plane there is then the surface's
    // to within curvature × (0.1 mm)², and another query would change nothing (a level ray stops here
    // after one query instead of three).
    const double dx = next.x - foot.x, dz = next.z - foot.z;
    foot = next;
    if (dx * dx + dz * dz < 1e-8) break;
  }
  if (t < 0 || t > max_dist) return false;
  hit.distance = t;
  hit.point = foot;
  hit.normal = n;
  hit.mu = mu;
  return true;
}

}  // namespace cw::physics
