#include "clearway/assets/gltf.hpp"

#include <tiny_gltf.h>

#include <cstddef>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace cw::assets {

std::uint32_t ModelMesh::triangles() const {
  std::uint32_t n = 0;
  for (const ModelPrimitive& p : primitives) n += p.mesh.triangles();
  return n;
}

int Model::find_node(std::string_view name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::uint32_t Model::triangles() const {
  std::uint32_t n = 0;
  for (const ModelNode& node : nodes) {
    if (node.mesh >= 0) n += meshes[static_cast<std::size_t>(node.mesh)].triangles();
  }
  return n;
}

namespace {

// Reads accessors with every offset checked, and formats errors with the file name in front.
class Reader {
 public:
  Reader(const tinygltf::Model& m, std::string file) : m_(m), file_(std::move(file)) {}

  bool fail(const std::string& what) {
    error = file_ + ": " + what;
    return false;
  }

  // Reads accessor `index` as `comps` floats per element (VEC2/VEC3/VEC4 of float, or normalised
  // unsigned byte/short for texture coordinates).
  bool floats(int index, int type, int comps, const std::string& what, std::vector<float>& out) {
    const tinygltf::Accessor* a = nullptr;
    const unsigned char* base = nullptr;
    std::size_t stride = 0;
    if (!locate(index, what, a, base, stride)) return false;
    if (a->type != type) return fail(what + ": accessor " + std::to_string(index) + " has the wrong type");
    const int ct = a->componentType;
    const bool ok_type = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                         (a->normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                            ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
    if (!ok_type)
      return fail(what + ": accessor " + std::to_string(index) + " has an unsupported component type " +
                  std::to_string(ct));
    out.resize(a->count * static_cast<std::size_t>(comps));
    for (std::size_t i = 0; i < a->count; ++i) {
      const unsigned char* p = base + i * stride;
      for (int c = 0; c < comps; ++c) {
        float v;
        if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) {
          std::memcpy(&v, p + 4 * c, 4);
        } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
          v = static_cast<float>(p[c]) / 255.0f;
        } else {
          std::uint16_t s;
          std::memcpy(&s, p + 2 * c, 2);
          v = static_cast<float>(s) / 65535.0f;
        }
        out[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] = v;
      }
    }
    return true;
  }

  bool indices(int index, const std::string& what, std::vector<std::uint32_t>& out) {
    const tinygltf::Accessor* a = nullptr;
    const unsigned char* base = nullptr;
    std::size_t stride = 0;
    if (!locate(index, what, a, base, stride)) return false;
    if (a->type != TINYGLTF_TYPE_SCALAR)
      return fail(what + ": index accessor " + std::to_string(index) + " is not SCALAR");
    const int ct = a->componentType;
    out.resize(a->count);
    for (std::size_t i = 0; i < a->count; ++i) {
      const unsigned char* p = base + i * stride;
      if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        std::memcpy(&out[i], p, 4);
      } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        std::uint16_t s;
        std::memcpy(&s, p, 2);
        out[i] = s;
      } else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
        out[i] = p[0];
      } else {
        return fail(what + ": index accessor " + std::to_string(index) + " has component type " +
                    std::to_string(ct) + "; expected an unsigned byte, short or int");
      }
    }
    return true;
  }

  std::size_t count(int index) const { return m_.accessors[static_cast<std::size_t>(index)].count; }

  std::string error;

 private:
  bool locate(int index, const std::string& what, const tinygltf::Accessor*& a, const unsigned char*& base,
              std::size_t& stride) {
    const std::string name = "accessor " + std::to_string(index);
    if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size()) {
      return fail(what + ": " + name + " does not exist (the file has " +
                  std::to_string(m_.accessors.size()) + ")");
    }
    a = &m_.accessors[static_cast<std::size_t>(index)];
    if (a->sparse.isSparse) return fail(what + ": " + name + " is sparse, which is not supported");
    if (a->bufferView < 0 || static_cast<std::size_t>(a->bufferView) >= m_.bufferViews.size()) {
      return fail(what + ": " + name + " refers to buffer view " + std::to_string(a->bufferView) +
                  ", which does not exist");
    }
    const tinygltf::BufferView& view = m_.bufferViews[static_cast<std::size_t>(a->bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m_.buffers.size()) {
      return fail(what + ": buffer view " + std::to_string(a->bufferView) + " refers to a missing buffer");
    }
    const tinygltf::Buffer& buffer = m_.buffers[static_cast<std::size_t>(view.buffer)];
    const int comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a->type));
    const int comp_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a->componentType));
    if (comps <= 0 || comp_size <= 0)
      return fail(what + ": " + name + " has an invalid type or component type");
    const std::size_t element = static_cast<std::size_t>(comps) * static_cast<std::size_t>(comp_size);
    stride = view.byteStride ? view.byteStride : element;
    if (stride < element)
      return fail(what + ": buffer view " + std::to_string(a->bufferView) +
                  " has a stride smaller than one element");
    if (a->count == 0) return fail(what + ": " + name + " is empty");
    // stride·(count − 1) + element must fit the view after the accessor's offset. The count is bounded by
    // division before anything is multiplied, so nothing wraps even for a count near 2^64 (JSON allows any
    // integer there).
    const std::size_t room = a->byteOffset <= view.byteLength ? view.byteLength - a->byteOffset : 0;
    if (room < element || (a->count - 1) > (room - element) / stride) {
      return fail(what + ": " + name + " (" + std::to_string(a->count) +
                  " elements) reads past the end of buffer view " + std::to_string(a->bufferView));
    }
    const std::uint64_t start = static_cast<std::uint64_t>(view.byteOffset) + a->byteOffset;
    const std::uint64_t span = static_cast<std::uint64_t>(stride) * (a->count - 1) + element;
    const std::size_t size = buffer.data.size();
    if (view.byteOffset > size || view.byteLength > size - view.byteOffset || start + span > size) {
      return fail(what + ": " + name + " reads past the end of buffer " + std::to_string(view.buffer) + " (" +
                  std::to_string(buffer.data.size()) + " bytes; is the .bin truncated?)");
    }
    base = buffer.data.data() + start;
    return true;
  }

  const tinygltf::Model& m_;
  std::string file_;
};

