#include "road/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "road/locator.hpp"
#include "road/query.hpp"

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
    const int n = std::clamp(static_cast<int>(std::ceil(r.length / 25.0)), 1, 100000);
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
  hf.nx = static_cast<int>(std::ceil((bx1 - bx0) / spacing)) + 1;
  hf.ny = static_cast<int>(std::ceil((by1 - by0) / spacing)) + 1;
  hf.height.assign(static_cast<std::size_t>(hf.nx) * static_cast<std::size_t>(hf.ny), 0.0f);

  // The base level on a coarse grid (64 m), by inverse-distance weighting (power 2) of the road samples.
  // At most ~20,000 coarse points, which bounds the weighting work (points × 4,000 samples).
  const double coarse = std::max({64.0, spacing, std::sqrt(area / 2e4)});
  const int cx = static_cast<int>(std::ceil((bx1 - bx0) / coarse)) + 1;
  const int cy = static_cast<int>(std::ceil((by1 - by0) / coarse)) + 1;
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

WorldMesh terrain_mesh(const Heightfield& f, const TerrainOptions& o) {
  WorldMesh m;
  if (f.nx < 2 || f.ny < 2) return m;
  m.positions.reserve(static_cast<std::size_t>(f.nx) * f.ny);
  m.vertices.reserve(static_cast<std::size_t>(f.nx) * f.ny);
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) {
      const double x = f.x0 + i * f.spacing, y = f.y0 + j * f.spacing;
      const double dzdx = (f.at(std::min(i + 1, f.nx - 1), j) - f.at(std::max(i - 1, 0), j)) /
                          (f.spacing * (std::min(i + 1, f.nx - 1) - std::max(i - 1, 0)));
      const double dzdy = (f.at(i, std::min(j + 1, f.ny - 1)) - f.at(i, std::max(j - 1, 0))) /
                          (f.spacing * (std::min(j + 1, f.ny - 1) - std::max(j - 1, 0)));
      const glm::dvec3 n = glm::normalize(glm::dvec3(-dzdx, -dzdy, 1.0));
      m.add_vertex(to_engine({x, y, f.at(i, j)}), glm::vec3(to_engine(n)),
                   static_cast<float>(x / o.texture_scale), static_cast<float>(y / o.texture_scale));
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

}  // namespace cw::road
