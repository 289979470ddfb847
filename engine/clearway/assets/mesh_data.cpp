#include "clearway/assets/mesh_data.hpp"

#include <cmath>
#include <numbers>

namespace cw::assets {

math::Aabb MeshData::bounds() const {
  math::Aabb b;
  for (const gfx::Vertex& v : vertices) b.grow(glm::vec3(v.position[0], v.position[1], v.position[2]));
  return b;
}

void MeshData::append(const MeshData& other) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

namespace {
void add_face(MeshData& m, glm::vec3 centre, glm::vec3 u, glm::vec3 v, glm::vec3 n) {
  // Corners c - u - v, c + u - v, c + u + v, c - u + v: counter-clockwise around n when u × v = n.
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  const glm::vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
  const float uvs[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (int i = 0; i < 4; ++i) {
    m.vertices.push_back(
        gfx::Vertex{{corners[i].x, corners[i].y, corners[i].z}, {n.x, n.y, n.z}, {uvs[i][0], uvs[i][1]}});
  }
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}
}  // namespace

MeshData make_box(const glm::vec3& h) {
  MeshData m;
  add_face(m, {h.x, 0, 0}, {0, 0, -h.z}, {0, h.y, 0}, {1, 0, 0});
  add_face(m, {-h.x, 0, 0}, {0, 0, h.z}, {0, h.y, 0}, {-1, 0, 0});
  add_face(m, {0, h.y, 0}, {h.x, 0, 0}, {0, 0, -h.z}, {0, 1, 0});
  add_face(m, {0, -h.y, 0}, {h.x, 0, 0}, {0, 0, h.z}, {0, -1, 0});
  add_face(m, {0, 0, h.z}, {h.x, 0, 0}, {0, h.y, 0}, {0, 0, 1});
  add_face(m, {0, 0, -h.z}, {-h.x, 0, 0}, {0, h.y, 0}, {0, 0, -1});
  return m;
}

MeshData make_ground_quad(float width, float depth, float uv_repeat) {
  MeshData m;
  add_face(m, {0, 0, 0}, {0.5f * width, 0, 0}, {0, 0, -0.5f * depth}, {0, 1, 0});
  for (gfx::Vertex& v : m.vertices) {
    v.uv[0] *= uv_repeat;
    v.uv[1] *= uv_repeat;
  }
  return m;
}

MeshData make_wall_quad(float width, float height) {
  MeshData m;
  add_face(m, {0, 0, 0}, {0.5f * width, 0, 0}, {0, 0.5f * height, 0}, {0, 0, 1});
  return m;
}

MeshData make_uv_sphere(float radius, std::uint32_t segments, std::uint32_t rings) {
  MeshData m;
  constexpr float kPi = std::numbers::pi_v<float>;
  for (std::uint32_t r = 0; r <= rings; ++r) {
    const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);  // from +y
    for (std::uint32_t s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      m.vertices.push_back(gfx::Vertex{{radius * n.x, radius * n.y, radius * n.z},
                                       {n.x, n.y, n.z},
                                       {static_cast<float>(s) / static_cast<float>(segments),
                                        static_cast<float>(r) / static_cast<float>(rings)}});
    }
  }
  const std::uint32_t row = segments + 1;
  for (std::uint32_t r = 0; r < rings; ++r) {
    for (std::uint32_t s = 0; s < segments; ++s) {
      const std::uint32_t a = r * row + s, b = a + row, c = b + 1, d = a + 1;
      if (r != 0) m.indices.insert(m.indices.end(), {a, b, d});
      if (r != rings - 1) m.indices.insert(m.indices.end(), {d, b, c});
    }
  }
  return m;
}

}  // namespace cw::assets
