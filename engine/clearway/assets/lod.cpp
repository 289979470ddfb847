#include "clearway/assets/lod.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <numbers>
#include <unordered_map>

#include "clearway/math/to_int.hpp"

namespace cw::assets {
namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

struct QuantKey {
  std::int64_t x, y, z;
  bool operator==(const QuantKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct QuantHash {
  std::size_t operator()(const QuantKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t v : {k.x, k.y, k.z}) {
      h ^= static_cast<std::uint64_t>(v);
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h);
  }
};

constexpr char kMagic[8] = {'C', 'W', 'L', 'O', 'D', '0', '0', '2'};  // 2: with each level's error

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t cache_key(const MeshData& m, const LodOptions& o) {
  std::uint64_t h = fnv1a(m.vertices.data(), m.vertices.size() * sizeof(gfx::Vertex));
  h = fnv1a(m.indices.data(), m.indices.size() * sizeof(std::uint32_t), h);
  h = fnv1a(o.ratios.data(), o.ratios.size() * sizeof(float), h);
  h = fnv1a(&o.weld_epsilon, sizeof o.weld_epsilon, h);
  h = fnv1a(&o.crease_deg, sizeof o.crease_deg, h);
  const std::uint32_t version = 2;  // bump when the decimation or the error measure changes
  return fnv1a(&version, sizeof version, h);
}

bool read_cache(const std::filesystem::path& file, LodChain& out) {
  std::ifstream f(file, std::ios::binary);
  if (!f) return false;
  char magic[8];
  std::uint32_t levels = 0;
  if (!f.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return false;
  if (!f.read(reinterpret_cast<char*>(&levels), 4) || levels == 0 || levels > 16) return false;
  LodChain chain;
  for (std::uint32_t l = 0; l < levels; ++l) {
    std::uint32_t nv = 0, ni = 0;
    if (!f.read(reinterpret_cast<char*>(&nv), 4) || !f.read(reinterpret_cast<char*>(&ni), 4)) return false;
    if (nv == 0 || ni == 0 || ni % 3 || nv > (1u << 26) || ni > (1u << 28)) return false;
    float error_m = 0.0f;
    if (!f.read(reinterpret_cast<char*>(&error_m), 4) || !(error_m >= 0.0f && error_m < 1e6f)) return false;
    chain.error_m.push_back(error_m);
    MeshData m;
    m.vertices.resize(nv);
    m.indices.resize(ni);
    if (!f.read(reinterpret_cast<char*>(m.vertices.data()),
                static_cast<std::streamsize>(nv * sizeof(gfx::Vertex))))
      return false;
    if (!f.read(reinterpret_cast<char*>(m.indices.data()), static_cast<std::streamsize>(ni * 4u)))
      return false;
    for (std::uint32_t i : m.indices) {
      if (i >= nv) return false;
    }
    chain.levels.push_back(std::move(m));
  }
  out = std::move(chain);
  return true;
}

bool write_cache(const std::filesystem::path& file, const LodChain& chain) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) return false;
    f.write(kMagic, 8);
    const auto levels = static_cast<std::uint32_t>(chain.levels.size());
    f.write(reinterpret_cast<const char*>(&levels), 4);
    for (std::size_t l = 0; l < chain.levels.size(); ++l) {
      const MeshData& m = chain.levels[l];
      const auto nv = static_cast<std::uint32_t>(m.vertices.size()),
                 ni = static_cast<std::uint32_t>(m.indices.size());
      const float error_m = l < chain.error_m.size() ? chain.error_m[l] : 0.0f;
      f.write(reinterpret_cast<const char*>(&nv), 4);
      f.write(reinterpret_cast<const char*>(&ni), 4);
      f.write(reinterpret_cast<const char*>(&error_m), 4);
      f.write(reinterpret_cast<const char*>(m.vertices.data()),
              static_cast<std::streamsize>(nv * sizeof(gfx::Vertex)));
      f.write(reinterpret_cast<const char*>(m.indices.data()), static_cast<std::streamsize>(ni * 4u));
    }
    if (!f) return false;
  }
  // Rename last, so a reader never sees a half-written file.
  std::filesystem::rename(tmp, file, ec);
  return !ec;
}

}  // namespace

