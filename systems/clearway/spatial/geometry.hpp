// Geometry of the spatial hierarchy: boxes, planes, frusta, rays and spheres, and the exact predicates
// that every query and every brute-force reference share.
//
// Units are metres. The box is the engine's one box type, cw::math::Aabb (engine/clearway/math/aabb.hpp), and
// points are glm::vec3: float, as the renderer and physics hand them over. At 1e6 m a float has a
// spacing of 0.0625 m, so a box computed from a double pose must be rounded outward (outward_box) or it
// may lose up to 0.03 m of the car. Once a box is in float, every predicate below evaluates its
// arithmetic in double: the products and sums of float inputs are then exact or within 1e-16 relative,
// so at ±1e6 m the answers are the true answers for the float boxes, not artefacts of rounding. Each
// predicate is also monotone in the box (a box that contains another never gets a "less inside" answer,
// because rounding is monotone), which is what makes hierarchical pruning agree exactly with the
// brute-force loop: a parent is never rejected when one of its children would be accepted.
//
// The box helpers merge, contains, overlaps (box-box) and half_area come from engine/clearway/math/aabb.hpp and
// compare floats directly, which is exact.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>

#include "clearway/math/aabb.hpp"
#include "clearway/platform/status.hpp"

namespace cw::spatial {

// Coordinates beyond this are refused: surface areas (up to 3·(2·1e9)² ≈ 1.2e19 m²) stay far inside
// float's range, so the SAH arithmetic never overflows to inf.
inline constexpr float kMaxCoordinate = 1e9f;  // m

using Vec3 = glm::vec3;  // m
using Aabb = cw::math::Aabb;
using cw::math::contains;
using cw::math::half_area;
using cw::math::merge;
using cw::math::overlaps;

// The smallest float box that contains the double box [lo, hi] (m): each bound is rounded to the nearest
// float and then stepped one ulp outward when rounding went inward.
Aabb outward_box(const double lo[3], const double hi[3]);

// Checks that a box can enter a tree: finite, within ±kMaxCoordinate, min ≤ max. `what` names the
// object in the message, e.g. "create_proxy(user 42)"; the field is named too ("min.y is NaN").
Status check_box(const Aabb& box, const char* what, std::uint32_t user);
// The same test without the message: true when check_box() would pass. Inline, for the per-frame move;
// NaN fails every comparison, so it is caught too.
inline bool box_is_sound(const Aabb& b) {
  const float m = kMaxCoordinate;
  return b.min.x <= b.max.x && b.min.y <= b.max.y && b.min.z <= b.max.z && b.min.x >= -m && b.min.y >= -m &&
         b.min.z >= -m && b.max.x <= m && b.max.y <= m && b.max.z <= m;
}

// Squared distance (m²) from p to the closest point of b; 0 inside. Evaluated in double.
inline double distance2(const Aabb& b, const Vec3& p) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double v = p[i], lo = b.min[i], hi = b.max[i];
    const double gap = v < lo ? lo - v : (v > hi ? v - hi : 0.0);
    d2 += gap * gap;
  }
  return d2;
}

struct Sphere {
  Vec3 centre{};     // m
  float radius = 0;  // m
};

// Closed: a sphere that touches the box overlaps it.
inline bool overlaps(const Aabb& b, const Sphere& s) {
  const double r = s.radius;
  return distance2(b, s.centre) <= r * r;
}

// A plane n·x + d = 0; the inside half-space is n·x + d ≥ 0. n need not be unit length.
struct Plane {
  Vec3 n{};
  float d = 0;
};

inline double signed_distance(const Plane& p, double x, double y, double z) {
  return double(p.n.x) * x + double(p.n.y) * y + double(p.n.z) * z + double(p.d);
}