// Area-weighted vertex normals: each triangle adds its unnormalised face normal (twice its area) to its
// three corners.
void generate_normals(MeshData& m) {
  std::vector<glm::vec3> acc(m.vertices.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
    const glm::vec3 p0 = glm::make_vec3(m.vertices[i0].position);
    const glm::vec3 p1 = glm::make_vec3(m.vertices[i1].position);
    const glm::vec3 p2 = glm::make_vec3(m.vertices[i2].position);
    const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
    acc[i0] += n;
    acc[i1] += n;
    acc[i2] += n;
  }
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const float len = glm::length(acc[i]);
    const glm::vec3 n = len > 0.0f ? acc[i] / len : glm::vec3(0.0f, 1.0f, 0.0f);
    m.vertices[i].normal[0] = n.x;
    m.vertices[i].normal[1] = n.y;
    m.vertices[i].normal[2] = n.z;
  }
}

const char* mode_name(int mode) {
  switch (mode) {
    case 0:
      return "POINTS";
    case 1:
      return "LINES";
    case 2:
      return "LINE_LOOP";
    case 3:
      return "LINE_STRIP";
    default:
      return "unknown";
  }
}

bool load_primitive(Reader& r, const tinygltf::Primitive& p, const std::string& what, ModelPrimitive& out) {
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    return r.fail(what + ": mode " + std::to_string(mode) + " (" + mode_name(mode) +
                  ") is not supported; expected triangles (4), a strip (5) or a fan (6)");
  }
  const auto pos_it = p.attributes.find("POSITION");
  if (pos_it == p.attributes.end()) return r.fail(what + ": has no POSITION attribute");
  std::vector<float> pos, nrm, uv;
  if (!r.floats(pos_it->second, TINYGLTF_TYPE_VEC3, 3, what + " POSITION", pos)) return false;
  const std::size_t n = pos.size() / 3;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (!std::isfinite(pos[i])) {
      return r.fail(what + ": POSITION of vertex " + std::to_string(i / 3) +
                    " is not a finite number (NaN or infinity)");
    }
  }
  const auto nrm_it = p.attributes.find("NORMAL");
  if (nrm_it != p.attributes.end()) {
    if (!r.floats(nrm_it->second, TINYGLTF_TYPE_VEC3, 3, what + " NORMAL", nrm)) return false;
    if (nrm.size() != pos.size()) return r.fail(what + ": NORMAL and POSITION counts differ");
    for (float v : nrm) {
      if (!std::isfinite(v)) return r.fail(what + ": NORMAL holds a non-finite number");
    }
  }
  const auto uv_it = p.attributes.find("TEXCOORD_0");
  if (uv_it != p.attributes.end()) {
    if (!r.floats(uv_it->second, TINYGLTF_TYPE_VEC2, 2, what + " TEXCOORD_0", uv)) return false;
    if (uv.size() / 2 != n) return r.fail(what + ": TEXCOORD_0 and POSITION counts differ");
  }
  std::vector<std::uint32_t> idx;
  if (p.indices >= 0) {
    if (!r.indices(p.indices, what + " indices", idx)) return false;
  } else {
    idx.resize(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (idx[i] >= n) {
      return r.fail(what + ": index " + std::to_string(i) + " is " + std::to_string(idx[i]) +
                    ", beyond the " + std::to_string(n) + " vertices");
    }
  }
  // Strips and fans become triangle lists, keeping the counter-clockwise winding (glTF 2.0 §3.7.2.1).
  std::vector<std::uint32_t> tris;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3 != 0)
      return r.fail(what + ": " + std::to_string(idx.size()) + " indices is not a whole number of triangles");
    tris = std::move(idx);
  } else {
    for (std::size_t i = 2; i < idx.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        if (i % 2 == 0) {
          tris.insert(tris.end(), {idx[i - 2], idx[i - 1], idx[i]});
        } else {
          tris.insert(tris.end(), {idx[i - 1], idx[i - 2], idx[i]});
        }
      } else {
        tris.insert(tris.end(), {idx[0], idx[i - 1], idx[i]});
      }
    }
  }
  if (tris.empty()) return r.fail(what + ": has no triangles");
  MeshData& m = out.mesh;
  m.vertices.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    gfx::Vertex& v = m.vertices[i];
    for (int c = 0; c < 3; ++c) v.position[c] = pos[i * 3 + static_cast<std::size_t>(c)];
    for (int c = 0; c < 3; ++c) v.normal[c] = nrm.empty() ? 0.0f : nrm[i * 3 + static_cast<std::size_t>(c)];
    v.uv[0] = uv.empty() ? 0.0f : uv[i * 2];
    v.uv[1] = uv.empty() ? 0.0f : uv[i * 2 + 1];
  }
  m.indices = std::move(tris);
  if (nrm.empty()) generate_normals(m);
  out.material = p.material;
  return true;
}