MeshData weld(const MeshData& mesh, float epsilon) {
  MeshData out;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  std::unordered_map<QuantKey, std::uint32_t, QuantHash> seen;
  seen.reserve(mesh.vertices.size());
  const double inv = 1.0 / std::max(epsilon, 1e-12f);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const float* p = mesh.vertices[i].position;
    const QuantKey k{std::llround(p[0] * inv), std::llround(p[1] * inv), std::llround(p[2] * inv)};
    auto [it, inserted] = seen.emplace(k, static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) out.vertices.push_back(mesh.vertices[i]);
    remap[i] = it->second;
  }
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = remap[mesh.indices[t]], b = remap[mesh.indices[t + 1]],
                        c = remap[mesh.indices[t + 2]];
    if (a == b || b == c || a == c) continue;
    out.indices.insert(out.indices.end(), {a, b, c});
  }
  return out;
}

MeshData with_crease_normals(const MeshData& mesh, float crease_deg) {
  const std::size_t nt = mesh.indices.size() / 3;
  std::vector<glm::vec3> face_n(nt);  // unnormalised: length is twice the area
  std::vector<std::vector<std::uint32_t>> faces_of(mesh.vertices.size());
  for (std::size_t t = 0; t < nt; ++t) {
    const glm::vec3 p0 = glm::make_vec3(mesh.vertices[mesh.indices[3 * t]].position);
    const glm::vec3 p1 = glm::make_vec3(mesh.vertices[mesh.indices[3 * t + 1]].position);
    const glm::vec3 p2 = glm::make_vec3(mesh.vertices[mesh.indices[3 * t + 2]].position);
    face_n[t] = glm::cross(p1 - p0, p2 - p0);
    for (int c = 0; c < 3; ++c)
      faces_of[mesh.indices[3 * t + static_cast<std::size_t>(c)]].push_back(static_cast<std::uint32_t>(t));
  }
  const float cos_crease = std::cos(crease_deg * std::numbers::pi_v<float> / 180.0f);
  MeshData out;
  out.indices.resize(mesh.indices.size());
  // One output vertex per (source vertex, distinct corner normal).
  std::unordered_map<std::uint64_t, std::uint32_t> made;
  for (std::size_t t = 0; t < nt; ++t) {
    const float len_t = glm::length(face_n[t]);
    const glm::vec3 own = len_t > 0.0f ? face_n[t] / len_t : glm::vec3(0, 1, 0);
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = mesh.indices[3 * t + static_cast<std::size_t>(c)];
      glm::vec3 sum(0.0f);
      for (std::uint32_t f : faces_of[v]) {
        const float len = glm::length(face_n[f]);
        if (len > 0.0f && glm::dot(face_n[f] / len, own) >= cos_crease) sum += face_n[f];
      }
      const float len = glm::length(sum);
      const glm::vec3 n = len > 0.0f ? sum / len : own;
      // Quantised normal key: corners whose averaged normals agree share an output vertex.
      const auto q = [](float x) {
        return static_cast<std::uint64_t>(std::lround((x + 1.0f) * 1000.0f)) & 0x7FF;
      };
      const std::uint64_t key =
          (static_cast<std::uint64_t>(v) << 33) | (q(n.x) << 22) | (q(n.y) << 11) | q(n.z);
      auto [it, inserted] = made.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
      if (inserted) {
        gfx::Vertex vert = mesh.vertices[v];
        vert.normal[0] = n.x;
        vert.normal[1] = n.y;
        vert.normal[2] = n.z;
        out.vertices.push_back(vert);
      }
      out.indices[3 * t + static_cast<std::size_t>(c)] = it->second;
    }
  }
  return out;
}

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  // Voronoi regions of the vertices, then of the edges, else the face (barycentric projection).
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // a degenerate triangle: its corners and edges decided above
  return a + ab * (vb / denom) + ac * (vc / denom);
}

