#include "clearway/content/vehicle_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <glm/gtc/matrix_transform.hpp>

#include "clearway/assets/lod.hpp"

namespace cw::content {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float smooth_profile(const std::vector<VehicleShape::Knot>& k, float s) {
  if (s <= k.front().s) return k.front().top;
  for (std::size_t i = 1; i < k.size(); ++i) {
    if (s <= k[i].s) {
      const float t = (s - k[i - 1].s) / (k[i].s - k[i - 1].s);
      const float e = t * t * (3.0f - 2.0f * t);  // smoothstep: flat tangents at every knot
      return k[i - 1].top + (k[i].top - k[i - 1].top) * e;
    }
  }
  return k.back().top;
}

float signed_pow(float v, float p) {
  return std::copysign(std::pow(std::abs(v), p), v);
}

void add_vertex(assets::MeshData& m, glm::vec3 p, glm::vec2 uv) {
  m.vertices.push_back(gfx::Vertex{{p.x, p.y, p.z}, {0, 1, 0}, {uv.x, uv.y}});
}

// Keeps the triangles of `m` for which `keep(t)` holds, with only the vertices they use.
template <class F>
assets::MeshData subset(const assets::MeshData& m, F keep) {
  assets::MeshData out;
  std::vector<std::uint32_t> remap(m.vertices.size(), 0xFFFFFFFFu);
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
    if (!keep(t)) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.indices[3 * t + static_cast<std::size_t>(c)];
      if (remap[v] == 0xFFFFFFFFu) {
        remap[v] = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(m.vertices[v]);
      }
      out.indices.push_back(remap[v]);
    }
  }
  return out;
}