glm::mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i)
      glm::value_ptr(m)[i] = static_cast<float>(n.matrix[static_cast<std::size_t>(i)]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (n.translation.size() == 3) {
    m = glm::translate(m,
                       glm::vec3(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                                 static_cast<float>(n.translation[2])));
  }
  if (n.rotation.size() == 4) {
    const glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                      static_cast<float>(n.rotation[1]),
                      static_cast<float>(n.rotation[2]));  // glTF: x, y, z, w
    m *= glm::mat4_cast(glm::normalize(q));
  }
  if (n.scale.size() == 3) {
    m = glm::scale(m, glm::vec3(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]),
                                static_cast<float>(n.scale[2])));
  }
  return m;
}

bool finite_matrix(const glm::mat4& m) {
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(glm::value_ptr(m)[i])) return false;
  }
  return true;
}

// The file exists, the options are valid and `out` is empty (load_gltf): what fails from here on is the
// file's content.
bool load_gltf_unguarded(const std::string& path, const GltfOptions& options, Model& out,
                         std::string& error) {
  const std::string file = std::filesystem::path(path).filename().string();
  tinygltf::TinyGLTF loader;
  tinygltf::Model g;
  std::string err, warn;
  if (!options.load_images) {
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                             const unsigned char*, int, void*) { return true; },
                          nullptr);
  }
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromFile(&g, &err, &warn, path)
                : loader.LoadASCIIFromFile(&g, &err, &warn, path);
  } catch (const std::exception& e) {
    err = e.what();
    ok = false;
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    error = path + ": " + (err.empty() ? "not a valid glTF file" : err);
    return false;
  }
  Reader r(g, path);
  Model m;
  m.source = path;

  for (std::size_t mi = 0; mi < g.meshes.size(); ++mi) {
    const tinygltf::Mesh& gm = g.meshes[mi];
    ModelMesh mesh;
    mesh.name = gm.name;
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const std::string what = "mesh " + std::to_string(mi) + (gm.name.empty() ? "" : " '" + gm.name + "'") +
                               " primitive " + std::to_string(pi);
      ModelPrimitive prim;
      if (!load_primitive(r, gm.primitives[pi], what, prim)) {
        error = r.error;
        return false;
      }
      if (prim.material >= static_cast<int>(g.materials.size())) {
        error = path + ": " + what + ": material " + std::to_string(prim.material) + " does not exist";
        return false;
      }
      mesh.bounds.grow(prim.mesh.bounds());
      mesh.primitives.push_back(std::move(prim));
    }
    if (mesh.primitives.empty()) {
      error = path + ": mesh " + std::to_string(mi) + " has no primitives";
      return false;
    }
    m.meshes.push_back(std::move(mesh));
  }

  for (const tinygltf::Image& gi : g.images) {
    ModelImage img;
    img.name = gi.name.empty() ? gi.uri : gi.name;
    if (options.load_images && !gi.image.empty()) {
      if (gi.width <= 0 || gi.height <= 0 || gi.component < 1 || gi.component > 4 ||
          (gi.bits != 8 && gi.bits != 16)) {
        error = path + ": image '" + img.name + "' has an unsupported format";
        return false;
      }
      const std::size_t texels = static_cast<std::size_t>(gi.width) * static_cast<std::size_t>(gi.height);
      const std::size_t bytes_per = static_cast<std::size_t>(gi.component) * (gi.bits / 8u);
      if (gi.image.size() < texels * bytes_per) {
        error = path + ": image '" + img.name + "' is shorter than its size says";
        return false;
      }
      img.width = gi.width;
      img.height = gi.height;
      img.rgba.resize(texels * 4);
      for (std::size_t t = 0; t < texels; ++t) {
        std::uint8_t c[4] = {0, 0, 0, 255};
        for (int k = 0; k < gi.component; ++k) {
          const std::size_t at = t * bytes_per + static_cast<std::size_t>(k) * (gi.bits / 8u);
          c[k] = gi.bits == 8 ? gi.image[at] : gi.image[at + 1];  // 16-bit little-endian: keep the high byte
        }
        if (gi.component == 1) c[1] = c[2] = c[0];
        if (gi.component == 2) {  // grey + alpha
          c[3] = c[1];
          c[1] = c[2] = c[0];
        }
        std::memcpy(&img.rgba[t * 4], c, 4);
      }
    }
    m.images.push_back(std::move(img));
  }

  for (const tinygltf::Material& gmat : g.materials) {
    ModelMaterial mat;
    mat.name = gmat.name;
    mat.double_sided = gmat.doubleSided;
    const auto& f = gmat.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) {
      mat.base_colour = glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]),
                                  static_cast<float>(f[2]), static_cast<float>(f[3]));
    }
    const int tex = gmat.pbrMetallicRoughness.baseColorTexture.index;
    if (tex >= 0) {
      if (static_cast<std::size_t>(tex) >= g.textures.size()) {
        error = path + ": material '" + gmat.name + "' uses texture " + std::to_string(tex) +
                ", which does not exist";
        return false;
      }
      const int src = g.textures[static_cast<std::size_t>(tex)].source;
      if (src < 0 || static_cast<std::size_t>(src) >= m.images.size()) {
        error = path + ": texture " + std::to_string(tex) + " has no valid image source";
        return false;
      }
      mat.base_colour_image = src;
    }
    m.materials.push_back(std::move(mat));
  }

  m.nodes.resize(g.nodes.size());
  for (std::size_t ni = 0; ni < g.nodes.size(); ++ni) {
    const tinygltf::Node& gn = g.nodes[ni];
    ModelNode& node = m.nodes[ni];
    node.name = gn.name;
    node.mesh = gn.mesh;
    if (gn.mesh >= static_cast<int>(m.meshes.size())) {
      error = path + ": node " + std::to_string(ni) + " uses mesh " + std::to_string(gn.mesh) +
              ", which does not exist";
      return false;
    }
    node.local = local_matrix(gn);
    if (!finite_matrix(node.local)) {
      error = path + ": node " + std::to_string(ni) + " '" + gn.name + "' has a non-finite transform";
      return false;
    }
    for (int c : gn.children) {
      if (c < 0 || static_cast<std::size_t>(c) >= g.nodes.size()) {
        error = path + ": node " + std::to_string(ni) + " has child " + std::to_string(c) +
                ", which does not exist";
        return false;
      }
      if (m.nodes[static_cast<std::size_t>(c)].parent >= 0 || static_cast<std::size_t>(c) == ni) {
        error = path + ": node " + std::to_string(c) + " has more than one parent, or is its own child";
        return false;
      }
      m.nodes[static_cast<std::size_t>(c)].parent = static_cast<int>(ni);
      node.children.push_back(c);
    }
  }
  // Roots: the default scene's nodes, else every node without a parent.
  const int scene = g.defaultScene >= 0 ? g.defaultScene : (g.scenes.empty() ? -1 : 0);
  if (scene >= 0 && static_cast<std::size_t>(scene) < g.scenes.size()) {
    for (int n : g.scenes[static_cast<std::size_t>(scene)].nodes) {
      if (n < 0 || static_cast<std::size_t>(n) >= m.nodes.size() ||
          m.nodes[static_cast<std::size_t>(n)].parent >= 0) {
        error = path + ": scene " + std::to_string(scene) + " lists node " + std::to_string(n) +
                ", which is not a root node";
        return false;
      }
      m.roots.push_back(n);
    }
  } else {
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      if (m.nodes[i].parent < 0) m.roots.push_back(static_cast<int>(i));
    }
  }

  // World transforms, top-down. A cycle would never reach a root, so such nodes are never visited, and
  // their world transform stays identity; they are not drawn since only nodes under a root count.
  glm::mat4 top = glm::scale(glm::mat4(1.0f), glm::vec3(options.scale));
  if (options.up == UpAxis::z)
    top = top * glm::rotate(glm::mat4(1.0f), -glm::half_pi<float>(), glm::vec3(1, 0, 0));
  std::vector<int> order;  // parents before children
  std::vector<int> stack(m.roots.rbegin(), m.roots.rend());
  std::vector<bool> seen(m.nodes.size(), false);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (seen[static_cast<std::size_t>(n)]) continue;
    seen[static_cast<std::size_t>(n)] = true;
    order.push_back(n);
    ModelNode& node = m.nodes[static_cast<std::size_t>(n)];
    node.world = (node.parent >= 0 ? m.nodes[static_cast<std::size_t>(node.parent)].world : top) * node.local;
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  // Bounds bottom-up: a node's own mesh plus its children.
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    ModelNode& node = m.nodes[static_cast<std::size_t>(*it)];
    if (node.mesh >= 0)
      node.bounds.grow(math::transform(m.meshes[static_cast<std::size_t>(node.mesh)].bounds, node.world));
    for (int c : node.children) node.bounds.grow(m.nodes[static_cast<std::size_t>(c)].bounds);
  }
  for (int root : m.roots) m.bounds.grow(m.nodes[static_cast<std::size_t>(root)].bounds);
  out = std::move(m);
  return true;
}

}  // namespace

