// Per-frame metrics of DESIGN.md §5, one definition for the HUD, the benchmark and the tests.
//
// FrameMetrics gathers a frame's timings and counts (from the culler and the renderer) and, when a
// ground truth was asked for, its errors against the reference:
//   id_error     fraction of pixels whose object id differs from the reference's (strict);
//   pixel_error  fraction of pixels whose colour differs from the reference by more than 8/255 in any
//                channel (what a driver could notice);
//   ssim         mean structural similarity of the two frames' luminance (image_error.hpp), 1 if equal;
//   colour_mae   mean absolute colour difference over pixels and channels, in 8-bit levels;
//   popping      objects the reference shows with at least k pixels that the algorithm did not draw,
//                counted, and weighted by the pixels they cover in the reference;
//   visible_objects  culled objects that cover at least one pixel in the reference (the oracle's set);
//   overdraw     rendered_objects / visible_objects (1 is ideal).
//
// The reference is what `none` draws at the same pose and state with the scene's own lighting, fog and
// level-of-detail rule: every renderable, lit by the lighting given to set_reference_lighting() (the
// scene's, not whatever the renderer holds this frame), with the LOD levels the renderer selected for
// every renderable this frame (Renderer::select_lods, which does not depend on what was culled). So an
// algorithm that changes the fog, the lighting or anything else a driver sees is charged for it.
// GroundTruth renders the reference off the clock: whoever times the frame must stop the clock before
// calling measure().
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "clearway/gfx/device.hpp"
#include "clearway/gfx/query_pool.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/visibility/image_error.hpp"

namespace cw::ecs {
class World;
}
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
  double ssim = 1.0;        // NaN when the frame is smaller than the SSIM window or colour is off
  double colour_mae = 0.0;  // levels of 255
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

  // Makes the truth's colour and id targets; Errc::unavailable when the device refuses them.
  Status init(int width, int height);
  // The scene's own lighting and fog, which every reference frame is lit with. Until it is set, the
  // renderer's lighting at the first measure() is taken.
  void set_reference_lighting(const render::Lighting& lighting);
  // k of the popping metric, in pixels.
  int popping_min_px = 4;
  // Colour difference (of 255) above which a pixel counts as an error.
  int pixel_tolerance = 8;
  // Off: only the id images are compared (pixel_error, colour_mae left 0 and ssim NaN), which halves
  // the cost of a truth.
  bool colour = true;

  // `frame_rgba` is the algorithm's finished frame (width × height, RGBA8, top row first), drawn from
  // `view` with the entities' current Visibility. Draws the algorithm's id image and the `none` frame
  // (colour and ids) into the truth's own targets and fills the error fields of `m`. Visibility is left
  // as it was. The caller rebinds its own target afterwards. Fails with bad_value for a frame of the
  // wrong size, unavailable when the device fails to draw or read back.
  Status measure(ecs::World& world, const render::CameraView& view, std::span<const std::uint8_t> frame_rgba,
                 FrameMetrics& m);

  // The latest reference frame, for overlays (RGBA8, top row first).
  const std::vector<std::uint8_t>& reference_rgba() const { return ref_rgba_; }
  // The latest reference's object ids (entity index + 1 per pixel, 0 = none, top row first).
  const std::vector<std::uint32_t>& reference_ids() const { return ref_ids_; }

 private:
  gfx::Device& device_;
  render::Renderer& renderer_;
  gfx::TargetId colour_;
  gfx::TargetId ids_;
  int width_ = 0, height_ = 0;
  render::Lighting reference_lighting_;
  bool have_reference_lighting_ = false;
  std::vector<std::uint32_t> counts_, alg_ids_, ref_ids_, ref_counts_;
  std::vector<std::uint8_t> ref_rgba_, saved_;
  SsimScratch ssim_scratch_;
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
