// Terrain around the roads: a heightfield from seeded smooth noise, flattened to just below the road
// surface near the roads so the road sits on it, while hills beside and between roads still occlude.
//
// Height at a grid point (x, y inertial):
//   far  = base(x, y) + amplitude · fbm(x / wavelength, y / wavelength)
//   near = z of the nearest road surface point (t clamped to the road's lanes) − sink
//   h    = lerp(near, far, smoothstep(flat, flat + blend, d))
// where d is the horizontal distance outside the road's lanes and base is an inverse-distance-weighted
// average of the roads' heights (so terrain follows the roads' overall level). fbm is fractal value noise
// (octaves of lattice values hashed from the seed, quintic-smoothed: Perlin, "Improving Noise", 2002).
#pragma once

#include <cstdint>

#include "clearway/road/network.hpp"
#include "clearway/road/tiles.hpp"

namespace cw::road {

// Value noise in [−1, 1], smooth (C²) in x and y, deterministic in (x, y, seed).
double value_noise(double x, double y, std::uint32_t seed);
// Sum of `octaves` octaves of value noise, each at twice the frequency and half the amplitude; in [−1, 1].
double fbm(double x, double y, std::uint32_t seed, int octaves = 4);

struct TerrainOptions {
  std::uint32_t seed = 1;
  double margin = 200.0;      // m of terrain beyond the roads' bounding box
  double spacing = 4.0;       // m between grid points (grown if the grid would exceed max_points)
  double amplitude = 12.0;    // m
  double wavelength = 300.0;  // m of the first noise octave
  double flat = 0.0;    // m beyond the lane edges where the terrain stays flat (0: one grid spacing + 1 m)
  double blend = 35.0;  // m over which it rises or falls to the noise height
  double sink = 0.15;   // m below the road surface
  std::size_t max_points = 2'000'000;
  double texture_scale = 8.0;  // m per texture repeat
};

struct Heightfield {
  double x0 = 0, y0 = 0, spacing = 1;  // inertial origin of point (0, 0)
  int nx = 0, ny = 0;
  std::vector<float> height;  // nx·ny, row-major in y; metres, inertial z
  double at(int i, int j) const { return height[static_cast<std::size_t>(j) * nx + i]; }
};

Heightfield build_heightfield(const RoadNetwork& net, const TerrainOptions& options = {});
// The heightfield as a triangle mesh (engine frame), normals from central differences.
WorldMesh terrain_mesh(const Heightfield& field, const TerrainOptions& options = {});

// The heightfield cut along its grid into tiles of round(tile_size / spacing) cells a side (from grid
// point (0, 0); the last row and column of tiles may be narrower), each with up to `levels` coarser
// levels of detail in the manner of geomipmapping (de Boer, "Fast Terrain Rendering Using Geometrical
// MipMapping", 2000): level l keeps every 2^l-th grid point, while 2^l divides the tile's cells in both
// directions. Every level uses the fine grid's diagonal direction, so the fine triangles refine the
// coarse ones and the largest vertical deviation, taken at the fine grid points, is exact (and bounds the
// distance between the two surfaces from above, so a screen-space test on it is conservative). Each level
// has skirts (Ulrich, "Rendering Massive Terrains using Chunked Level of Detail Control", 2002) on its
// sides that face another tile: walls hanging from its edge, facing out, down to below the side's lowest
// fine grid point, which closes the crack to a neighbour drawn at any of its levels.
void terrain_tiles(const Heightfield& field, const TerrainOptions& options, double tile_size, int levels,
                   std::vector<Tile>& out);

}  // namespace cw::road
