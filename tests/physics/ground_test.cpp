// RoadGround against the plain form of its algorithm: every refinement a full projection (RoadLocator::
// project) and the surface from pose_at. RoadGround re-projects from its first query and takes the surface
// frame from the locator; both only save work, so the hits must agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "clearway/physics/ground.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"

using namespace cw;
using namespace cw::physics;

namespace {

road::RoadNetwork load(const char* name) {
  road::RoadNetwork net;
  const Status st = road::load_xodr(std::string(CW_ASSETS_DIR) + "/roads/" + name, net);
  EXPECT_TRUE(st) << st.message();
  return net;
}

// The reference: RoadGround's documented algorithm written plainly (no terrain).
bool plain_raycast(const road::RoadNetwork& net, const road::RoadLocator& loc, const glm::dvec3& origin,
                   const glm::dvec3& dir, double max_dist, GroundHit& hit) {
  glm::dvec3 foot = origin, p, n;
  double t = 0;
  for (int iter = 0; iter < 3; ++iter) {
    const glm::dvec3 in = road::from_engine(foot);
    road::RoadCoord rc;
    if (!loc.project(in.x, in.y, in.z, rc) || rc.outside >= 0.5) return false;
    const road::Pose q = road::pose_at(net.roads[static_cast<std::size_t>(rc.road)], rc.s, rc.t);
    const double ch = std::cos(q.heading), sh = std::sin(q.heading);
    const glm::dvec3 ts(ch * std::cos(q.pitch), sh * std::cos(q.pitch), std::sin(q.pitch));
    const glm::dvec3 tt(-sh * std::cos(q.roll), ch * std::cos(q.roll), std::sin(q.roll));
    glm::dvec3 nn = glm::normalize(glm::cross(ts, tt));
    if (nn.z < 0) nn = -nn;
    p = road::to_engine(q.position);
    n = road::to_engine(nn);
    const double denom = glm::dot(n, dir);
    if (denom > -1e-9) return false;
    t = glm::dot(n, p - origin) / denom;
    const glm::dvec3 next = origin + t * dir;
    const double dx = next.x - foot.x, dz = next.z - foot.z;
    foot = next;
    if (dx * dx + dz * dz < 1e-8) break;
  }
  if (t < 0 || t > max_dist) return false;
  hit.distance = t;
  hit.point = foot;
  hit.normal = n;
  return true;
}

struct Ray {
  glm::dvec3 origin, dir;
};

// Wheel-like rays: from 0.2–0.6 m above a random road point (t up to 4 m past the lanes), tilted up to 12°
// from straight down, as a pitched and rolled car casts them.
std::vector<Ray> wheel_rays(const road::RoadNetwork& net, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Ray> rays;
  while (static_cast<int>(rays.size()) < count) {
    const road::Road& r = net.roads[rng() % net.roads.size()];
    const double s = unit(rng) * r.length;
    double t_min = 0, t_max = 0;
    road::road_extent(r, s, t_min, t_max);
    const double t = t_min - 4 + (t_max - t_min + 8) * unit(rng);
    const glm::dvec3 p = road::to_engine(road::pose_at(r, s, t).position);
    const double tilt = 0.21 * unit(rng), az = 6.283185307179586 * unit(rng);
    const glm::dvec3 dir(std::sin(tilt) * std::cos(az), -std::cos(tilt), std::sin(tilt) * std::sin(az));
    rays.push_back({p + glm::dvec3(0, 0.2 + 0.4 * unit(rng), 0), dir});
  }
  return rays;
}

}  // namespace

// Reference: plain_raycast above. Tolerance 1e-9 m (and 1e-9 on the normal): the re-projection starts
// Newton from the first query's s instead of the nearest chord, and Newton stops at a step of 1e-10 m, so
// the two differ by rounding only. Hit or miss must agree exactly.
TEST(RoadGround, hits_what_the_plain_algorithm_hits_on_highway_and_hills) {
  for (const char* name : {"highway.xodr", "hills.xodr"}) {
    const road::RoadNetwork net = load(name);
    const road::RoadLocator loc(net, 2.0, 3.0);
    const RoadGround ground(net, loc, nullptr);
    int hits = 0;
    for (const Ray& ray : wheel_rays(net, 20000, 31)) {
      GroundHit a, b;
      const bool ha = plain_raycast(net, loc, ray.origin, ray.dir, 1.0, a);
      ASSERT_EQ(ha, ground.raycast(ray.origin, ray.dir, 1.0, b)) << name;
      if (!ha) continue;
      ++hits;
      EXPECT_NEAR(a.distance, b.distance, 1e-9) << name;
      EXPECT_LT(glm::length(a.point - b.point), 1e-9) << name;
      EXPECT_LT(glm::length(a.normal - b.normal), 1e-9) << name;
      EXPECT_EQ(b.mu, 1.0) << name;
    }
    EXPECT_GT(hits, 10000) << name;
  }
}

// No state between calls: the same rays in another order (and after other rays) give the same bits.
TEST(RoadGround, answers_do_not_depend_on_earlier_calls) {
  const road::RoadNetwork net = load("hills.xodr");
  const road::RoadLocator loc(net, 2.0, 3.0);
  const RoadGround ground(net, loc, nullptr);
  std::vector<Ray> rays = wheel_rays(net, 2000, 32);
  std::vector<GroundHit> first(rays.size());
  std::vector<bool> hit(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    hit[i] = ground.raycast(rays[i].origin, rays[i].dir, 1.0, first[i]);
  std::vector<std::size_t> order(rays.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(33));
  for (const std::size_t i : order) {
    GroundHit h;
    ASSERT_EQ(hit[i], ground.raycast(rays[i].origin, rays[i].dir, 1.0, h));
    if (!hit[i]) continue;
    ASSERT_EQ(h.distance, first[i].distance);
    ASSERT_EQ(h.point, first[i].point);
    ASSERT_EQ(h.normal, first[i].normal);
  }
}
