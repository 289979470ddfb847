#include "physics/collision.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

namespace cw::physics {
namespace {

double radius_along(const Obb& b, const glm::dvec3& axis) {
  return b.half.x * std::abs(glm::dot(b.axes[0], axis)) + b.half.y * std::abs(glm::dot(b.axes[1], axis)) +
         b.half.z * std::abs(glm::dot(b.axes[2], axis));
}

glm::dvec3 support(const Obb& b, const glm::dvec3& dir) {
  glm::dvec3 p = b.centre;
  for (int k = 0; k < 3; ++k) p += (glm::dot(b.axes[k], dir) >= 0 ? b.half[k] : -b.half[k]) * b.axes[k];
  return p;
}

bool inside(const Obb& b, const glm::dvec3& p, double slack) {
  const glm::dvec3 d = p - b.centre;
  for (int k = 0; k < 3; ++k)
    if (std::abs(glm::dot(d, b.axes[k])) > b.half[k] + slack) return false;
  return true;
}

// Vertices of `from` inside `into`, summed into `sum`.
void add_inside(const Obb& from, const Obb& into, glm::dvec3& sum, int& count) {
  for (int v = 0; v < 8; ++v) {
    glm::dvec3 p = from.centre;
    for (int k = 0; k < 3; ++k) p += ((v >> k) & 1 ? from.half[k] : -from.half[k]) * from.axes[k];
    if (inside(into, p, 1e-6)) {
      sum += p;
      ++count;
    }
  }
}

glm::dmat3 inverse_inertia_world(const RigidCar& car) {
  const glm::dmat3 R = glm::mat3_cast(car.state.orientation);
  const glm::dvec3 i = car.model->inertia;
  return R * glm::dmat3(1 / i.x, 0, 0, 0, 1 / i.y, 0, 0, 0, 1 / i.z) * glm::transpose(R);
}

}  // namespace

bool obb_overlap(const Obb& a, const Obb& b, Contact& c) {
  const glm::dvec3 t = b.centre - a.centre;
  double best = 1e300;
  glm::dvec3 best_axis(0, 1, 0);
  auto test = [&](glm::dvec3 axis, double bias) {
    const double len = glm::length(axis);
    if (len < 1e-9) return true;  // parallel edges: the face axes cover this case
    axis /= len;
    const double overlap = radius_along(a, axis) + radius_along(b, axis) - std::abs(glm::dot(t, axis));
    if (overlap < 0) return false;
    // Edge axes are biased so that a face normal wins a near tie (a steadier contact normal).
    if (overlap * bias < best) {
      best = overlap * bias;
      best_axis = glm::dot(t, axis) < 0 ? -axis : axis;
    }
    return true;
  };
  for (int i = 0; i < 3; ++i)
    if (!test(a.axes[i], 1.0) || !test(b.axes[i], 1.0)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!test(glm::cross(a.axes[i], b.axes[j]), 1.05)) return false;
  c.normal = best_axis;
  c.depth = radius_along(a, best_axis) + radius_along(b, best_axis) - std::abs(glm::dot(t, best_axis));
  glm::dvec3 sum(0.0);
  int count = 0;
  add_inside(a, b, sum, count);
  add_inside(b, a, sum, count);
  c.point =
      count > 0 ? sum / static_cast<double>(count) : 0.5 * (support(a, best_axis) + support(b, -best_axis));
  return true;
}

bool obb_overlap_across(const Obb& a, const Obb& b, int b_axis, Contact& c) {
  if (!obb_overlap(a, b, c)) return false;
  glm::dvec3 n = b.axes[b_axis];
  const double along = glm::dot(b.centre - a.centre, n);
  if (along < 0) n = -n;
  c.normal = n;
  c.depth = radius_along(a, n) + b.half[b_axis] - std::abs(along);
  return true;
}

Obb car_box(const RigidCar& car) {
  const VehicleParams& p = car.model->params;
  Obb b;
  b.axes = glm::mat3_cast(car.state.orientation);
  b.centre = car.state.position + b.axes * (p.box_centre - p.centre_of_mass);
  b.half = 0.5 * p.dimensions;
  return b;
}

bool resolve_contact(RigidCar& a, RigidCar* b, const Contact& c, double restitution, double friction) {
  const glm::dvec3 n = c.normal;
  const double ima = 1.0 / a.model->params.mass, imb = b ? 1.0 / b->model->params.mass : 0.0;
  const glm::dmat3 ia = inverse_inertia_world(a), ib = b ? inverse_inertia_world(*b) : glm::dmat3(0.0);
  const glm::dvec3 ra = c.point - a.state.position, rb = b ? c.point - b->state.position : glm::dvec3(0.0);
  auto relative = [&] {
    glm::dvec3 v = -(a.state.velocity + glm::cross(a.state.angular_velocity, ra));
    if (b) v += b->state.velocity + glm::cross(b->state.angular_velocity, rb);
    return v;
  };
  auto apply = [&](const glm::dvec3& j) {  // j acts on b, −j on a
    a.state.velocity -= ima * j;
    a.state.angular_velocity -= ia * glm::cross(ra, j);
    if (b) {
      b->state.velocity += imb * j;
      b->state.angular_velocity += ib * glm::cross(rb, j);
    }
  };
  auto effective = [&](const glm::dvec3& d) {  // 1 / effective mass along d
    return ima + imb +
           glm::dot(d, glm::cross(ia * glm::cross(ra, d), ra) + glm::cross(ib * glm::cross(rb, d), rb));
  };
  // Push the boxes apart by the penetration beyond a 1 mm slop, shared by inverse mass.
  const double push = std::max(0.0, c.depth - 0.001) * 0.8 / (ima + imb);
  a.state.position -= ima * push * n;
  if (b) b->state.position += imb * push * n;

  const double vn = glm::dot(relative(), n);
  if (vn >= 0) return false;
  const double jn = -(1 + restitution) * vn / effective(n);
  apply(jn * n);
  glm::dvec3 vt = relative();
  vt -= glm::dot(vt, n) * n;
  const double speed_t = glm::length(vt);
  if (speed_t > 1e-9) {
    const glm::dvec3 tdir = vt / speed_t;
    const double jt = std::min(speed_t / effective(tdir), friction * jn);
    apply(-jt * tdir);
  }
  return true;
}

}  // namespace cw::physics
