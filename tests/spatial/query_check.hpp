// Runs random queries against a tree and the brute-force reference, and reports the first disagreement.
// Works for any structure with the query API (DynamicTree, StaticBvh, SceneHierarchy).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "brute_force.hpp"

namespace cw::spatial::test {

enum class Query { frustum, aabb, sphere, ray_closest, ray_all, nearest_k };

// Returns an empty string when they agree, else a description of the first mismatch. `nonempty` counts
// the cases with a non-empty answer, so a test can check that it did not only compare empty sets.
template <class Tree>
std::string check_query(const Tree& tree, const std::vector<Object>& objs, SceneGen& gen, Query q, int cases,
                        int& nonempty) {
  std::vector<std::uint32_t> ids;
  std::vector<RayHit> hits;
  std::vector<Nearest> near;
  for (int i = 0; i < cases; ++i) {
    switch (q) {
      case Query::frustum: {
        const Frustum f = gen.frustum();
        tree.query_frustum(f, ids);
        const auto want = brute_frustum(objs, f);
        if (sorted(ids) != want) return "frustum case " + std::to_string(i) + ": sets differ";
        if (ids.size() != want.size()) return "frustum: duplicates";
        nonempty += want.empty() ? 0 : 1;
        break;
      }
      case Query::aabb: {
        const Aabb b = gen.query_box();
        tree.query_aabb(b, ids);
        const auto want = brute_aabb(objs, b);
        if (sorted(ids) != want) return "aabb case " + std::to_string(i) + ": sets differ";
        nonempty += want.empty() ? 0 : 1;
        break;
      }
      case Query::sphere: {
        const Sphere s = gen.sphere();
        tree.query_sphere(s, ids);
        const auto want = brute_sphere(objs, s);
        if (sorted(ids) != want) return "sphere case " + std::to_string(i) + ": sets differ";
        nonempty += want.empty() ? 0 : 1;
        break;
      }
      case Query::ray_closest: {
        const Ray r = gen.ray();
        const RayHit got = tree.raycast_closest(r);
        const RayHit want = brute_ray_closest(objs, r);
        if (!(got == want)) {
          return "ray_closest case " + std::to_string(i) + ": got user " + std::to_string(got.user) + " t " +
                 std::to_string(got.t) + ", want user " + std::to_string(want.user) + " t " +
                 std::to_string(want.t);
        }
        nonempty += want.hit() ? 1 : 0;
        break;
      }
      case Query::ray_all: {
        const Ray r = gen.ray();
        tree.raycast_all(r, hits);
        const auto want = brute_ray_all(objs, r);
        if (hits != want) return "ray_all case " + std::to_string(i) + ": hit lists differ";
        nonempty += want.empty() ? 0 : 1;
        break;
      }
      case Query::nearest_k: {
        const Vec3 p = gen.point();
        const auto k = static_cast<std::uint32_t>(gen.integer(0, 40));
        tree.nearest_k(p, k, near);
        const auto want = brute_nearest(objs, p, k);
        if (near != want)
          return "nearest_k case " + std::to_string(i) + " (k " + std::to_string(k) + ") differs";
        nonempty += want.empty() ? 0 : 1;
        break;
      }
    }
  }
  return {};
}

}  // namespace cw::spatial::test
