#include "clearway/physics/guardrails.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/road/query.hpp"

namespace cw::physics {

std::vector<Barrier> guardrail_barriers(const road::RoadNetwork& net, const road::SurfaceOptions& surface,
                                        const GuardrailBoxOptions& o) {
  std::vector<Barrier> out;
  if (!surface.guardrails) return out;
  road::SurfaceOptions sampling = surface;
  sampling.max_step = std::min(surface.max_step, o.max_length);
  const double height = o.below + surface.guardrail_top;
  std::vector<glm::dvec3> inner, outward;  // inertial, per sample
  for (const road::Road& r : net.roads) {
    if (r.junction >= 0) continue;
    for (std::size_t si = 0; si < r.sections.size(); ++si) {
      const road::LaneSection& sec = r.sections[si];
      const std::vector<double> ss = road::surface_samples(r, sec.s0, sec.s1, sampling);
      if (ss.size() < 2) continue;
      for (const std::vector<road::Lane>* side : {&sec.left, &sec.right}) {
        if (side->empty()) continue;
        const double sign = side == &sec.left ? 1.0 : -1.0;
        const int outer_id = side->back().id;
        inner.clear();
        outward.clear();
        for (const double s : ss) {
          // The drawn rail's inner face (surface.cpp), at the lane edge's height.
          double ti = 0, to = 0;
          road::lane_edges(r, si, outer_id, s, ti, to);
          const road::Pose edge = road::pose_at(r, s, to);
          const road::Pose rail = road::pose_at(r, s, to + sign * surface.guardrail_offset);
          inner.push_back({rail.position.x, rail.position.y, edge.position.z});
          outward.push_back(sign * glm::dvec3(-std::sin(rail.heading), std::cos(rail.heading), 0.0));
        }
        for (std::size_t i = 0; i + 1 < inner.size(); ++i) {
          const glm::dvec3 d = inner[i + 1] - inner[i];
          const double len = glm::length(d);
          if (len < 1e-3) continue;
          const glm::dvec3 along = d / len;
          const glm::dvec3 up = glm::normalize(glm::dvec3(0, 0, 1) - along.z * along);
          glm::dvec3 across = glm::cross(along, up);
          if (glm::dot(across, outward[i] + outward[i + 1]) < 0) across = -across;
          const glm::dvec3 centre =
              0.5 * (inner[i] + inner[i + 1]) + 0.5 * o.thickness * across + (0.5 * height - o.below) * up;
          Barrier b;
          b.box.centre = road::to_engine(centre);
          b.box.axes[0] = road::to_engine(across);
          b.box.axes[1] = road::to_engine(up);
          b.box.axes[2] = glm::cross(b.box.axes[0], b.box.axes[1]);
          b.box.half = glm::dvec3(0.5 * o.thickness, 0.5 * height, 0.5 * len + o.overlap);
          b.across_only = true;
          out.push_back(b);
        }
      }
    }
  }
  return out;
}

}  // namespace cw::physics
