#include "clearway/road/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <limits>

#include "clearway/road/locator.hpp"
#include "clearway/math/to_int.hpp"
#include "clearway/road/query.hpp"

namespace cw::road {

namespace {

// A 32-bit integer hash of a lattice point (the finaliser of MurmurHash3, applied to a mix of the
// coordinates and the seed).
std::uint32_t hash(std::int64_t i, std::int64_t j, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^
                    (static_cast<std::uint64_t>(seed) << 32 | seed);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return static_cast<std::uint32_t>(h);
}

double lattice(std::int64_t i, std::int64_t j, std::uint32_t seed) {
  return static_cast<double>(hash(i, j, seed)) / 2147483647.5 - 1.0;
}

// Perlin's quintic fade 6t⁵ − 15t⁴ + 10t³: zero first and second derivatives at 0 and 1.
double fade(double t) {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

double value_noise(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed);
  const double c = lattice(i, j + 1, seed), d = lattice(i + 1, j + 1, seed);
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

double fbm(double x, double y, std::uint32_t seed, int octaves) {
  double sum = 0, amp = 1, norm = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(x * f, y * f, seed + static_cast<std::uint32_t>(o) * 7919u);
    norm += amp;
    amp *= 0.5;
    f *= 2.0;
  }
  return norm > 0 ? sum / norm : 0.0;
}

Heightfield build_heightfield(const RoadNetwork& net, const TerrainOptions& o) {
  Heightfield hf;
  // Road samples every ~25 m: the bounding box and the base level.
  struct Sample {
    double x, y, z;
  };
  std::vector<Sample> samples;
  double bx0 = std::numeric_limits<double>::max(), by0 = bx0, bx1 = -bx0, by1 = -bx0;
  for (const Road& r : net.roads) {
    const int n = math::ceil_to_int(r.length / 25.0, 1, 100000);
    for (int i = 0; i <= n; ++i) {
      const double s = r.length * i / n;
      const RefPoint p = reference_at(r, s);
      samples.push_back({p.x, p.y, r.elevation.eval(s)});
      bx0 = std::min(bx0, p.x);
      by0 = std::min(by0, p.y);
      bx1 = std::max(bx1, p.x);
      by1 = std::max(by1, p.y);
    }
  }
  if (samples.empty()) return hf;
  bx0 -= o.margin;
  by0 -= o.margin;
  bx1 += o.margin;
  by1 += o.margin;
  double spacing = std::max(o.spacing, 0.5);
  const double area = (bx1 - bx0) * (by1 - by0);
  if (area / (spacing * spacing) > static_cast<double>(o.max_points))
    spacing = std::sqrt(area / static_cast<double>(o.max_points));
  hf.spacing = spacing;
  hf.x0 = bx0;
  hf.y0 = by0;
  hf.nx = math::ceil_to_int((bx1 - bx0) / spacing, 0, 1 << 24) + 1;
  hf.ny = math::ceil_to_int((by1 - by0) / spacing, 0, 1 << 24) + 1;
  hf.height.assign(static_cast<std::size_t>(hf.nx) * static_cast<std::size_t>(hf.ny), 0.0f);

  // The base level on a coarse grid (64 m), by inverse-distance weighting (power 2) of the road samples.
  // At most ~20,000 coarse points, which bounds the weighting work (points × 4,000 samples).
  const double coarse = std::max({64.0, spacing, std::sqrt(area / 2e4)});
  const int cx = math::ceil_to_int((bx1 - bx0) / coarse, 0, 1 << 24) + 1;
  const int cy = math::ceil_to_int((by1 - by0) / coarse, 0, 1 << 24) + 1;
  std::vector<double> base(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cy));
  const std::size_t stride = std::max<std::size_t>(1, samples.size() / 4000);  // bounds the work
  for (int j = 0; j < cy; ++j) {
    for (int i = 0; i < cx; ++i) {
      const double x = bx0 + i * coarse, y = by0 + j * coarse;
      double wsum = 0, zsum = 0;
      for (std::size_t k = 0; k < samples.size(); k += stride) {
        const double d2 =
            (samples[k].x - x) * (samples[k].x - x) + (samples[k].y - y) * (samples[k].y - y) + 100.0;
        const double w = 1.0 / d2;
        wsum += w;
        zsum += w * samples[k].z;
      }
      base[static_cast<std::size_t>(j) * cx + i] = zsum / wsum;
    }
  }
  auto base_at = [&](double x, double y) {
    const double fx = std::clamp((x - bx0) / coarse, 0.0, cx - 1.0),
                 fy = std::clamp((y - by0) / coarse, 0.0, cy - 1.0);
    const int i = std::min(static_cast<int>(fx), cx - 2 < 0 ? 0 : cx - 2),
              j = std::min(static_cast<int>(fy), cy - 2 < 0 ? 0 : cy - 2);
    const int i1 = std::min(i + 1, cx - 1), j1 = std::min(j + 1, cy - 1);
    const double u = fx - i, v = fy - j;
    auto b = [&](int a, int c) { return base[static_cast<std::size_t>(c) * cx + a]; };
    return (b(i, j) * (1 - u) + b(i1, j) * u) * (1 - v) + (b(i, j1) * (1 - u) + b(i1, j1) * u) * v;
  };

