// Brute-force references for the spatial queries and random scene generators, shared by the spatial
// tests. The references loop over every object with the same predicates (spatial/geometry.hpp) on the
// same float boxes, so a tree must agree with them exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "clearway/spatial/geometry.hpp"

namespace cw::spatial::test {

struct Object {
  Aabb box;
  std::uint32_t user = 0;
};

inline std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

inline std::vector<std::uint32_t> brute_frustum(const std::vector<Object>& objs, const Frustum& f) {
  std::vector<std::uint32_t> out;
  for (const Object& o : objs)
    if (intersects(f, o.box)) out.push_back(o.user);
  return sorted(out);
}
inline std::vector<std::uint32_t> brute_aabb(const std::vector<Object>& objs, const Aabb& q) {
  std::vector<std::uint32_t> out;
  for (const Object& o : objs)
    if (overlaps(o.box, q)) out.push_back(o.user);
  return sorted(out);
}
inline std::vector<std::uint32_t> brute_sphere(const std::vector<Object>& objs, const Sphere& s) {
  std::vector<std::uint32_t> out;
  for (const Object& o : objs)
    if (overlaps(o.box, s)) out.push_back(o.user);
  return sorted(out);
}
inline std::vector<RayHit> brute_ray_all(const std::vector<Object>& objs, const Ray& r) {
  const RaySlab slab(r);
  std::vector<RayHit> out;
  for (const Object& o : objs) {
    double t = 0;
    if (slab.hit(o.box, t)) out.push_back({o.user, t});
  }
  std::sort(out.begin(), out.end(), [](const RayHit& a, const RayHit& b) { return closer(a, b); });
  return out;
}
inline RayHit brute_ray_closest(const std::vector<Object>& objs, const Ray& r) {
  const std::vector<RayHit> all = brute_ray_all(objs, r);
  return all.empty() ? RayHit{} : all.front();
}
inline std::vector<Nearest> brute_nearest(const std::vector<Object>& objs, const Vec3& p, std::uint32_t k) {
  std::vector<Nearest> all;
  for (const Object& o : objs) all.push_back({o.user, distance2(o.box, p)});
  std::sort(all.begin(), all.end(), [](const Nearest& a, const Nearest& b) { return closer(a, b); });
  if (all.size() > k) all.resize(k);
  return all;
}

// Random scenes around `origin` in a square of half-size `extent` (m): mostly car-sized boxes, some
// large (buildings, tiles), some of zero size, some sharing the same point.
class SceneGen {
 public:
  explicit SceneGen(std::uint32_t seed, float extent = 500.0f, Vec3 origin = {})
      : rng_(seed), extent_(extent), origin_(origin) {}

  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::mt19937& rng() { return rng_; }

  Vec3 point() {
    return {origin_.x + uniform(-extent_, extent_), origin_.y + uniform(-extent_, extent_),
            origin_.z + uniform(-0.1f * extent_, 0.1f * extent_)};
  }
  Aabb box_at(const Vec3& c) {
    const int kind = integer(0, 19);
    float hx, hy, hz;
    if (kind == 0) {
      hx = hy = hz = 0;  // zero size
    } else if (kind == 1) {
      hx = uniform(5, 60), hy = uniform(5, 60), hz = uniform(2, 30);  // large
    } else {
      hx = uniform(0.5f, 2.5f), hy = uniform(0.5f, 2.5f), hz = uniform(0.5f, 1.0f);  // car
    }
    return {{c.x - hx, c.y - hy, c.z - hz}, {c.x + hx, c.y + hy, c.z + hz}};
  }
  Aabb box() {
    if (integer(0, 49) == 0) return box_at(origin_);  // several objects at exactly one point
    return box_at(point());
  }
  Vec3 direction() {
    Vec3 d{0, 0, 0};
    while (d.x == 0 && d.y == 0 && d.z == 0) d = {uniform(-1, 1), uniform(-1, 1), uniform(-0.3f, 0.3f)};
    return d;
  }
  Frustum frustum() {
    const Vec3 eye = point();
    return Frustum::perspective(eye, direction(), Vec3{0, 0, 1}, uniform(0.3f, 1.8f), uniform(1.0f, 2.0f),
                                uniform(0.1f, 5.0f), uniform(20.0f, 2.0f * extent_));
  }
  Aabb query_box() {
    const Vec3 c = point();
    const float h = uniform(0, 0.2f * extent_);
    return {{c.x - h, c.y - h, c.z - h}, {c.x + h, c.y + h, c.z + h}};
  }
  Sphere sphere() { return {point(), uniform(0, 0.2f * extent_)}; }
  Ray ray() {
    Ray r{point(), direction(), integer(0, 1) ? INFINITY : uniform(1, extent_)};
    // Axis-parallel rays exercise the zero-direction slabs.
    if (integer(0, 4) == 0) r.dir = Vec3{integer(0, 1) ? 1.0f : -1.0f, 0, 0};
    return r;
  }

 private:
  std::mt19937 rng_;
  float extent_;
  Vec3 origin_;
};

}  // namespace cw::spatial::test