SurfaceDistance::SurfaceDistance(const MeshData& to) {
  const std::size_t nt = to.triangles();
  corners_.reserve(3 * nt);
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  double extent_sum = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    glm::dvec3 tlo(std::numeric_limits<double>::max()), thi(-std::numeric_limits<double>::max());
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 v(
          glm::make_vec3(to.vertices[to.indices[3 * t + static_cast<std::size_t>(k)]].position));
      corners_.push_back(v);
      tlo = glm::min(tlo, v);
      thi = glm::max(thi, v);
    }
    lo = glm::min(lo, tlo);
    hi = glm::max(hi, thi);
    const glm::dvec3 e = thi - tlo;
    extent_sum += std::max({e.x, e.y, e.z});
  }
  stamp_.assign(nt, 0);
  if (nt == 0) return;
  // Cells about the size of a typical triangle, at most 128 a side: a few triangles per cell.
  const glm::dvec3 size = hi - lo;
  const double largest = std::max({size.x, size.y, size.z, 1e-9});
  cell_ = std::max({extent_sum / static_cast<double>(nt), largest / 128.0, 1e-9});
  origin_ = lo;
  for (int a = 0; a < 3; ++a) n_[a] = math::ceil_to_int(size[a] / cell_, 1, 1 << 20);
  const std::size_t cells =
      static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]);
  // Two passes (count, then fill) into one array, counting-sort style.
  start_.assign(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
      items_.resize(start_[cells]);
      fill.assign(start_.begin(), start_.end() - 1);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      const glm::dvec3 tlo = glm::min(glm::min(corners_[3 * t], corners_[3 * t + 1]), corners_[3 * t + 2]);
      const glm::dvec3 thi = glm::max(glm::max(corners_[3 * t], corners_[3 * t + 1]), corners_[3 * t + 2]);
      for (int k = cell_coord(tlo.z, 2); k <= cell_coord(thi.z, 2); ++k)
        for (int j = cell_coord(tlo.y, 1); j <= cell_coord(thi.y, 1); ++j)
          for (int i = cell_coord(tlo.x, 0); i <= cell_coord(thi.x, 0); ++i) {
            const std::size_t c = cell_index(i, j, k);
            if (pass == 0) {
              ++start_[c + 1];
            } else {
              items_[fill[c]++] = static_cast<std::uint32_t>(t);
            }
          }
    }
  }
}

int SurfaceDistance::cell_coord(double x, int axis) const {
  return math::floor_to_int((x - origin_[axis]) / cell_, 0, n_[axis] - 1);
}

double SurfaceDistance::distance(const glm::dvec3& p) const {
  if (corners_.empty()) return std::numeric_limits<double>::infinity();
  if (++query_ == 0) {  // the stamp wrapped: forget every old one
    std::fill(stamp_.begin(), stamp_.end(), 0);
    query_ = 1;
  }
  const int home[3] = {cell_coord(p.x, 0), cell_coord(p.y, 1), cell_coord(p.z, 2)};
  double best2 = std::numeric_limits<double>::infinity();
  const int max_ring = std::max({n_[0], n_[1], n_[2]});
  for (int r = 0; r <= max_ring; ++r) {
    // The cells at Chebyshev distance r from home; every cell farther out is at least r·cell away.
    for (int k = home[2] - r; k <= home[2] + r; ++k) {
      if (k < 0 || k >= n_[2]) continue;
      for (int j = home[1] - r; j <= home[1] + r; ++j) {
        if (j < 0 || j >= n_[1]) continue;
        const bool shell = std::abs(k - home[2]) == r || std::abs(j - home[1]) == r;
        for (int i = home[0] - r; i <= home[0] + r; i += (shell || r == 0) ? 1 : 2 * r) {
          if (i < 0 || i >= n_[0]) continue;
          const std::size_t c = cell_index(i, j, k);
          for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q) {
            const std::uint32_t t = items_[q];
            if (stamp_[t] == query_) continue;
            stamp_[t] = query_;
            const glm::dvec3 d =
                p - closest_point_on_triangle(p, corners_[3 * t], corners_[3 * t + 1], corners_[3 * t + 2]);
            best2 = std::min(best2, glm::dot(d, d));
          }
        }
      }
    }
    const double reach = static_cast<double>(r) * cell_;
    if (best2 <= reach * reach) break;
  }
  return std::sqrt(best2);
}

