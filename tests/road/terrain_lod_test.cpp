// Terrain tiles with geomipmapped levels of detail and skirts (road/terrain.hpp, terrain_tiles), on
// random rough heightfields. References, computed from the emitted meshes only:
//   - a surface's height at (x, z) is found by casting a vertical ray against its triangles (skirts are
//     vertical, so they never answer);
//   - a level's deviation must bound |fine − coarse| at dense random points of the tile (so the claim
//     that the maximum lies at the fine grid points holds), and must equal the maximum over those grid
//     points (so it is not loose);
//   - along every border between two tiles, for every pair of their levels, the skirt of the higher edge
//     must cover the whole vertical gap down to the lower edge, and face out of its tile.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <tuple>
#include <glm/geometric.hpp>

#include "clearway/road/terrain.hpp"

using namespace cw::road;

namespace {

// A heightfield of smooth swells plus uniform noise of ±`rough` m per point: the noise makes deviations
// large and irregular, so a wrong interpolation or a missed maximum shows.
Heightfield random_field(std::uint32_t seed, int nx, int ny, double spacing, double rough) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Heightfield f;
  f.x0 = -37.0;
  f.y0 = 11.0;
  f.spacing = spacing;
  f.nx = nx;
  f.ny = ny;
  const double a = 3.0 * u(rng), b = 0.05 + 0.02 * u(rng), c = 0.07 + 0.02 * u(rng);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i)
      f.height.push_back(
          static_cast<float>(a * std::sin(b * i * spacing) * std::cos(c * j * spacing) + rough * u(rng)));
  }
  return f;
}

glm::dvec3 world(const Tile& t, const cw::gfx::Vertex& v) {
  return t.origin + glm::dvec3(v.position[0], v.position[1], v.position[2]);
}

// The world-space corners of triangle `k` (its first index at m.indices[k]).
std::array<glm::dvec3, 3> corners(const Tile& t, const cw::assets::MeshData& m, std::size_t k) {
  return {world(t, m.vertices[m.indices[k]]), world(t, m.vertices[m.indices[k + 1]]),
          world(t, m.vertices[m.indices[k + 2]])};
}

// Level 0's triangles that are not vertical, i.e. not skirts.
std::size_t surface_triangles(const Tile& t) {
  std::size_t n = 0;
  for (std::size_t k = 0; k + 2 < t.mesh.indices.size(); k += 3) {
    const auto [p, q, r] = corners(t, t.mesh, k);
    if (std::abs(glm::cross(q - p, r - p).y) > 1e-9) ++n;
  }
  return n;
}

// Height of the mesh's surface above (x, z), by a vertical ray against every non-vertical triangle.
std::optional<double> height_at(const Tile& t, const cw::assets::MeshData& m, double x, double z) {
  for (std::size_t k = 0; k + 2 < m.indices.size(); k += 3) {
    const auto [a, b, c] = corners(t, m, k);
    const double det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    if (std::abs(det) < 1e-9) continue;  // vertical: a skirt
    const double s = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / det;
    const double r = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / det;
    if (s < -1e-9 || r < -1e-9 || s + r > 1.0 + 1e-9) continue;
    return a.y + s * (b.y - a.y) + r * (c.y - a.y);
  }
  return std::nullopt;
}

const cw::assets::MeshData& level(const Tile& t, std::size_t l) {
  return l == 0 ? t.mesh : t.coarser[l - 1];
}

// The tile's grid extent in x and z (engine frame), from level 0's surface vertices.
void extent(const Tile& t, double& x0, double& x1, double& z0, double& z1) {
  x0 = z0 = 1e30;
  x1 = z1 = -1e30;
  for (const auto& v : t.mesh.vertices) {
    const glm::dvec3 p = world(t, v);
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    z0 = std::min(z0, p.z);
    z1 = std::max(z1, p.z);
  }
}

std::vector<Tile> tiles_of(const Heightfield& f, double tile_size) {
  std::vector<Tile> tiles;
  terrain_tiles(f, TerrainOptions{}, tile_size, 3, tiles);
  return tiles;
}

}  // namespace