// The lofted body with its wheel arches; fills `glass` with the triangle mask of the windows.
assets::MeshData body_loft(const VehicleShape& v, std::vector<bool>& glass) {
  assets::MeshData m;
  const int ns = v.sections, nr = v.ring;
  const float arch_r = v.wheel_radius + 0.06f;  // m, arch radius around the wheel centre
  const float wheel_z[2] = {-0.5f * v.wheelbase, 0.5f * v.wheelbase};
  for (int i = 0; i < ns; ++i) {
    const float s = static_cast<float>(i) / static_cast<float>(ns - 1);
    const float z = (s - 0.5f) * v.length;
    // Ends are rounded in plan: the half-width narrows over the last 8% of the length.
    const float end = std::max(0.0f, std::abs(s - 0.5f) * 2.0f - 0.84f) / 0.16f;
    const float half_w = 0.5f * v.width * (1.0f - 0.18f * end * end);
    const float top = smooth_profile(v.profile, s);
    float bottom = v.ground_clearance;
    for (float wz : wheel_z) {
      const float dz = z - wz;
      if (std::abs(dz) < arch_r)
        bottom = std::max(bottom, v.wheel_radius + std::sqrt(arch_r * arch_r - dz * dz));
    }
    bottom = std::min(bottom, v.beltline - 0.1f);
    const float centre = 0.5f * (top + bottom), half_h = 0.5f * (top - bottom);
    for (int j = 0; j < nr; ++j) {
      const float a = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(nr);
      const float c = std::cos(a), sn = std::sin(a);
      float y = centre + half_h * signed_pow(sn, 2.0f / v.squareness);
      // Tumblehome: above the beltline the sides lean in towards the roof.
      const float lean =
          y > v.beltline ? 1.0f - 0.22f * (y - v.beltline) / std::max(0.05f, top - v.beltline) : 1.0f;
      const float x = half_w * lean * signed_pow(c, 2.0f / v.squareness);
      add_vertex(m, {x, y, z}, {s, static_cast<float>(j) / static_cast<float>(nr)});
    }
  }
  auto at = [nr](int i, int j) { return static_cast<std::uint32_t>(i * nr + (j % nr)); };
  for (int i = 0; i + 1 < ns; ++i) {
    for (int j = 0; j < nr; ++j) {
      // Counter-clockwise seen from outside: the ring runs counter-clockwise seen from the front (+z).
      m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  const std::size_t side_triangles = m.indices.size() / 3;
  // Caps: fans around the section centres, facing −z at the rear and +z at the front.
  for (int end = 0; end < 2; ++end) {
    const int i = end == 0 ? 0 : ns - 1;
    glm::vec3 c(0.0f);
    for (int j = 0; j < nr; ++j)
      c += glm::vec3(m.vertices[at(i, j)].position[0], m.vertices[at(i, j)].position[1],
                     m.vertices[at(i, j)].position[2]);
    c /= static_cast<float>(nr);
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    add_vertex(m, c, {0.5f, 0.5f});
    for (int j = 0; j < nr; ++j) {
      if (end == 0) {
        m.indices.insert(m.indices.end(), {centre, at(i, j + 1), at(i, j)});
      } else {
        m.indices.insert(m.indices.end(), {centre, at(i, j), at(i, j + 1)});
      }
    }
  }
  glass.assign(m.indices.size() / 3, false);
  for (std::size_t t = 0; t < side_triangles; ++t) {
    const gfx::Vertex& a = m.vertices[m.indices[3 * t]];
    const float s = a.uv[0];
    if (s >= v.glass_from && s <= v.glass_to && a.position[1] > v.beltline + 0.04f) {
      // Leave a 6 cm pillar band at the roof line: windows stop below the roof.
      const float top = smooth_profile(v.profile, s);
      glass[t] = a.position[1] < top - 0.06f;
    }
  }
  return m;
}

assets::MeshData wheel_mesh(const VehicleShape& v, bool rim) {
  // Tyre: a ring swept about the x axis through a rounded tread profile; rim: discs on both faces.
  assets::MeshData m;
  const int n = v.wheel_segments;
  const float r = v.wheel_radius, hw = 0.5f * v.wheel_width, rr = r * 0.62f;
  if (!rim) {
    const float prof[6][2] = {{rr, -hw},        {r - 0.03f, -hw}, {r, -hw + 0.035f},
                              {r, hw - 0.035f}, {r - 0.03f, hw},  {rr, hw}};
    for (int i = 0; i <= n; ++i) {
      const float a = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(n);
      for (const auto& p : prof)
        add_vertex(m, {p[1], p[0] * std::cos(a), p[0] * std::sin(a)}, {static_cast<float>(i) / n, 0});
    }
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 5; ++k) {
        const auto a = static_cast<std::uint32_t>(i * 6 + k), b = a + 6;
        m.indices.insert(m.indices.end(), {a, a + 1, b + 1});
        m.indices.insert(m.indices.end(), {a, b + 1, b});
      }
    }
  } else {
    for (int side = 0; side < 2; ++side) {
      const float x = side == 0 ? -hw + 0.02f : hw - 0.02f;
      const auto centre = static_cast<std::uint32_t>(m.vertices.size());
      add_vertex(m, {x + (side == 0 ? -0.01f : 0.01f), 0, 0}, {0.5f, 0.5f});
      for (int i = 0; i < n; ++i) {
        const float a = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(n);
        add_vertex(m, {x, rr * std::cos(a), rr * std::sin(a)},
                   {0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::sin(a)});
      }
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(i),
                            b = centre + 1 + static_cast<std::uint32_t>((i + 1) % n);
        if (side == 0) {
          m.indices.insert(m.indices.end(), {centre, a, b});
        } else {
          m.indices.insert(m.indices.end(), {centre, b, a});
        }
      }
    }
  }
  return assets::with_crease_normals(m, 40.0f);
}

assets::MeshData translated(assets::MeshData m, glm::vec3 d) {
  for (gfx::Vertex& v : m.vertices) {
    v.position[0] += d.x;
    v.position[1] += d.y;
    v.position[2] += d.z;
  }
  return m;
}

int add_material(assets::Model& model, const char* name, glm::vec4 colour) {
  assets::ModelMaterial mat;
  mat.name = name;
  mat.base_colour = colour;
  model.materials.push_back(mat);
  return static_cast<int>(model.materials.size() - 1);
}

int add_node(assets::Model& model, const std::string& name, int mesh, int parent, glm::vec3 translation) {
  assets::ModelNode n;
  n.name = name;
  n.mesh = mesh;
  n.parent = parent;
  n.local = glm::translate(glm::mat4(1.0f), translation);
  model.nodes.push_back(n);
  const int index = static_cast<int>(model.nodes.size() - 1);
  if (parent >= 0) {
    model.nodes[static_cast<std::size_t>(parent)].children.push_back(index);
  } else {
    model.roots.push_back(index);
  }
  return index;
}