namespace {
double one_sided_deviation(const MeshData& from, const SurfaceDistance& to) {
  double worst = 0.0;
  for (const gfx::Vertex& v : from.vertices)
    worst = std::max(worst, to.distance(glm::dvec3(glm::make_vec3(v.position))));
  for (std::size_t t = 0; t + 2 < from.indices.size(); t += 3) {
    const glm::dvec3 a(glm::make_vec3(from.vertices[from.indices[t]].position));
    const glm::dvec3 b(glm::make_vec3(from.vertices[from.indices[t + 1]].position));
    const glm::dvec3 c(glm::make_vec3(from.vertices[from.indices[t + 2]].position));
    for (const glm::dvec3& q : {0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a), (a + b + c) / 3.0})
      worst = std::max(worst, to.distance(q));
  }
  return worst;
}
}  // namespace

double surface_deviation(const MeshData& a, const SurfaceDistance& to_a, const MeshData& b) {
  if (a.triangles() == 0 || b.triangles() == 0) return std::numeric_limits<double>::infinity();
  return std::max(one_sided_deviation(a, SurfaceDistance(b)), one_sided_deviation(b, to_a));
}

double surface_deviation(const MeshData& a, const MeshData& b) {
  return surface_deviation(a, SurfaceDistance(a), b);
}

Status build_lod_chain(const MeshData& source, const LodOptions& options, LodChain& out) {
  out.levels.clear();
  if (source.indices.empty() || source.indices.size() % 3 != 0)
    return Status(Errc::bad_value, "build_lod_chain: the source mesh has no whole triangles");
  out.levels.push_back(source);
  out.error_m.assign(1, 0.0f);
  const SurfaceDistance to_source(source);  // every level is measured against it
  const MeshData welded = weld(source, options.weld_epsilon);
  for (float ratio : options.ratios) {
    if (!(ratio > 0.0f && ratio < 1.0f)) {
      return Status(Errc::bad_value,
                    "build_lod_chain: LOD ratio " + std::to_string(ratio) + " is not in (0, 1)");
    }
    OmMesh om;
    om.request_vertex_texcoords2D();
    std::vector<OmMesh::VertexHandle> vh(welded.vertices.size());
    for (std::size_t i = 0; i < welded.vertices.size(); ++i) {
      const float* p = welded.vertices[i].position;
      vh[i] = om.add_vertex(OmMesh::Point(p[0], p[1], p[2]));
      om.set_texcoord2D(vh[i], OmMesh::TexCoord2D(welded.vertices[i].uv[0], welded.vertices[i].uv[1]));
    }
    for (std::size_t t = 0; t + 2 < welded.indices.size(); t += 3) {
      // Faces that would make the mesh non-manifold are refused by OpenMesh (invalid handle) and skipped.
      om.add_face(vh[welded.indices[t]], vh[welded.indices[t + 1]], vh[welded.indices[t + 2]]);
    }
    om.request_vertex_status();
    om.request_edge_status();
    om.request_face_status();
    // Boundary vertices stay where they are: a model's parts (paint, glass, tyre, rim) meet along their
    // boundaries, and each part is decimated alone, so a boundary that moved would open a crack.
    for (const auto v : om.vertices()) {
      if (om.is_boundary(v)) om.status(v).set_locked(true);
    }
    OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
    OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).unset_max_err();
    if (!decimater.initialize())
      return Status(Errc::bad_value, "build_lod_chain: the OpenMesh decimater failed to initialise");
    const auto target =
        static_cast<std::size_t>(std::max(4.0, std::round(ratio * static_cast<double>(source.triangles()))));
    decimater.decimate_to_faces(0, target);
    om.garbage_collection();
    MeshData level;
    level.vertices.reserve(om.n_vertices());
    for (const auto v : om.vertices()) {
      const OmMesh::Point p = om.point(v);
      const OmMesh::TexCoord2D uv = om.texcoord2D(v);
      level.vertices.push_back(gfx::Vertex{{p[0], p[1], p[2]}, {0, 1, 0}, {uv[0], uv[1]}});
    }
    for (const auto f : om.faces()) {
      for (const auto v : om.fv_range(f)) level.indices.push_back(static_cast<std::uint32_t>(v.idx()));
    }
    if (level.indices.empty()) {
      return Status(Errc::bad_value,
                    "build_lod_chain: decimation to " + std::to_string(ratio) + " left no triangles");
    }
    const auto deviation = static_cast<float>(surface_deviation(source, to_source, level));
    out.error_m.push_back(std::max(out.error_m.back(), deviation));
    out.levels.push_back(with_crease_normals(level, options.crease_deg));
  }
  return Status::ok();
}