Status load_gltf(const std::string& path, const GltfOptions& options, Model& out) {
  out = Model{};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status(Errc::bad_file, path + ": no such file");
  if (!(options.scale > 0.0f) || !std::isfinite(options.scale))
    return Status(Errc::bad_value, path + ": scale must be a positive finite number");
  // Sizes the checks above let through can still be too large to allocate (a huge image, a vast but
  // consistent accessor); those become an error naming the file, never an escaped exception.
  std::string error;
  try {
    if (load_gltf_unguarded(path, options, out, error)) return Status::ok();
  } catch (const std::exception& e) {
    out = Model{};
    error = path + ": cannot be loaded (" + e.what() + ")";
  }
  return Status(Errc::bad_format, std::move(error));
}

namespace {
// Appends `bytes` to buffer 0 as a new buffer view (4-byte aligned) and returns its index.
int add_view(tinygltf::Model& g, const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buf = g.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  g.bufferViews.push_back(v);
  return static_cast<int>(g.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& g, int view, std::size_t offset, int component, int type,
                 std::size_t count) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = offset;
  a.componentType = component;
  a.type = type;
  a.count = count;
  g.accessors.push_back(a);
  return static_cast<int>(g.accessors.size() - 1);
}
}  // namespace

Status write_glb(const std::string& path, const Model& model) {
  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "Clearway";
  g.buffers.resize(1);
  for (const ModelMaterial& mat : model.materials) {
    tinygltf::Material gm;
    gm.name = mat.name;
    gm.doubleSided = mat.double_sided;
    gm.pbrMetallicRoughness.baseColorFactor = {mat.base_colour.r, mat.base_colour.g, mat.base_colour.b,
                                               mat.base_colour.a};
    g.materials.push_back(gm);
  }
  for (const ModelMesh& mesh : model.meshes) {
    tinygltf::Mesh gm;
    gm.name = mesh.name;
    for (const ModelPrimitive& prim : mesh.primitives) {
      const MeshData& m = prim.mesh;
      if (m.vertices.empty() || m.indices.empty())
        return Status(Errc::bad_value, path + ": mesh '" + mesh.name + "' has an empty primitive");
      // Interleaved vertices in one view (stride 32), as the Vertex struct lays them out.
      const int vview = add_view(g, m.vertices.data(), m.vertices.size() * sizeof(gfx::Vertex),
                                 TINYGLTF_TARGET_ARRAY_BUFFER);
      g.bufferViews[static_cast<std::size_t>(vview)].byteStride = sizeof(gfx::Vertex);
      const int iview =
          add_view(g, m.indices.data(), m.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      tinygltf::Primitive gp;
      gp.mode = TINYGLTF_MODE_TRIANGLES;
      gp.material = prim.material;
      const int pos = add_accessor(g, vview, offsetof(gfx::Vertex, position), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                   TINYGLTF_TYPE_VEC3, m.vertices.size());
      const math::Aabb b = m.bounds();
      g.accessors[static_cast<std::size_t>(pos)].minValues = {b.min.x, b.min.y, b.min.z};
      g.accessors[static_cast<std::size_t>(pos)].maxValues = {b.max.x, b.max.y, b.max.z};
      gp.attributes["POSITION"] = pos;
      gp.attributes["NORMAL"] =
          add_accessor(g, vview, offsetof(gfx::Vertex, normal), TINYGLTF_COMPONENT_TYPE_FLOAT,
                       TINYGLTF_TYPE_VEC3, m.vertices.size());
      gp.attributes["TEXCOORD_0"] =
          add_accessor(g, vview, offsetof(gfx::Vertex, uv), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                       m.vertices.size());
      gp.indices = add_accessor(g, iview, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                m.indices.size());
      gm.primitives.push_back(gp);
    }
    g.meshes.push_back(gm);
  }
  for (const ModelNode& node : model.nodes) {
    tinygltf::Node gn;
    gn.name = node.name;
    gn.mesh = node.mesh;
    gn.children = node.children;
    const float* m = glm::value_ptr(node.local);
    bool identity = true;
    for (int i = 0; i < 16; ++i) identity = identity && m[i] == ((i % 5 == 0) ? 1.0f : 0.0f);
    if (!identity) gn.matrix.assign(m, m + 16);
    g.nodes.push_back(gn);
  }
  tinygltf::Scene scene;
  scene.nodes = model.roots;
  g.scenes.push_back(scene);
  g.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&g, path, false, true, false, true)) {
    return Status(Errc::bad_file,
                  path + ": cannot write the .glb (does the folder exist and is it writable?)");
  }
  return Status::ok();
}