  const double flat = o.flat > 0 ? o.flat : spacing + 1.0;
  const RoadLocator near(net, 2.0, flat + o.blend);
  for (int j = 0; j < hf.ny; ++j) {
    for (int i = 0; i < hf.nx; ++i) {
      const double x = bx0 + i * spacing, y = by0 + j * spacing;
      double h = base_at(x, y) + o.amplitude * fbm(x / o.wavelength, y / o.wavelength, o.seed);
      RoadCoord c;
      if (near.project(x, y, c)) {
        const Road& r = net.roads[static_cast<std::size_t>(c.road)];
        double t_min = 0, t_max = 0;
        road_extent(r, c.s, t_min, t_max);
        const double z_road = pose_at(r, c.s, std::clamp(c.t, t_min, t_max)).position.z - o.sink;
        const double w = smoothstep(flat, flat + o.blend, c.outside);
        h = z_road + (h - z_road) * w;
      }
      hf.height[static_cast<std::size_t>(j) * hf.nx + i] = static_cast<float>(h);
    }
  }
  return hf;
}

namespace {

// Grid point (i, j): its engine-frame position, and its normal from central differences (one-sided at
// the field's edge).
glm::dvec3 grid_position(const Heightfield& f, int i, int j) {
  return to_engine({f.x0 + i * f.spacing, f.y0 + j * f.spacing, f.at(i, j)});
}

glm::vec3 grid_normal(const Heightfield& f, int i, int j) {
  const double dzdx = (f.at(std::min(i + 1, f.nx - 1), j) - f.at(std::max(i - 1, 0), j)) /
                      (f.spacing * (std::min(i + 1, f.nx - 1) - std::max(i - 1, 0)));
  const double dzdy = (f.at(i, std::min(j + 1, f.ny - 1)) - f.at(i, std::max(j - 1, 0))) /
                      (f.spacing * (std::min(j + 1, f.ny - 1) - std::max(j - 1, 0)));
  return glm::vec3(to_engine(glm::normalize(glm::dvec3(-dzdx, -dzdy, 1.0))));
}

// Texture coordinates: one repeat per `texture_scale` m of inertial x and y.
glm::vec2 grid_uv(const Heightfield& f, const TerrainOptions& o, int i, int j) {
  return {static_cast<float>((f.x0 + i * f.spacing) / o.texture_scale),
          static_cast<float>((f.y0 + j * f.spacing) / o.texture_scale)};
}

}  // namespace

WorldMesh terrain_mesh(const Heightfield& f, const TerrainOptions& o) {
  WorldMesh m;
  if (f.nx < 2 || f.ny < 2) return m;
  m.positions.reserve(static_cast<std::size_t>(f.nx) * f.ny);
  m.vertices.reserve(static_cast<std::size_t>(f.nx) * f.ny);
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) {
      const glm::vec2 uv = grid_uv(f, o, i, j);
      m.add_vertex(grid_position(f, i, j), grid_normal(f, i, j), uv.x, uv.y);
    }
  }
  for (int j = 0; j + 1 < f.ny; ++j) {
    for (int i = 0; i + 1 < f.nx; ++i) {
      const auto a = static_cast<std::uint32_t>(j * f.nx + i);
      const auto b = a + 1, c = a + static_cast<std::uint32_t>(f.nx), d = c + 1;
      // (x, y) counter-clockwise seen from +z: a → b → d, a → d → c.
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  }
  return m;
}

