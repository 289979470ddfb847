// Axis-aligned boxes (m) for mesh bounds, node bounds and occlusion-query proxies.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <limits>

namespace cw::math {

struct Aabb {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{-std::numeric_limits<float>::max()};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  glm::vec3 centre() const { return 0.5f * (min + max); }
  glm::vec3 extent() const { return max - min; }
  void grow(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void grow(const Aabb& b) {
    if (b.empty()) return;
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  bool contains(const glm::vec3& p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z && p.z <= max.z;
  }
  bool finite() const {
    return std::isfinite(min.x) && std::isfinite(min.y) && std::isfinite(min.z) && std::isfinite(max.x) &&
           std::isfinite(max.y) && std::isfinite(max.z);
  }
};

// Exact comparison of the stored floats; invariant checks compare a stored box with a recomputed one.
inline bool operator==(const Aabb& a, const Aabb& b) {
  return a.min.x == b.min.x && a.min.y == b.min.y && a.min.z == b.min.z && a.max.x == b.max.x &&
         a.max.y == b.max.y && a.max.z == b.max.z;
}

// The union of two boxes, component by component. The default (empty) box is its identity, since its
// min is +FLT_MAX and its max −FLT_MAX. Written with plain comparisons so it compiles to min/max
// instructions in the spatial hierarchy's refit loop.
inline Aabb merge(const Aabb& a, const Aabb& b) {
  Aabb u;
  u.min.x = b.min.x < a.min.x ? b.min.x : a.min.x;
  u.min.y = b.min.y < a.min.y ? b.min.y : a.min.y;
  u.min.z = b.min.z < a.min.z ? b.min.z : a.min.z;
  u.max.x = a.max.x < b.max.x ? b.max.x : a.max.x;
  u.max.y = a.max.y < b.max.y ? b.max.y : a.max.y;
  u.max.z = a.max.z < b.max.z ? b.max.z : a.max.z;
  return u;
}

// True when `outer` contains `inner` (closed boxes, so equal boxes contain each other).
inline bool contains(const Aabb& outer, const Aabb& inner) {
  return outer.min.x <= inner.min.x && outer.min.y <= inner.min.y && outer.min.z <= inner.min.z &&
         inner.max.x <= outer.max.x && inner.max.y <= outer.max.y && inner.max.z <= outer.max.z;
}

// Closed boxes: touching faces overlap.
inline bool overlaps(const Aabb& a, const Aabb& b) {
  return a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y &&
         a.min.z <= b.max.z && b.min.z <= a.max.z;
}

// Half the surface area, xy + yz + zx (m²): the weight of the surface area heuristic (MacDonald & Booth
// 1990), where the factor 2 cancels in every ratio. Meaningless for an empty box.
inline float half_area(const Aabb& b) {
  const float dx = b.max.x - b.min.x, dy = b.max.y - b.min.y, dz = b.max.z - b.min.z;
  return dx * dy + dy * dz + dz * dx;
}

// The box of `b` transformed by `m` (Arvo, "Transforming axis-aligned bounding boxes", Graphics Gems 1990).
inline Aabb transform(const Aabb& b, const glm::mat4& m) {
  if (b.empty()) return b;
  Aabb out;
  const glm::vec3 t(m[3]);
  out.min = out.max = t;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      const float a = m[col][row] * b.min[col];
      const float c = m[col][row] * b.max[col];
      out.min[row] += std::min(a, c);
      out.max[row] += std::max(a, c);
    }
  }
  return out;
}

// True when an occlusion query of `box` cannot be trusted because the camera is inside it or so close
// that the near plane cuts it: the rasterised box would be clipped and return 0 samples. The box is grown
// by the near distance (as MinSG does) and such a node is treated as visible (DESIGN.md §4).
inline bool camera_inside(const Aabb& box, const glm::vec3& eye, float near_m) {
  Aabb grown = box;
  grown.min -= glm::vec3(near_m);
  grown.max += glm::vec3(near_m);
  return grown.contains(eye);
}

}  // namespace cw::math