void keep_faces_towards(Model& model, const glm::vec3& eye) {
  std::vector<int> users(model.meshes.size(), 0);
  for (const ModelNode& n : model.nodes) {
    if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < users.size())
      ++users[static_cast<std::size_t>(n.mesh)];
  }
  for (const ModelNode& n : model.nodes) {
    if (n.mesh < 0 || static_cast<std::size_t>(n.mesh) >= users.size() ||
        users[static_cast<std::size_t>(n.mesh)] != 1)
      continue;
    for (ModelPrimitive& prim : model.meshes[static_cast<std::size_t>(n.mesh)].primitives) {
      const std::vector<gfx::Vertex>& v = prim.mesh.vertices;
      auto at = [&](std::uint32_t i) {
        return glm::vec3(n.world * glm::vec4(v[i].position[0], v[i].position[1], v[i].position[2], 1.0f));
      };
      std::vector<std::uint32_t> kept;
      for (std::size_t t = 0; t + 2 < prim.mesh.indices.size(); t += 3) {
        const std::uint32_t a = prim.mesh.indices[t], b = prim.mesh.indices[t + 1],
                            c = prim.mesh.indices[t + 2];
        if (a >= v.size() || b >= v.size() || c >= v.size()) continue;
        const glm::vec3 p = at(a), normal = glm::cross(at(b) - p, at(c) - p), to_eye = eye - p;
        if (glm::dot(normal, to_eye) >= -1e-4f * glm::length(normal) * glm::length(to_eye))
          kept.insert(kept.end(), {a, b, c});
      }
      if (!kept.empty()) prim.mesh.indices = std::move(kept);
    }
  }
}

}  // namespace cw::assets
