#include "clearway/spatial/geometry.hpp"

#include <cmath>
#include <string>

namespace cw::spatial {

Status check_box(const Aabb& box, const char* what, std::uint32_t user) {
  static constexpr const char* kField[6] = {"min.x", "min.y", "min.z", "max.x", "max.y", "max.z"};
  const float v[6] = {box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z};
  // The common case in one pass: NaN fails every comparison, so it falls through to the slow path too.
  bool sound = box.min.x <= box.max.x && box.min.y <= box.max.y && box.min.z <= box.max.z;
  for (const float x : v) sound &= x >= -kMaxCoordinate && x <= kMaxCoordinate;
  if (sound) return Status::ok();
  for (int i = 0; i < 6; ++i) {
    if (std::isnan(v[i]) || std::isinf(v[i])) {
      return {Errc::non_finite_box, std::string(what) + " (user " + std::to_string(user) + "): box " +
                                               kField[i] + " is " + (std::isnan(v[i]) ? "NaN" : "infinite")};
    }
    if (std::fabs(v[i]) > kMaxCoordinate) {
      return {Errc::out_of_range, std::string(what) + " (user " + std::to_string(user) + "): box " +
                                             kField[i] + " = " + std::to_string(v[i]) +
                                             " m is beyond ±1e9 m"};
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (v[i] > v[i + 3]) {
      return {Errc::inverted_box, std::string(what) + " (user " + std::to_string(user) + "): box " +
                                             kField[i] + " = " + std::to_string(v[i]) + " > " +
                                             kField[i + 3] + " = " + std::to_string(v[i + 3])};
    }
  }
  return Status::ok();
}

Aabb outward_box(const double lo[3], const double hi[3]) {
  float out[6];
  for (int i = 0; i < 3; ++i) {
    float a = static_cast<float>(lo[i]);
    if (double(a) > lo[i]) a = std::nextafter(a, -INFINITY);
    float b = static_cast<float>(hi[i]);
    if (double(b) < hi[i]) b = std::nextafter(b, INFINITY);
    out[i] = a;
    out[i + 3] = b;
  }
  return {{out[0], out[1], out[2]}, {out[3], out[4], out[5]}};
}

Frustum Frustum::from_matrix(const float m[16]) {
  // Row r of the matrix is (m[r], m[4+r], m[8+r], m[12+r]) in column-major storage.
  auto row = [m](int r, int c) { return m[c * 4 + r]; };
  Frustum f;
  const int axis[6] = {0, 0, 1, 1, 2, 2};
  const float sign[6] = {1, -1, 1, -1, 1, -1};
  for (int i = 0; i < 6; ++i) {
    const int r = axis[i];
    const float s = sign[i];
    f.planes[i] = Plane{{row(3, 0) + s * row(r, 0), row(3, 1) + s * row(r, 1), row(3, 2) + s * row(r, 2)},
                        row(3, 3) + s * row(r, 3)};
  }
  return f;
}

namespace {
Vec3 vadd(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vec3 vscale(const Vec3& a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
Vec3 vcross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
float vdot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 vnormalised(const Vec3& a) {
  return vscale(a, 1.0f / std::sqrt(vdot(a, a)));
}
// The plane through `point` with inward normal `n`.
Plane plane_through(const Vec3& n, const Vec3& point) {
  return {n, -vdot(n, point)};
}
}  // namespace

Frustum Frustum::perspective(const Vec3& eye, const Vec3& forward, const Vec3& up, float fov_y, float aspect,
                             float near_m, float far_m) {
  const Vec3 f = vnormalised(forward);
  const Vec3 r = vnormalised(vcross(f, up));
  const Vec3 u = vcross(r, f);
  const float ty = std::tan(0.5f * fov_y), tx = ty * aspect;
  // Each side plane contains the eye; its inward normal is the cross product of two edge directions.
  const Vec3 left_edge = vadd(f, vscale(r, -tx)), right_edge = vadd(f, vscale(r, tx));
  const Vec3 bottom_edge = vadd(f, vscale(u, -ty)), top_edge = vadd(f, vscale(u, ty));
  Frustum out;
  out.planes[0] = plane_through(vnormalised(vcross(left_edge, u)), eye);
  out.planes[1] = plane_through(vnormalised(vcross(u, right_edge)), eye);
  out.planes[2] = plane_through(vnormalised(vcross(r, bottom_edge)), eye);
  out.planes[3] = plane_through(vnormalised(vcross(top_edge, r)), eye);
  out.planes[4] = plane_through(f, vadd(eye, vscale(f, near_m)));
  out.planes[5] = plane_through(vscale(f, -1.0f), vadd(eye, vscale(f, far_m)));
  return out;
}

}  // namespace cw::spatial
