// Procedural default content: the two vehicle models the thesis drove with (a passenger car and a larger
// van) and the road-side props that occlude (trees, noise barriers, buildings).
//
// Vehicles follow glTF conventions: metres, +y up, the front facing +z. Each has a root node "vehicle"
// with the children "body" (paint, glass and light primitives) and four separate wheel nodes
// "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr" placed at the wheel centres, so physics can spin and
// steer them. The body is a loft: cross-sections (rounded superellipses) along the length whose top
// follows a side profile (bonnet, windscreen, roof, boot), with wheel arches cut into the sills.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include <glm/vec4.hpp>

#include "clearway/assets/gltf.hpp"

namespace cw::content {

struct VehicleShape {
  std::string name;
  float length = 4.6f, width = 1.8f, height = 1.45f;  // m (DESIGN.md §9 passenger car)
  float wheelbase = 2.7f, track = 1.55f;              // m
  float wheel_radius = 0.32f, wheel_width = 0.22f;    // m
  float ground_clearance = 0.16f;                     // m, underside of the sills
  float beltline = 0.95f;                             // m, where the glass starts
  float squareness = 4.0f;                            // superellipse exponent of the sections (2: ellipse)
  // Side profile: roof height (m) at fractions of the length from the rear, interpolated smoothly.
  struct Knot {
    float s, top;
  };
  std::vector<Knot> profile;
  float glass_from = 0.3f, glass_to = 0.78f;  // length fractions with windows above the beltline
  int sections = 120;                         // cross-sections along the length
  int ring = 76;                              // points around each section
  int wheel_segments = 64;
};

VehicleShape sedan();  // about 20k triangles
VehicleShape van();    // about 30k triangles
VehicleShape truck();  // a rigid box truck, 9.5 × 2.5 × 3.6 m: a low cab ahead of a tall cargo box
// The generated vehicle called `name` ("sedan", "van" or "truck"); false for any other name.
bool default_vehicle_shape(std::string_view name, VehicleShape& out);

assets::Model make_vehicle(const VehicleShape& shape);

// Body paints (linear RGBA) that traffic cycles through: red, blue, white, black, orange, green.
inline constexpr std::array<glm::vec4, 6> kCarPaints = {{{0.75f, 0.10f, 0.10f, 1}, {0.10f, 0.25f, 0.70f, 1},
                                                        {0.85f, 0.85f, 0.80f, 1}, {0.15f, 0.15f, 0.15f, 1},
                                                        {0.90f, 0.60f, 0.10f, 1}, {0.20f, 0.45f, 0.25f, 1}}};
assets::Model make_tree();           // a 7 m broadleaf tree: trunk and crown
assets::Model make_noise_barrier();  // a 4 m × 3 m panel between two posts
assets::Model make_building();       // a 20 m × 12 m × 15 m block with a roof slab

}  // namespace cw::content
