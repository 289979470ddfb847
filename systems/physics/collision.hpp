// Car–car and car–barrier contacts between oriented boxes: the separating-axis test over the 15 candidate
// axes (Gottschalk, Lin & Manocha 1996, "OBBTree"; Ericson, "Real-Time Collision Detection", §4.4.1), and
// one impulse per contact with restitution and Coulomb friction (Catto, "Iterative Dynamics", GDC 2005),
// plus a positional correction of the remaining penetration.
//
// Tunnelling is prevented by time, not by geometry: step_cars (physics_system.hpp) takes enough sub-steps
// that no two boxes close by more than a quarter of the thinnest box's half-extent per sub-step, so a
// 250 km/h head-on or side impact is always caught while the boxes overlap.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "physics/components.hpp"

namespace cw::physics {

struct Obb {
  glm::dvec3 centre{0.0};
  glm::dmat3 axes{1.0};  // columns: unit axes
  glm::dvec3 half{0.5};  // m, half-extents along the axes
};

struct Contact {
  glm::dvec3 normal{0, 1, 0};  // unit, from the first box towards the second
  double depth = 0;            // m of penetration along normal
  glm::dvec3 point{0.0};       // world
};

// True when the boxes overlap; then `c` holds the axis of least penetration and a contact point (the mean
// of the vertices of each box inside the other, else the midpoint of the two supporting points).
bool obb_overlap(const Obb& a, const Obb& b, Contact& c);

// As obb_overlap, but the contact normal is b's axis `b_axis` (0–2), signed from a's centre towards b's,
// and the depth is the overlap along it. For boxes chained end to end (guardrail segments, barriers.hpp),
// where the least-penetration axis at a joint could be the next box's end face.
bool obb_overlap_across(const Obb& a, const Obb& b, int b_axis, Contact& c);

// The car's collision box in the world.
Obb car_box(const RigidCar& car);

// Resolves a contact between two cars (normal from a to b), or between a car and a static box (b null).
// Returns true when an impulse was applied (the bodies were closing).
bool resolve_contact(RigidCar& a, RigidCar* b, const Contact& c, double restitution, double friction);

}  // namespace cw::physics