TEST(TerrainLod, deviation_bounds_the_height_difference_everywhere_and_is_attained_at_grid_points) {
  int checked = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    // 36 × 28 cells of 2 m in 16-cell tiles: full tiles get steps 2, 4 and 8, the 4-cell edge tiles only
    // 2 and 4, so the divisibility rule is exercised too.
    const Heightfield f = random_field(seed, 37, 29, 2.0, 0.6);
    const std::vector<Tile> tiles = tiles_of(f, 32.0);
    ASSERT_EQ(tiles.size(), 3u * 2u);
    std::mt19937 rng(seed * 977);
    for (const Tile& t : tiles) {
      ASSERT_EQ(t.kind, TileKind::terrain);
      ASSERT_EQ(t.coarser.size(), t.coarser_error_m.size());
      double x0, x1, z0, z1;
      extent(t, x0, x1, z0, z1);
      const int cells_x = static_cast<int>(std::lround((x1 - x0) / f.spacing));
      const int cells_z = static_cast<int>(std::lround((z1 - z0) / f.spacing));
      std::size_t expected_levels = 0;
      for (int k = 2; k <= 8 && cells_x % k == 0 && cells_z % k == 0; k *= 2) ++expected_levels;
      EXPECT_EQ(t.coarser.size(), expected_levels) << cells_x << " × " << cells_z << " cells";
      double at_points = 0.0;  // max over levels ≤ l: the reported errors are non-decreasing
      for (std::size_t l = 1; l <= t.coarser.size(); ++l) {
        const float reported = t.coarser_error_m[l - 1];
        if (l > 1) {
          EXPECT_GE(reported, t.coarser_error_m[l - 2]);
        }
        EXPECT_LT(level(t, l).triangles(), level(t, l - 1).triangles());
        // At the fine grid points.
        for (const auto& v : t.mesh.vertices) {
          const glm::dvec3 p = world(t, v);
          const auto fine = height_at(t, t.mesh, p.x, p.z), coarse = height_at(t, level(t, l), p.x, p.z);
          ASSERT_TRUE(fine && coarse);
          at_points = std::max(at_points, std::abs(*fine - *coarse));
        }
        EXPECT_NEAR(reported, at_points, 1e-3) << "seed " << seed << " level " << l;
        // Anywhere in the tile.
        std::uniform_real_distribution<double> ux(x0, x1), uz(z0, z1);
        for (int k = 0; k < 300; ++k) {
          const double x = ux(rng), z = uz(rng);
          const auto fine = height_at(t, t.mesh, x, z), coarse = height_at(t, level(t, l), x, z);
          ASSERT_TRUE(fine && coarse) << x << ", " << z;
          EXPECT_LE(std::abs(*fine - *coarse), reported + 1e-3) << "seed " << seed << " level " << l;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(TerrainLod, skirts_close_the_gap_between_neighbours_at_any_two_levels_and_face_out) {
  const Heightfield f = random_field(42, 49, 49, 2.0, 0.8);
  const std::vector<Tile> tiles = tiles_of(f, 32.0);  // 3 × 3 tiles of 16 cells
  ASSERT_EQ(tiles.size(), 9u);
  int borders = 0;
  for (const Tile& a : tiles) {
    for (const Tile& b : tiles) {
      double ax0, ax1, az0, az1, bx0, bx1, bz0, bz1;
      extent(a, ax0, ax1, az0, az1);
      extent(b, bx0, bx1, bz0, bz1);
      // b lies east (+x) of a, sharing the line x = ax1; or south (+z), sharing z = az1.
      const bool east = std::abs(ax1 - bx0) < 1e-6 && std::abs(az0 - bz0) < 1e-6;
      const bool south = std::abs(az1 - bz0) < 1e-6 && std::abs(ax0 - bx0) < 1e-6;
      if (!east && !south) continue;
      ++borders;
      const double line = east ? ax1 : az1, from = east ? az0 : ax0, to = east ? az1 : ax1;
      for (std::size_t la = 0; la <= a.coarser.size(); ++la) {
        for (std::size_t lb = 0; lb <= b.coarser.size(); ++lb) {
          const cw::assets::MeshData &ma = level(a, la), &mb = level(b, lb);
          for (int s = 0; s <= 64; ++s) {
            const double along = from + (to - from) * s / 64.0;
            // Each surface's edge height, just inside its own tile.
            const double xa = east ? line - 1e-4 : along, za = east ? along : line - 1e-4;
            const double xb = east ? line + 1e-4 : along, zb = east ? along : line + 1e-4;
            const auto ha = height_at(a, ma, xa, za), hb = height_at(b, mb, xb, zb);
            ASSERT_TRUE(ha && hb);
            if (std::abs(*ha - *hb) < 1e-3) continue;
            // The higher edge's tile must have a skirt covering (along, y) for y down to the lower edge.
            const Tile& hi = *ha > *hb ? a : b;
            const cw::assets::MeshData& mh = *ha > *hb ? ma : mb;
            const double top = std::max(*ha, *hb), bottom = std::min(*ha, *hb);
            for (double y : {bottom + 1e-3, 0.5 * (top + bottom), top - 1e-3}) {
              bool covered = false;
              for (std::size_t k = 0; k + 2 < mh.indices.size() && !covered; k += 3) {
                const auto [p, q, r] = corners(hi, mh, k);
                auto on_line = [&](const glm::dvec3& v) {
                  return std::abs((east ? v.x : v.z) - line) < 1e-3;
                };
                if (!on_line(p) || !on_line(q) || !on_line(r)) continue;
                // 2-D point-in-triangle in the (along, y) plane of the border.
                auto u = [&](const glm::dvec3& v) { return east ? v.z : v.x; };
                const double det = (u(q) - u(p)) * (r.y - p.y) - (u(r) - u(p)) * (q.y - p.y);
                if (std::abs(det) < 1e-12) continue;
                const double s1 = ((along - u(p)) * (r.y - p.y) - (u(r) - u(p)) * (y - p.y)) / det;
                const double s2 = ((u(q) - u(p)) * (y - p.y) - (along - u(p)) * (q.y - p.y)) / det;
                covered = s1 >= -1e-6 && s2 >= -1e-6 && s1 + s2 <= 1.0 + 1e-6;
              }
              ASSERT_TRUE(covered) << (east ? "east" : "south") << " border at " << along << ", levels " << la
                                   << "/" << lb << ": gap at y = " << y << " between " << bottom << " and "
                                   << top;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(borders, 12);
  // Every skirt triangle (all three corners on the tile's border, vertical) faces out of its tile.
  for (const Tile& t : tiles) {
    double x0, x1, z0, z1;
    extent(t, x0, x1, z0, z1);
    const glm::dvec3 centre(0.5 * (x0 + x1), 0.0, 0.5 * (z0 + z1));
    for (std::size_t l = 0; l <= t.coarser.size(); ++l) {
      const cw::assets::MeshData& m = level(t, l);
      int skirts = 0;
      for (std::size_t k = 0; k + 2 < m.indices.size(); k += 3) {
        const auto [p, q, r] = corners(t, m, k);
        const glm::dvec3 n = glm::cross(q - p, r - p);
        if (std::abs(n.y) > 1e-9 * glm::length(n) || glm::length(n) < 1e-12) continue;  // not vertical
        ++skirts;
        const glm::dvec3 out = (p + q + r) / 3.0 - centre;
        EXPECT_GT(glm::dot(glm::dvec3(n.x, 0.0, n.z), glm::dvec3(out.x, 0.0, out.z)), 0.0);
      }
      EXPECT_GT(skirts, 0);
    }
  }
}

TEST(TerrainLod, tiles_cover_the_field_once_and_its_outer_edge_has_no_skirt) {
  const Heightfield f = random_field(7, 41, 23, 4.0, 0.3);
  const std::vector<Tile> tiles = tiles_of(f, 64.0);  // 16-cell tiles: 40 × 22 cells → 3 × 2 tiles
  ASSERT_EQ(tiles.size(), 6u);
  std::size_t surface = 0;
  const double lo_x = f.x0, hi_x = f.x0 + (f.nx - 1) * f.spacing;
  const double hi_z = -f.y0, lo_z = -(f.y0 + (f.ny - 1) * f.spacing);  // engine z = −inertial y
  for (const Tile& t : tiles) {
    surface += surface_triangles(t);
    // No level has a skirt on the field's outer edge: no triangle lies on one of its four lines.
    // (The skirts of inner sides end on it, so single vertices below the field there are expected.)
    for (std::size_t l = 0; l <= t.coarser.size(); ++l) {
      const cw::assets::MeshData& m = level(t, l);
      for (std::size_t k = 0; k + 2 < m.indices.size(); k += 3) {
        const auto [p, q, r] = corners(t, m, k);
        for (const auto& [axis, at] : {std::pair{0, lo_x}, {0, hi_x}, {2, lo_z}, {2, hi_z}}) {
          const bool on =
              std::abs(p[axis] - at) < 1e-3 && std::abs(q[axis] - at) < 1e-3 && std::abs(r[axis] - at) < 1e-3;
          EXPECT_FALSE(on) << "a skirt on the field's outer edge, level " << l;
        }
      }
    }
    EXPECT_FALSE(t.bounds.empty());
  }
  EXPECT_EQ(surface, 2u * (f.nx - 1) * (f.ny - 1));
}

TEST(TerrainLod, degenerate_fields_and_tile_sizes_still_cover_the_field) {
  for (const auto& [nx, ny, tile] :
       {std::tuple{2, 2, 64.0}, std::tuple{2, 5, 64.0}, std::tuple{9, 3, 1.0}, std::tuple{17, 17, 1000.0}}) {
    const Heightfield f = random_field(3, nx, ny, 4.0, 0.5);
    const std::vector<Tile> tiles = tiles_of(f, tile);
    std::size_t surface = 0;
    for (const Tile& t : tiles) {
      surface += surface_triangles(t);
      for (std::uint32_t i : t.mesh.indices) ASSERT_LT(i, t.mesh.vertices.size());
    }
    EXPECT_EQ(surface, 2u * static_cast<std::size_t>(nx - 1) * static_cast<std::size_t>(ny - 1))
        << nx << " × " << ny << " points, " << tile << " m tiles";
  }
  std::vector<Tile> none;
  terrain_tiles(Heightfield{}, TerrainOptions{}, 128.0, 3, none);  // an empty field makes no tiles
  EXPECT_TRUE(none.empty());
}