// Fills world transforms and bounds the way the loader does, so generated models can be used in memory.
void finish(assets::Model& model) {
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {  // nodes are created parents first
    assets::ModelNode& n = model.nodes[i];
    n.world = n.parent >= 0 ? model.nodes[static_cast<std::size_t>(n.parent)].world * n.local : n.local;
  }
  for (assets::ModelMesh& mesh : model.meshes) {
    mesh.bounds = math::Aabb{};
    for (const assets::ModelPrimitive& p : mesh.primitives) mesh.bounds.grow(p.mesh.bounds());
  }
  for (std::size_t k = model.nodes.size(); k-- > 0;) {
    assets::ModelNode& n = model.nodes[k];
    n.bounds = math::Aabb{};
    if (n.mesh >= 0)
      n.bounds.grow(math::transform(model.meshes[static_cast<std::size_t>(n.mesh)].bounds, n.world));
    for (int c : n.children) n.bounds.grow(model.nodes[static_cast<std::size_t>(c)].bounds);
  }
  model.bounds = math::Aabb{};
  for (int r : model.roots) model.bounds.grow(model.nodes[static_cast<std::size_t>(r)].bounds);
}

}  // namespace

VehicleShape sedan() {
  VehicleShape v;
  v.name = "sedan";
  v.profile = {{0.00f, 0.92f}, {0.10f, 1.00f}, {0.24f, 1.04f}, {0.36f, 1.40f}, {0.46f, 1.45f},
               {0.60f, 1.44f}, {0.74f, 1.02f}, {0.90f, 0.90f}, {1.00f, 0.74f}};
  return v;
}

VehicleShape van() {
  VehicleShape v;
  v.name = "van";
  v.length = 5.3f;
  v.width = 2.0f;
  v.height = 2.35f;
  v.wheelbase = 3.3f;
  v.track = 1.72f;
  v.wheel_radius = 0.36f;
  v.wheel_width = 0.24f;
  v.ground_clearance = 0.2f;
  v.beltline = 1.15f;
  v.squareness = 6.0f;
  v.profile = {{0.00f, 2.30f}, {0.05f, 2.35f}, {0.80f, 2.35f},
               {0.88f, 2.05f}, {0.95f, 1.25f}, {1.00f, 1.05f}};
  v.glass_from = 0.76f;
  v.glass_to = 0.95f;
  v.sections = 150;
  v.ring = 88;
  return v;
}

VehicleShape truck() {
  VehicleShape v;
  v.name = "truck";
  v.length = 9.5f;
  v.width = 2.5f;
  v.height = 3.6f;
  v.wheelbase = 5.6f;
  v.track = 2.0f;
  v.wheel_radius = 0.5f;
  v.wheel_width = 0.3f;
  v.ground_clearance = 0.35f;
  v.beltline = 1.7f;
  v.squareness = 10.0f;
  // The cargo box (rear 78 %) at full height, a step down to the cab roof, the windscreen and the nose.
  v.profile = {{0.00f, 3.55f}, {0.02f, 3.60f}, {0.76f, 3.60f}, {0.79f, 2.95f},
               {0.90f, 2.90f}, {0.96f, 2.10f}, {1.00f, 1.60f}};
  v.glass_from = 0.85f;
  v.glass_to = 0.97f;
  v.sections = 150;
  v.ring = 88;
  return v;
}

bool default_vehicle_shape(std::string_view name, VehicleShape& out) {
  if (name == "sedan") {
    out = sedan();
  } else if (name == "van") {
    out = van();
  } else if (name == "truck") {
    out = truck();
  } else {
    return false;
  }
  return true;
}

