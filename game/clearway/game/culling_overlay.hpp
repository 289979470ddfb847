// The culling view's picture and the HUD's wireframe boxes, drawn over a frame after it was rendered from
// the driver's eye. The culler always works from the driver's eye; in the culling view this shows from
// above what it let through: the driver's frustum out to the look-ahead distance, the hierarchy's
// traversal front coloured by state (green visible, red occluded, grey culled by the frustum or the
// look-ahead) and the culled AI cars outlined in orange. The wireframe boxes are the same front over the
// driver's own view.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec4.hpp>

#include "clearway/ecs/entity.hpp"
#include "clearway/game/scene_systems.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"

namespace cw::render {
class Lines;
}

namespace cw::game {

// What the latest picture drew, segment groups by kind (for tests).
struct OverlayCounts {
  std::uint32_t visible = 0, occluded = 0, culled = 0, culled_cars = 0, frustum = 0;
};

class CullingOverlay {
 public:
  CullingOverlay();
  ~CullingOverlay();
  CullingOverlay(const CullingOverlay&) = delete;
  CullingOverlay& operator=(const CullingOverlay&) = delete;

  // Draws into the frame's target: from above with `top` (the culling view), else the wireframe boxes over
  // the driver's view. Without a line renderer (it failed to start, which is reported once) it draws
  // nothing.
  void draw(const SceneParts& s, bool top);
  const OverlayCounts& counts() const { return counts_; }

 private:
  void collect_front(const SceneParts& s, bool with_culled);
  void add_footprint(const SceneParts& s, ecs::Entity e, const glm::vec4& colour, double lift);

  std::unique_ptr<render::Lines> lines_;
  bool failed_ = false;
  OverlayCounts counts_;
  std::vector<spatial::NodeId> stack_;  // the front's walk, kept between frames: no allocation per frame
};

}  // namespace cw::game
