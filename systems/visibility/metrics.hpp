// Per-frame metrics of DESIGN.md §5, one definition for the HUD, the benchmark and the tests.
//
// FrameMetrics gathers a frame's timings and counts (from the culler and the renderer) and, when a
// ground truth was asked for, its errors against the same frame drawn with `none`:
//   id_error     fraction of pixels whose object id differs from the `none` frame (strict);
//   pixel_error  fraction of pixels whose colour differs from the `none` frame by more than 8/255 in any
//                channel (what a driver could notice);
//   popping      objects the ground truth shows with at least k pixels that the algorithm did not draw,
//                counted, and weighted by the pixels they miss;
//   visible_objects  culled objects that cover at least one pixel in the ground truth (the oracle's set);
//   overdraw     rendered_objects / visible_objects (1 is ideal).
// GroundTruth renders the reference off the clock: whoever times the frame must stop the clock before
// calling measure(). The reference uses the frame's own lighting and fog, so fog that hides a
// distance-culled car hides it in the reference too and the difference stays small, as it should.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gfx/device.hpp"
#include "gfx/query_pool.hpp"

namespace cw::ecs {
class World;
}
namespace cw::render {
class Renderer;
struct CameraView;
}  // namespace cw::render

namespace cw::visibility {

struct CullStats;

struct FrameMetrics {
  double frame_ms = 0.0;      // wall time of the frame, truth and the oracle's id pass excluded
  double off_clock_ms = 0.0;  // what was subtracted: the oracle's id pass
  double cull_ms = 0.0;
  double wait_ms = 0.0;
  double depth_pass_ms = 0.0;  // the visible set drawn into depth while the queries run
  double gpu_ms = -1.0;        // GL_TIME_ELAPSED of the frame; < 0 when not measured
  std::uint32_t queries = 0;
  std::uint32_t nodes_traversed = 0;
  std::uint32_t rendered_objects = 0;
  std::uint64_t rendered_triangles = 0;
  std::uint32_t candidates = 0;
  std::uint32_t rendered_cars = 0;  // of rendered_objects, the moving ones (spatial::Dynamic)
  // Only when has_truth:
  bool has_truth = false;
  std::uint32_t visible_objects = 0;
  std::uint32_t visible_cars = 0;  // of visible_objects, the moving ones
  double id_error = 0.0;
  double pixel_error = 0.0;
  std::uint32_t popping_events = 0;
  std::uint64_t popping_pixels = 0;
  double overdraw = 0.0;
};

// Copies the culler's counts into `m`.
void add_cull_stats(const CullStats& s, FrameMetrics& m);

class GroundTruth {
 public:
  GroundTruth(gfx::Device& device, render::Renderer& renderer) : device_(device), renderer_(renderer) {}
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  bool init(int width, int height, std::string& error);
  // k of the popping metric, in pixels.
  int popping_min_px = 4;
  // Colour difference (of 255) above which a pixel counts as an error.
  int pixel_tolerance = 8;
  // Off: only the id images are compared (pixel_error is left 0), which halves the cost of a truth.
  bool colour = true;

  // `frame_rgba` is the algorithm's finished frame (width × height, RGBA8, top row first), drawn from
  // `view` with the entities' current Visibility. Draws the algorithm's id image and the `none` frame
  // (colour and ids) into the truth's own targets and fills the error fields of `m`. Visibility is left
  // as it was. The caller rebinds its own target afterwards.
  bool measure(ecs::World& world, const render::CameraView& view, std::span<const std::uint8_t> frame_rgba,
               FrameMetrics& m, std::string& error);

  // The latest reference frame, for overlays (RGBA8, top row first).
  const std::vector<std::uint8_t>& reference_rgba() const { return ref_rgba_; }

 private:
  gfx::Device& device_;
  render::Renderer& renderer_;
  gfx::TargetId colour_;
  gfx::TargetId ids_;
  int width_ = 0, height_ = 0;
  std::vector<std::uint32_t> counts_, alg_ids_, ref_ids_, ref_counts_;
  std::vector<std::uint8_t> ref_rgba_, saved_;
};

// GPU time of whole frames through GL_TIME_ELAPSED, read without blocking: begin() and end() bracket a
// frame; latest_ms() is the newest result that has arrived (< 0 before the first). Only one
// time-elapsed query may be active at a time (a GL rule), so frames must not nest.
class GpuTimer {
 public:
  ~GpuTimer();
  void begin();
  void end();
  // Polls the frames in flight; with `wait`, blocks for the newest.
  double latest_ms(bool wait = false);

 private:
  gfx::QueryPool pool_;
  std::vector<gfx::QueryId> in_flight_;
  bool active_ = false;
  double latest_ms_ = -1.0;
};

}  // namespace cw::visibility