assets::Model make_vehicle(const VehicleShape& v) {
  assets::Model model;
  model.source = v.name;
  const int paint = add_material(model, "paint", {0.92f, 0.92f, 0.92f, 1.0f});
  const int glass = add_material(model, "glass", {0.12f, 0.16f, 0.20f, 1.0f});
  const int tyre = add_material(model, "tyre", {0.07f, 0.07f, 0.07f, 1.0f});
  const int rim = add_material(model, "rim", {0.62f, 0.63f, 0.65f, 1.0f});
  const int head = add_material(model, "headlight", {1.0f, 0.97f, 0.85f, 1.0f});
  const int tail = add_material(model, "taillight", {0.75f, 0.05f, 0.04f, 1.0f});

  std::vector<bool> glass_mask;
  const assets::MeshData loft = body_loft(v, glass_mask);
  assets::ModelMesh body;
  body.name = v.name + "_body";
  const assets::MeshData shaded = assets::with_crease_normals(loft, 50.0f);  // keeps triangle order
  body.primitives.push_back({subset(shaded, [&](std::size_t t) { return !glass_mask[t]; }), paint});
  body.primitives.push_back({subset(shaded, [&](std::size_t t) { return glass_mask[t]; }), glass});
  // Lights: thin boxes that pierce the front and rear caps (never coplanar with them).
  const float ly = 0.5f * (v.ground_clearance + v.beltline) + 0.12f;
  assets::MeshData heads, tails;
  for (float sx : {-1.0f, 1.0f}) {
    heads.append(translated(assets::make_box({0.16f, 0.05f, 0.06f}),
                            {sx * 0.30f * v.width, ly, 0.5f * v.length - 0.04f}));
    tails.append(translated(assets::make_box({0.14f, 0.06f, 0.06f}),
                            {sx * 0.30f * v.width, ly + 0.08f, -0.5f * v.length + 0.04f}));
  }
  body.primitives.push_back({heads, head});
  body.primitives.push_back({tails, tail});
  model.meshes.push_back(body);

  assets::ModelMesh wheel;
  wheel.name = v.name + "_wheel";
  wheel.primitives.push_back({wheel_mesh(v, false), tyre});
  wheel.primitives.push_back({wheel_mesh(v, true), rim});
  model.meshes.push_back(wheel);

  const int root = add_node(model, "vehicle", -1, -1, {0, 0, 0});
  add_node(model, "body", 0, root, {0, 0, 0});
  const float x = 0.5f * v.track, zf = 0.5f * v.wheelbase, y = v.wheel_radius;
  add_node(model, "wheel_fl", 1, root, {x, y, zf});
  add_node(model, "wheel_fr", 1, root, {-x, y, zf});
  add_node(model, "wheel_rl", 1, root, {x, y, -zf});
  add_node(model, "wheel_rr", 1, root, {-x, y, -zf});
  finish(model);
  return model;
}

assets::Model make_tree() {
  assets::Model model;
  model.source = "tree";
  const int bark = add_material(model, "bark", {0.33f, 0.24f, 0.16f, 1.0f});
  const int leaves = add_material(model, "leaves", {0.20f, 0.42f, 0.16f, 1.0f});
  assets::ModelMesh mesh;
  mesh.name = "tree";
  mesh.primitives.push_back({translated(assets::make_box({0.18f, 1.5f, 0.18f}), {0, 1.5f, 0}), bark});
  assets::MeshData crown = assets::make_uv_sphere(2.4f, 16, 10);
  for (gfx::Vertex& vtx : crown.vertices) vtx.position[1] = vtx.position[1] * 0.85f + 4.6f;
  mesh.primitives.push_back({crown, leaves});
  model.meshes.push_back(mesh);
  add_node(model, "tree", 0, -1, {0, 0, 0});
  finish(model);
  return model;
}

assets::Model make_noise_barrier() {
  assets::Model model;
  model.source = "noise_barrier";
  const int panel = add_material(model, "panel", {0.55f, 0.58f, 0.55f, 1.0f});
  const int steel = add_material(model, "post", {0.35f, 0.36f, 0.38f, 1.0f});
  assets::ModelMesh mesh;
  mesh.name = "noise_barrier";
  mesh.primitives.push_back({translated(assets::make_box({2.0f, 1.5f, 0.08f}), {0, 1.5f, 0}), panel});
  assets::MeshData posts = translated(assets::make_box({0.1f, 1.6f, 0.12f}), {-2.05f, 1.6f, 0});
  posts.append(translated(assets::make_box({0.1f, 1.6f, 0.12f}), {2.05f, 1.6f, 0}));
  mesh.primitives.push_back({posts, steel});
  model.meshes.push_back(mesh);
  add_node(model, "noise_barrier", 0, -1, {0, 0, 0});
  finish(model);
  return model;
}

assets::Model make_building() {
  assets::Model model;
  model.source = "building";
  const int wall = add_material(model, "wall", {0.78f, 0.72f, 0.64f, 1.0f});
  const int roof = add_material(model, "roof", {0.40f, 0.30f, 0.28f, 1.0f});
  assets::ModelMesh mesh;
  mesh.name = "building";
  mesh.primitives.push_back({translated(assets::make_box({10.0f, 7.5f, 6.0f}), {0, 7.5f, 0}), wall});
  mesh.primitives.push_back({translated(assets::make_box({10.4f, 0.3f, 6.4f}), {0, 15.3f, 0}), roof});
  model.meshes.push_back(mesh);
  add_node(model, "building", 0, -1, {0, 0, 0});
  finish(model);
  return model;
}

}  // namespace cw::content