namespace {

// One tile's block of the grid: points i0..i1 by j0..j1 (inclusive).
struct Block {
  int i0, i1, j0, j1;
};

// The largest |fine − coarse| height over the block's grid points, for the level that keeps every k-th
// point. The coarse cell (a, b, c, d) = (i, j), (i + k, j), (i, j + k), (i + k, j + k) is split along
// a–d like the fine cells, so on the triangle a–b–d (u ≥ v) the coarse height is
// h_a + u (h_b − h_a) + v (h_d − h_b), and on a–d–c it is h_a + v (h_c − h_a) + u (h_d − h_c).
double level_deviation(const Heightfield& f, const Block& b, int k) {
  double worst = 0.0;
  for (int j = b.j0; j <= b.j1; ++j) {
    const int cj = std::min((j - b.j0) / k, (b.j1 - b.j0) / k - 1);
    const int ja = b.j0 + cj * k;
    const double v = static_cast<double>(j - ja) / k;
    for (int i = b.i0; i <= b.i1; ++i) {
      const int ci = std::min((i - b.i0) / k, (b.i1 - b.i0) / k - 1);
      const int ia = b.i0 + ci * k;
      const double u = static_cast<double>(i - ia) / k;
      const double ha = f.at(ia, ja), hb = f.at(ia + k, ja), hc = f.at(ia, ja + k), hd = f.at(ia + k, ja + k);
      const double coarse = u >= v ? ha + u * (hb - ha) + v * (hd - hb) : ha + v * (hc - ha) + u * (hd - hc);
      worst = std::max(worst, std::abs(f.at(i, j) - coarse));
    }
  }
  return worst;
}

// The block at step k as a mesh relative to `origin`, with skirts on the sides in `skirt` (west, east,
// south, north in grid terms: i = i0, i = i1, j = j0, j = j1).
assets::MeshData level_mesh(const Heightfield& f, const TerrainOptions& o, const Block& b, int k,
                            const glm::dvec3& origin, const bool skirt[4], math::Aabb& bounds) {
  assets::MeshData m;
  const int ni = (b.i1 - b.i0) / k + 1, nj = (b.j1 - b.j0) / k + 1;
  for (int bj = 0; bj < nj; ++bj) {
    for (int bi = 0; bi < ni; ++bi) {
      const int i = b.i0 + bi * k, j = b.j0 + bj * k;
      const glm::dvec3 p = grid_position(f, i, j), local = p - origin;
      const glm::vec3 n = grid_normal(f, i, j);
      const glm::vec2 uv = grid_uv(f, o, i, j);
      m.vertices.push_back(
          gfx::Vertex{{static_cast<float>(local.x), static_cast<float>(local.y), static_cast<float>(local.z)},
                      {n.x, n.y, n.z},
                      {uv.x, uv.y}});
      bounds.grow(glm::vec3(p));
    }
  }
  for (int bj = 0; bj + 1 < nj; ++bj) {
    for (int bi = 0; bi + 1 < ni; ++bi) {
      const auto a = static_cast<std::uint32_t>(bj * ni + bi);
      const auto bb = a + 1, c = a + static_cast<std::uint32_t>(ni), d = c + 1;
      m.indices.insert(m.indices.end(), {a, bb, d, a, d, c});  // as in terrain_mesh
    }
  }
  // Skirts. A side's top is its row of level vertices; its bottom is two vertices below the side's ends,
  // 5 cm under the lowest fine grid point of the side, joined to the top by two fans and one middle
  // triangle. Every level of this tile and of its neighbour draws the shared side as a polyline through
  // some of those fine points, so no edge dips below that bottom, and the skirt of whichever edge is
  // higher closes the gap. Triangles are wound so that their front faces the outside of the tile.
  for (int side = 0; side < 4; ++side) {
    if (!skirt[side]) continue;
    std::vector<std::uint32_t> top;
    const bool along_i = side >= 2;  // south and north run along i
    const int n = along_i ? ni : nj;
    for (int t = 0; t < n; ++t) {
      const int bi = along_i ? t : (side == 0 ? 0 : ni - 1);
      const int bj = along_i ? (side == 2 ? 0 : nj - 1) : t;
      top.push_back(static_cast<std::uint32_t>(bj * ni + bi));
    }
    double lowest = 1e30;
    for (int t = along_i ? b.i0 : b.j0; t <= (along_i ? b.i1 : b.j1); ++t) {
      const int i = along_i ? t : (side == 0 ? b.i0 : b.i1), j = along_i ? (side == 2 ? b.j0 : b.j1) : t;
      lowest = std::min(lowest, grid_position(f, i, j).y - origin.y);
    }
    const glm::dvec3 outward = side == 0   ? to_engine({-1, 0, 0})
                               : side == 1 ? to_engine({1, 0, 0})
                               : side == 2 ? to_engine({0, -1, 0})
                                           : to_engine({0, 1, 0});
    auto below = [&](std::uint32_t t) {
      gfx::Vertex v = m.vertices[t];
      v.position[1] = static_cast<float>(lowest - 0.05);
      m.vertices.push_back(v);
      bounds.grow(glm::vec3(origin) + glm::vec3(v.position[0], v.position[1], v.position[2]));
      return static_cast<std::uint32_t>(m.vertices.size() - 1);
    };
    const std::uint32_t b0 = below(top.front()), b1 = below(top.back());
    auto tri = [&](std::uint32_t p, std::uint32_t q, std::uint32_t r) {
      const auto pos = [&](std::uint32_t v) {
        return glm::dvec3(m.vertices[v].position[0], m.vertices[v].position[1], m.vertices[v].position[2]);
      };
      const glm::dvec3 normal = glm::cross(pos(q) - pos(p), pos(r) - pos(p));
      if (glm::dot(normal, outward) >= 0.0) {
        m.indices.insert(m.indices.end(), {p, q, r});
      } else {
        m.indices.insert(m.indices.end(), {p, r, q});
      }
    };
    const std::size_t mid = (top.size() - 1) / 2;
    for (std::size_t t = 0; t + 1 < top.size(); ++t) tri(top[t], top[t + 1], t < mid ? b0 : b1);
    tri(top[mid], b1, b0);
  }
  return m;
}

}  // namespace