// The largest and smallest n·x + d over the box (at the p- and n-vertex).
inline double max_distance(const Plane& p, const Aabb& b) {
  return signed_distance(p, p.n.x >= 0 ? b.max.x : b.min.x, p.n.y >= 0 ? b.max.y : b.min.y,
                         p.n.z >= 0 ? b.max.z : b.min.z);
}
inline double min_distance(const Plane& p, const Aabb& b) {
  return signed_distance(p, p.n.x >= 0 ? b.min.x : b.max.x, p.n.y >= 0 ? b.min.y : b.max.y,
                         p.n.z >= 0 ? b.min.z : b.max.z);
}

// Six planes, normals pointing inward: left, right, bottom, top, near, far.
struct Frustum {
  Plane planes[6];

  // Gribb & Hartmann (2001): the planes of a column-major view-projection matrix (OpenGL / GLM layout,
  // clip space -w ≤ x, y, z ≤ w).
  static Frustum from_matrix(const float m[16]);
  // A perspective frustum from an eye point, a view direction and an up vector (need not be unit), the
  // vertical field of view (rad), aspect = width / height, and near and far distances (m).
  static Frustum perspective(const Vec3& eye, const Vec3& forward, const Vec3& up, float fov_y, float aspect,
                             float near_m, float far_m);
};

// The conservative frustum test: a box is reported unless it lies entirely outside one plane. A box that
// straddles two planes outside the frustum's corner is reported too, as with every plane-based culler.
inline bool intersects(const Frustum& f, const Aabb& b) {
  for (const Plane& p : f.planes)
    if (max_distance(p, b) < 0) return false;
  return true;
}

// A ray origin + t·dir for t in [0, t_max]; t is in units of |dir| (m when dir is unit length).
struct Ray {
  Vec3 origin{};
  Vec3 dir{};
  float t_max = INFINITY;
};

// The slab test (Kay & Kajiya 1986) in double, set up once per ray. An axis with dir = 0 is not divided
// by: the ray is inside that slab for all t when the origin lies in it, and never otherwise, so there
// is no 0·inf = NaN.
class RaySlab {
 public:
  explicit RaySlab(const Ray& ray) {
    for (int i = 0; i < 3; ++i) {
      o_[i] = ray.origin[i];
      parallel_[i] = ray.dir[i] == 0.0f;
      inv_[i] = parallel_[i] ? 0.0 : 1.0 / double(ray.dir[i]);
    }
    t_max_ = ray.t_max;
  }
  // True when the ray hits b within [0, t_max]; `t_enter` is the entry distance, 0 when the origin is
  // inside.
  bool hit(const Aabb& b, double& t_enter) const {
    double t0 = 0.0, t1 = t_max_;
    for (int i = 0; i < 3; ++i) {
      const double lo = b.min[i], hi = b.max[i];
      if (parallel_[i]) {
        if (o_[i] < lo || o_[i] > hi) return false;
        continue;
      }
      double a = (lo - o_[i]) * inv_[i], c = (hi - o_[i]) * inv_[i];
      if (a > c) {
        const double s = a;
        a = c;
        c = s;
      }
      t0 = a > t0 ? a : t0;
      t1 = c < t1 ? c : t1;
      if (t0 > t1) return false;
    }
    t_enter = t0;
    return true;
  }

 private:
  double o_[3];
  double inv_[3];
  bool parallel_[3];
  double t_max_;
};

// Query results.
struct RayHit {
  std::uint32_t user = 0xFFFFFFFFu;
  double t = INFINITY;  // entry distance along the ray (units of |dir|)
  bool hit() const { return user != 0xFFFFFFFFu; }
  friend bool operator==(const RayHit&, const RayHit&) = default;
};
// Order of hits and of nearest objects: by distance, then by user id, so ties are deterministic.
inline bool closer(const RayHit& a, const RayHit& b) {
  return a.t < b.t || (a.t == b.t && a.user < b.user);
}

struct Nearest {
  std::uint32_t user = 0;
  double distance2 = 0;  // m², from the query point to the object's box (0 inside)
  friend bool operator==(const Nearest&, const Nearest&) = default;
};
inline bool closer(const Nearest& a, const Nearest& b) {
  return a.distance2 < b.distance2 || (a.distance2 == b.distance2 && a.user < b.user);
}

}  // namespace cw::spatial
