#include "clearway/physics/collision.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>

namespace cw::physics {
namespace {

constexpr int kManifoldPasses = 4;  // Box2D v2's default velocity iterations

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

bool obb_overlap(const Obb& a, const Obb& b, Contact& c, double up_bias) {
  const glm::dvec3 t = b.centre - a.centre;
  double best = 1e300;
  glm::dvec3 best_axis(0, 1, 0);
  auto test = [&](glm::dvec3 axis, double bias) {
    const double len = glm::length(axis);
    if (len < 1e-9) return true;  // parallel edges: the face axes cover this case
    axis /= len;
    const double overlap = radius_along(a, axis) + radius_along(b, axis) - std::abs(glm::dot(t, axis));
    if (overlap < 0) return false;
    // Edge axes are biased so that a face normal wins a near tie (a steadier contact normal); a
    // near-vertical axis, a face's or an edge pair's, by up_bias as well.
    if (std::abs(axis.y) > 0.7) bias *= up_bias;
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
  c.point = contact_point(a, b, best_axis);
  return true;
}

glm::dvec3 contact_point(const Obb& a, const Obb& b, const glm::dvec3& n) {
  // A face normal: the centre of the other box's shadow on that face, clipped to the face. Between two
  // flat faces (a car's front and a wall, two cars side by side) it is the middle of the touching patch,
  // so the impulse does not tip the car over a corner.
  for (int which = 0; which < 2; ++which) {
    const Obb& ref = which == 0 ? a : b;
    const Obb& other = which == 0 ? b : a;
    for (int k = 0; k < 3; ++k) {
      const double along = glm::dot(n, ref.axes[k]);
      if (std::abs(along) < 0.999) continue;
      glm::dvec3 p = ref.centre;
      for (int i = 0; i < 3; ++i) {
        if (i == k) continue;
        const double r = radius_along(other, ref.axes[i]);
        const double mid = glm::dot(other.centre - ref.centre, ref.axes[i]);
        const double lo = std::max(mid - r, -ref.half[i]), hi = std::min(mid + r, ref.half[i]);
        p += (lo <= hi ? 0.5 * (lo + hi) : std::clamp(mid, -ref.half[i], ref.half[i])) * ref.axes[i];
      }
      // On the face towards the other box.
      const double side = glm::dot(other.centre - ref.centre, ref.axes[k]) >= 0 ? 1.0 : -1.0;
      return p + side * ref.half[k] * ref.axes[k];
    }
  }
  // Edge against edge: the mean of the vertices of each box inside the other, else the midpoint of the
  // two supporting points.
  glm::dvec3 sum(0.0);
  int count = 0;
  add_inside(a, b, sum, count);
  add_inside(b, a, sum, count);
  return count > 0 ? sum / static_cast<double>(count) : 0.5 * (support(a, n) + support(b, -n));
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

Obb grown(Obb b, double margin) {
  b.half += glm::dvec3(margin);
  return b;
}

Obb car_box(const RigidCar& car) {
  const VehicleParams& p = car.model->params;
  Obb b;
  b.axes = glm::mat3_cast(car.state.orientation);
  b.centre = car.state.position + b.axes * (p.box_centre - p.centre_of_mass);
  b.half = 0.5 * p.dimensions;
  return b;
}

void contact_manifold(const Obb& a, const Obb& b, double margin, Contact& c) {
  const glm::dvec3 n = c.normal;
  // The middle of the touching patch, at the pair's depth: where corners do not reach the other box's
  // face within its extent (a car's corners above and below a rail), it carries the contact alone.
  c.points = 1;
  c.at[0] = c.point;
  c.depth_at[0] = c.depth;
  // from's vertices against into's face towards them: depth = how far past that face along n.
  auto add = [&](const Obb& from, const Obb& into, double sign) {
    const double face = glm::dot(into.centre, n) + sign * radius_along(into, n);
    for (int v = 0; v < 8 && c.points < Contact::kMaxPoints; ++v) {
      glm::dvec3 p = from.centre;
      for (int k = 0; k < 3; ++k) p += ((v >> k) & 1 ? from.half[k] : -from.half[k]) * from.axes[k];
      const double depth = sign * (face - glm::dot(p, n));
      if (depth < -margin || !inside(into, p - sign * depth * n, margin)) continue;
      c.at[c.points] = p;
      c.depth_at[c.points] = depth;
      ++c.points;
    }
  };
  add(b, a, 1.0);   // b's corners against a's face along +n
  add(a, b, -1.0);  // a's corners against b's face along −n
}

bool resolve_contact(RigidCar& a, RigidCar* b, const Contact& c, const ContactSettings& s, double h) {
  const glm::dvec3 n = c.normal;
  const double ima = 1.0 / a.model->params.mass, imb = b ? 1.0 / b->model->params.mass : 0.0;
  const glm::dmat3 ia = inverse_inertia_world(a), ib = b ? inverse_inertia_world(*b) : glm::dmat3(0.0);
  // Position correction: the deepest penetration beyond the slop, a fraction per sub-step and at most
  // push_speed, on the positions only (no velocity, so no kinetic energy is added).
  double deepest = c.points > 0 ? -1e300 : c.depth;
  for (int i = 0; i < c.points; ++i) deepest = std::max(deepest, c.depth_at[i]);
  const double push = std::min(s.correction * std::max(0.0, deepest - s.slop), s.push_speed * h);
  if (push > 0) {
    const glm::dvec3 d = push * n;  // moves b along n and a against it, shared by inverse mass
    a.state.position -= ima / (ima + imb) * d;
    if (b) b->state.position += imb / (ima + imb) * d;
  }
  // One impulse per point, each on the velocities the previous ones left.
  bool applied = false;
  auto impulse_at = [&](const glm::dvec3& point, double depth) {
    const glm::dvec3 ra = point - a.state.position, rb = b ? point - b->state.position : glm::dvec3(0.0);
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
    auto effective = [&](const glm::dvec3& dir) {  // 1 / effective mass along dir
      return ima + imb +
             glm::dot(dir, glm::cross(ia * glm::cross(ra, dir), ra) + glm::cross(ib * glm::cross(rb, dir), rb));
    };
    const double vn = glm::dot(relative(), n);
    // Apart by a gap: they may close by it within the sub-step, and no faster (no bounce yet).
    const double allowed = depth < 0 ? depth / h : 0.0;  // ≤ 0: the closing speed let through
    if (vn >= allowed) return;
    const double e = depth >= 0 && -vn > s.restitution_threshold ? s.restitution : 0.0;
    const double jn = (depth < 0 ? allowed - vn : -(1 + e) * vn) / effective(n);
    apply(jn * n);
    applied = true;
    glm::dvec3 vt = relative();
    vt -= glm::dot(vt, n) * n;
    const double speed_t = glm::length(vt);
    if (speed_t > 1e-9) {
      // Coulomb friction, never more than stops the sliding: it only takes energy away.
      const glm::dvec3 tdir = vt / speed_t;
      const double jt = std::min(speed_t / effective(tdir), s.friction * jn);
      apply(-jt * tdir);
    }
  };
  if (c.points == 0) {
    impulse_at(c.point, c.depth);
  } else {
    // Gauss–Seidel passes over the points (Catto 2005): an impulse at one corner turns the body, which
    // may send another corner in; each pass only ever removes closing speed.
    for (int pass = 0; pass < kManifoldPasses; ++pass)
      for (int i = 0; i < c.points; ++i) impulse_at(c.at[i], c.depth_at[i]);
  }
  return applied;
}

}  // namespace cw::physics
