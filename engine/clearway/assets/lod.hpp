// Mesh processing with OpenMesh: vertex welding, crease-aware normals, and LOD chains by quadric
// decimation (Garland & Heckbert, "Surface simplification using quadric error metrics", SIGGRAPH 1997,
// as implemented by OpenMesh's DecimaterT with ModQuadricT), cached on disk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/platform/status.hpp"

namespace cw::assets {

struct LodOptions {
  std::vector<float> ratios{0.5f, 0.25f, 0.10f};  // triangle fractions of LOD1.. relative to LOD0
  float weld_epsilon = 1e-5f;                     // m: positions closer than this become one vertex
  float crease_deg = 45.0f;                       // faces meeting at a sharper angle keep a hard edge
};

struct LodChain {
  std::vector<MeshData> levels;  // levels[0] is the source mesh; each later one has fewer triangles
  // error_m[l]: surface_deviation(levels[0], levels[l]) in m, non-decreasing (a level is charged at
  // least its finer neighbour's error); error_m[0] = 0.
  std::vector<float> error_m;
};

// The point of triangle (a, b, c) closest to p (Ericson, "Real-Time Collision Detection", 2005, §5.1.5).
glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c);

// Distance from points to the surface of a triangle mesh, through a uniform grid of its triangles. One
// object serves one thread: a query marks the triangles it has tested (a per-query stamp).
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const MeshData& to);
  // Exact distance (m) from p to the nearest point of any triangle; +inf for a mesh with no triangles.
  double distance(const glm::dvec3& p) const;

 private:
  int cell_coord(double x, int axis) const;  // clamped to the grid
  std::size_t cell_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n_[0]) +
           static_cast<std::size_t>(i);
  }
  std::vector<glm::dvec3> corners_;  // three per triangle
  glm::dvec3 origin_{0.0};
  double cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_;  // cell c holds items_[start_[c] .. start_[c + 1])
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t query_ = 0;
};

// The symmetric, sampled surface deviation (m) between two meshes: the largest distance from a vertex,
// edge midpoint or triangle centroid of either mesh to the surface of the other, a two-sided Hausdorff
// distance over those samples (Cignoni, Rocchini and Scopigno, "Metro: measuring error on simplified
// surfaces", 1998). The distances are exact; only deviations between the samples can be missed.
double surface_deviation(const MeshData& a, const MeshData& b);
// The same with a's grid built by the caller, for measuring several meshes against one.
double surface_deviation(const MeshData& a, const SurfaceDistance& to_a, const MeshData& b);

// Merges vertices whose positions agree within `epsilon` (m), keeping the first one's UV. Degenerate
// triangles (two corners welded together) are dropped.
MeshData weld(const MeshData& mesh, float epsilon);

// Vertex normals from face normals: each corner averages the area-weighted normals of the faces around
// its vertex that lie within `crease_deg` of its own face; vertices are split where normals differ.
MeshData with_crease_normals(const MeshData& mesh, float crease_deg);

// Builds the chain: LOD0 is `source` unchanged; each further level is the welded source decimated to the
// ratio's triangle count (or as close as the quadric decimater gets while keeping the mesh manifold).
// Errc::bad_value for a mesh without whole triangles, a ratio outside (0, 1) or a failed decimation.
Status build_lod_chain(const MeshData& source, const LodOptions& options, LodChain& out);

// The chain from `cache_dir`, keyed by a 64-bit FNV-1a hash of the source mesh and the options, built and
// stored on a miss. A missing, corrupt or stale cache file is rebuilt, never an error. `from_cache` tells
// which happened. Errors only when decimation itself fails.
Status lod_chain_cached(const MeshData& source, const LodOptions& options,
                        const std::filesystem::path& cache_dir, LodChain& out, bool& from_cache);

// Chooses a level from the projected size of an object, with hysteresis so that an object at a threshold
// does not flicker between levels.
struct LodSelector {
  // Projected diameters (px) below which level i + 1 takes over from level i, decreasing: for models
  // whose levels' errors are unknown.
  std::vector<float> thresholds_px{160.0f, 70.0f, 28.0f};
  // Models with known errors (LodChain::error_m) get the coarsest level whose deviation from level 0
  // projects to at most this many pixels: screen-space error, as in Luebke et al., "Level of Detail for
  // 3D Graphics" (2003), §4.3. One pixel leaves at most a pixel's shift at any silhouette.
  float tolerance_px = 1.0f;
  float hysteresis = 0.15f;  // fraction: switch coarser below t·(1−h), finer above t·(1+h)

  // Level for an object of `diameter_px` that was drawn at level `current` last frame.
  std::uint32_t select(std::uint32_t current, float diameter_px) const;
  // Level from the projected error (px) of every level, non-decreasing, error_px[0] = 0.
  std::uint32_t select_by_error(std::uint32_t current, std::span<const float> error_px) const;
};

// Projected diameter (px) of a sphere of radius `radius_m` at `distance_m` for a perspective camera with
// vertical field of view `fov_y_rad` and a target `height_px` tall: 2r / d · (h / 2) / tan(fov / 2).
float projected_diameter_px(float radius_m, float distance_m, float fov_y_rad, int height_px);

}  // namespace cw::assets
