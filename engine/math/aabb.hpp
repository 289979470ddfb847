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