Status lod_chain_cached(const MeshData& source, const LodOptions& options,
                        const std::filesystem::path& cache_dir, LodChain& out, bool& from_cache) {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.lod",
                static_cast<unsigned long long>(cache_key(source, options)));
  const std::filesystem::path file = cache_dir / name;
  if (read_cache(file, out) && out.levels.size() == options.ratios.size() + 1 &&
      out.error_m.size() == out.levels.size()) {
    from_cache = true;
    return Status::ok();
  }
  from_cache = false;
  if (Status st = build_lod_chain(source, options, out); !st) return st;
  write_cache(file, out);  // best effort: an unwritable cache only costs the rebuild next time
  return Status::ok();
}

std::uint32_t LodSelector::select(std::uint32_t current, float diameter_px) const {
  const auto levels = static_cast<std::uint32_t>(thresholds_px.size() + 1);
  std::uint32_t l = std::min(current, levels - 1);
  // Coarser while smaller than the current level's lower threshold (less the hysteresis band).
  while (l + 1 < levels && diameter_px < thresholds_px[l] * (1.0f - hysteresis)) ++l;
  // Finer while larger than the next finer level's threshold (plus the band).
  while (l > 0 && diameter_px > thresholds_px[l - 1] * (1.0f + hysteresis)) --l;
  return l;
}

std::uint32_t LodSelector::select_by_error(std::uint32_t current, std::span<const float> error_px) const {
  if (error_px.empty()) return 0;
  const auto levels = static_cast<std::uint32_t>(error_px.size());
  std::uint32_t l = std::min(current, levels - 1);
  // Finer while the current level's error is above the tolerance (plus the band)...
  while (l > 0 && error_px[l] > tolerance_px * (1.0f + hysteresis)) --l;
  // ...and coarser while the next level's error is below it (less the band).
  while (l + 1 < levels && error_px[l + 1] < tolerance_px * (1.0f - hysteresis)) ++l;
  return l;
}

float projected_diameter_px(float radius_m, float distance_m, float fov_y_rad, int height_px) {
  if (distance_m <= radius_m) return 1e9f;  // the camera is inside the bounding sphere
  return 2.0f * radius_m / distance_m * (0.5f * static_cast<float>(height_px)) / std::tan(0.5f * fov_y_rad);
}

}  // namespace cw::assets
