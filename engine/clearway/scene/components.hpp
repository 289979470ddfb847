// Components shared by several systems: where an entity is, and whether visibility lets it be drawn.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "clearway/ecs/state_hash.hpp"

namespace cw::scene {

// Pose in the world. Positions are doubles (m) so that a car 100 km from the origin keeps millimetre
// precision; the renderer subtracts the camera position in double before handing floats to the GPU
// (camera-relative rendering). +y is up, as in glTF.
struct Transform {
  glm::dvec3 position{0.0};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
  glm::vec3 scale{1.0f};                       // the renderer assumes uniform scale for normals
};

// The heading (rad) of a rotation about +y: the angle from +z towards +x of where it turns the +z axis
// (a model's forward, glTF), as physics::place_on_ground and the road's poses take it.
inline double heading_of(const glm::quat& rotation) {
  const glm::vec3 f = rotation * glm::vec3(0, 0, 1);
  return std::atan2(static_cast<double>(f.x), static_cast<double>(f.z));
}

// For World::state_hash: the ten values, not the struct's bytes, whose 4 bytes of tail padding have no
// defined value (a byte-wise hash made equal poses hash differently).
inline void hash_append(ecs::StateHasher& h, const Transform& t) {
  for (int i = 0; i < 3; ++i) h.value(t.position[i]);
  for (int i = 0; i < 4; ++i) h.value(t.rotation[i]);
  for (int i = 0; i < 3; ++i) h.value(t.scale[i]);
}

// Written by the visibility system, read by the renderer, which draws an entity only when `visible`.
// Until a visibility system runs, everything stays visible.
struct Visibility {
  bool visible = true;
};

}  // namespace cw::scene