void terrain_tiles(const Heightfield& f, const TerrainOptions& o, double tile_size, int levels,
                   std::vector<Tile>& out) {
  if (f.nx < 2 || f.ny < 2 || !(tile_size > 0)) return;
  const int cells = math::clamp_to_int(std::round(tile_size / f.spacing), 1, 1 << 24);
  const int bx = (f.nx - 2) / cells + 1, by = (f.ny - 2) / cells + 1;  // blocks along i and j
  auto block = [&](int p, int q) {
    return Block{p * cells, std::min((p + 1) * cells, f.nx - 1), q * cells,
                 std::min((q + 1) * cells, f.ny - 1)};
  };
  for (int q = 0; q < by; ++q) {
    for (int p = 0; p < bx; ++p) {
      const Block b = block(p, q);
      // Steps 2^l that divide both of the block's cell counts, up to `levels`, and their deviations.
      std::vector<double> d{0.0};
      for (int l = 1, k = 2; l <= levels && (b.i1 - b.i0) % k == 0 && (b.j1 - b.j0) % k == 0; ++l, k *= 2)
        d.push_back(std::max(d.back(), level_deviation(f, b, k)));
      Tile tile;
      tile.kind = TileKind::terrain;
      const glm::dvec3 lo = grid_position(f, b.i0, b.j0), hi = grid_position(f, b.i1, b.j1);
      tile.origin = {0.5 * (lo.x + hi.x), 0.0, 0.5 * (lo.z + hi.z)};
      tile.ix = math::floor_to_int(tile.origin.x / tile_size, -(1 << 30), 1 << 30);
      tile.iz = math::floor_to_int(tile.origin.z / tile_size, -(1 << 30), 1 << 30);
      const bool skirt[4] = {p > 0, p + 1 < bx, q > 0, q + 1 < by};
      for (std::size_t l = 0; l < d.size(); ++l) {
        assets::MeshData m = level_mesh(f, o, b, 1 << l, tile.origin, skirt, tile.bounds);
        if (l == 0) {
          tile.mesh = std::move(m);
        } else {
          tile.coarser.push_back(std::move(m));
          tile.coarser_error_m.push_back(static_cast<float>(d[l]));
        }
      }
      out.push_back(std::move(tile));
    }
  }
}

}  // namespace cw::road
