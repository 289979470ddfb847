// Car–car and car–barrier contacts between oriented boxes: the separating-axis test over the 15 candidate
// axes (Gottschalk, Lin & Manocha 1996, "OBBTree"; Ericson, "Real-Time Collision Detection", §4.4.1), and
// one impulse per contact with restitution and Coulomb friction (Catto, "Iterative Dynamics", GDC 2005).
//
// Contacts are speculative (Catto, "Contact Manifolds", GDC 2007; Box2D v3): a pair is tested with its
// boxes grown by the distance they could close in the sub-step, and a pair still apart may close only
// as far as the gap, so a fast car stops at a wall's face instead of deep inside it.
//
// Contacts never add energy. The velocity impulse removes the closing speed (bouncing back only a
// fraction of impacts faster than a threshold, so a resting contact is perfectly inelastic), and its
// friction never reverses the sliding: both only take kinetic energy away. What penetration remains is
// corrected on the positions alone, as split impulses do (Catto, "Soft Step", GDC 2011; Box2D v3 bounds
// its push-out speed the same way), at a bounded rate: a deep overlap is undone over a fraction of a
// second, never in one sub-step, so it cannot turn into a velocity or a compressed spring that throws a
// car. Between two cars, an overlap along a near-vertical normal (a car on another's bonnet) lifts the
// upper car only: the lower one stands on the ground, and pushing it into the road is what once made a
// car fall through it.
//
// Tunnelling is prevented by time, not by geometry: step_cars (physics_system.hpp) takes enough sub-steps
// that no two boxes close by more than a quarter of the thinnest box's half-extent per sub-step, so a
// 250 km/h head-on or side impact is always caught while the boxes overlap.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "clearway/math/aabb.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/scene/components.hpp"

namespace cw::physics {

struct Obb {
  glm::dvec3 centre{0.0};
  glm::dmat3 axes{1.0};  // columns: unit axes
  glm::dvec3 half{0.5};  // m, half-extents along the axes
};

// A model's box (`local`, in the model's frame) at an entity's pose: scene::Transform's rotation and
// position, its scale ignored (the game's vehicles are not scaled).
inline Obb box_at_pose(const scene::Transform& pose, const math::Aabb& local) {
  Obb b;
  b.half = glm::dvec3(0.5f * local.extent());
  b.axes = glm::dmat3(glm::mat3_cast(pose.rotation));
  b.centre = pose.position + b.axes * glm::dvec3(local.centre());
  return b;
}

struct Contact {
  glm::dvec3 normal{0, 1, 0};  // unit, from the first box towards the second
  double depth = 0;            // m of penetration along normal; < 0: a gap (a speculative contact)
  glm::dvec3 point{0.0};       // world: the middle of the touching patch
  // The manifold (contact_manifold): the corners of either box that reach the other, each with its own
  // depth along `normal` (< 0: still apart by that much). Empty: the impulse acts at `point` alone.
  static constexpr int kMaxPoints = 8;
  int points = 0;
  glm::dvec3 at[kMaxPoints];
  double depth_at[kMaxPoints];
};

// True when the boxes overlap; then `c` holds the axis of least penetration and a contact point (the mean
// of the vertices of each box inside the other, else the midpoint of the two supporting points).
// `up_bias` (≥ 1) weighs every near-vertical candidate axis (within 45° of +y: a box's up axis, or the
// cross product of two horizontal edges): between two cars on a road, a vertical normal must win by that
// factor, so two cars overlapping side by side are pushed apart sideways, not stacked.
bool obb_overlap(const Obb& a, const Obb& b, Contact& c, double up_bias = 1.0);

// As obb_overlap, but the contact normal is b's axis `b_axis` (0–2), signed from a's centre towards b's,
// and the depth is the overlap along it. For boxes chained end to end (guardrail segments, barriers.hpp),
// where the least-penetration axis at a joint could be the next box's end face.
bool obb_overlap_across(const Obb& a, const Obb& b, int b_axis, Contact& c);

// The car's collision box in the world.
Obb car_box(const RigidCar& car);

struct ContactSettings {
  double restitution = 0.2;            // of impacts closing faster than restitution_threshold
  double friction = 0.5;               // Coulomb coefficient of body-to-body sliding
  double restitution_threshold = 1.0;  // m/s: slower impacts do not bounce (Box2D's b2_restitutionThreshold)
  double slop = 0.005;                 // m of penetration left alone, so a resting contact stays touching
  double correction = 0.2;             // of the penetration beyond the slop, corrected per sub-step ...
  double push_speed = 3.0;             // ... but at most this fast (m/s; Box2D v3 uses 3 m/s)
};

// Where the impulse of a contact along `n` (a box's face axis, or an edge-edge axis) acts: for a face
// normal, the centre of the other box's extent over that face, clipped to it; for an edge pair, the mean
// of the vertices of each box inside the other.
glm::dvec3 contact_point(const Obb& a, const Obb& b, const glm::dvec3& n);

// Fills `c`'s manifold for its normal: c.point at c.depth (the middle of the patch), every vertex of b
// within `margin` of a's face towards b (and inside a's other extents, grown by margin), and every vertex
// of a within margin of b's face, with its depth against the true faces. A box tipping over an edge digs in with a corner; an impulse at that corner
// stops it, where one at the middle of the patch would leave the corner sinking and the position
// correction lifting the box, which is energy from nowhere.
void contact_manifold(const Obb& a, const Obb& b, double margin, Contact& c);

// The box grown by `margin` (m) on every side: what a speculative contact is tested with.
Obb grown(Obb b, double margin);

// Resolves a contact between two cars (normal from a to b), or between a car and a static box (b null),
// over a sub-step of h seconds: the bounded position correction of the deepest penetration, then a
// velocity impulse at each point of the manifold in turn (or at c.point without one); at a point still
// apart (depth < 0), only the closing speed beyond its gap / h is removed. Returns true when an impulse
// was applied.
bool resolve_contact(RigidCar& a, RigidCar* b, const Contact& c, const ContactSettings& s, double h);

}  // namespace cw::physics
