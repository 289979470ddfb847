#include "clearway/visibility/metrics.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "clearway/ecs/world.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/image_error.hpp"

namespace cw::visibility {

void add_cull_stats(const CullStats& s, FrameMetrics& m) {
  m.cull_ms = s.cull_ms;
  m.wait_ms = s.wait_ms;
  m.off_clock_ms = s.off_clock_ms;
  m.depth_pass_ms = s.depth_pass_ms;
  m.queries = s.queries;
  m.nodes_traversed = s.nodes_traversed;
  m.rendered_objects = s.rendered_objects;
  m.candidates = s.candidates;
}

GroundTruth::~GroundTruth() {
  device_.destroy(colour_);
  device_.destroy(ids_);
}

Status GroundTruth::init(int width, int height) {
  width_ = width;
  height_ = height;
  colour_ = device_.create_target(width, height, gfx::TargetFormat::rgba8);
  ids_ = device_.create_target(width, height, gfx::TargetFormat::r32ui);
  if (!colour_.valid() || !ids_.valid()) {
    return Status(Errc::unavailable, "ground truth: " + device_.last_error());
  }
  return Status::ok();
}

void GroundTruth::set_reference_lighting(const render::Lighting& lighting) {
  reference_lighting_ = lighting;
  have_reference_lighting_ = true;
}

Status GroundTruth::measure(ecs::World& world, const render::CameraView& view,
                            std::span<const std::uint8_t> frame_rgba, FrameMetrics& m) {
  const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (colour && frame_rgba.size() != pixels * 4) {
    return Status(Errc::bad_value, "ground truth: the frame is " + std::to_string(frame_rgba.size()) +
                                       " bytes, expected " + std::to_string(pixels * 4) + " (" +
                                       std::to_string(width_) + "x" + std::to_string(height_) + " RGBA)");
  }
  renderer_.set_lod_frozen(true);
  // 1. The algorithm's id image: what it drew.
  bool ok = renderer_.render_ids(world, view, ids_, false, counts_);
  if (ok) alg_ids_ = renderer_.last_id_image();
  // 2. The `none` frame: every renderable, in ids and in colour.
  ok = ok && renderer_.render_ids(world, view, ids_, true, ref_counts_);
  if (ok) ref_ids_ = renderer_.last_id_image();
  if (colour) {
    if (!have_reference_lighting_) set_reference_lighting(renderer_.lighting());
    saved_.clear();
    world.view<scene::Visibility>().each([&](scene::Visibility& v) {
      saved_.push_back(v.visible ? 1 : 0);
      v.visible = true;
    });
    // The scene's lighting, not the frame's: a culler that moved the fog is charged for it.
    const render::Lighting frame_lighting = renderer_.lighting();
    renderer_.lighting() = reference_lighting_;
    if (ok) ok = device_.bind_target(colour_);
    if (ok) renderer_.render(world, view, true);
    renderer_.lighting() = frame_lighting;
    std::size_t k = 0;
    world.view<scene::Visibility>().each([&](scene::Visibility& v) { v.visible = saved_[k++] != 0; });
    ok = ok && device_.read_rgba(colour_, ref_rgba_);
  }
  renderer_.set_lod_frozen(false);
  if (!ok) return Status(Errc::unavailable, "ground truth: " + device_.last_error());
  const std::vector<std::uint32_t>& ref_ids = ref_ids_;

  std::size_t id_diff = 0;
  for (std::size_t i = 0; i < pixels; ++i) id_diff += alg_ids_[i] != ref_ids[i];
  m.has_truth = true;
  m.id_error = static_cast<double>(id_diff) / static_cast<double>(pixels);
  if (colour) {
    m.pixel_error = static_cast<double>(count_pixel_differences(frame_rgba, ref_rgba_, pixel_tolerance)) /
                    static_cast<double>(pixels);
    m.colour_mae = mean_abs_colour_error(frame_rgba, ref_rgba_);
    m.ssim = ssim_rgba(frame_rgba, ref_rgba_, width_, height_, ssim_scratch_);
  } else {
    m.pixel_error = 0.0;
    m.colour_mae = 0.0;
    m.ssim = std::numeric_limits<double>::quiet_NaN();
  }
  m.visible_objects = 0;
  m.visible_cars = 0;
  m.popping_events = 0;
  m.popping_pixels = 0;
  world.view<render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const render::Renderable&, const scene::Visibility& v) {
        const std::uint32_t id = e.index() + 1;
        const std::uint32_t px = id < ref_counts_.size() ? ref_counts_[id] : 0;
        if (px == 0) return;
        ++m.visible_objects;
        if (world.has<spatial::Dynamic>(e)) ++m.visible_cars;
        if (!v.visible && px >= static_cast<std::uint32_t>(popping_min_px)) {
          ++m.popping_events;
          m.popping_pixels += px;
        }
      });
  m.overdraw = m.visible_objects > 0
                   ? static_cast<double>(m.rendered_objects) / static_cast<double>(m.visible_objects)
                   : 0.0;
  return Status::ok();
}

GpuTimer::~GpuTimer() = default;

void GpuTimer::begin() {
  if (active_) return;
  const gfx::QueryId q = pool_.acquire(gfx::QueryKind::time_elapsed);
  if (pool_.begin(q)) {
    in_flight_.push_back(q);
    active_ = true;
  } else {
    pool_.release(q);
  }
}

void GpuTimer::end() {
  if (!active_) return;
  pool_.end(in_flight_.back());
  active_ = false;
}

double GpuTimer::latest_ms(bool wait) {
  // Results arrive in order: take the ready ones from the front.
  std::size_t done = 0;
  const std::size_t ended = in_flight_.size() - (active_ ? 1 : 0);
  for (; done < ended; ++done) {
    std::uint64_t ns = 0;
    const bool last = done + 1 == ended;
    if (!pool_.poll(in_flight_[done], ns)) {
      if (!(wait && last) || !pool_.wait(in_flight_[done], ns)) break;
    }
    latest_ms_ = static_cast<double>(ns) * 1e-6;
    pool_.release(in_flight_[done]);
  }
  in_flight_.erase(in_flight_.begin(), in_flight_.begin() + static_cast<std::ptrdiff_t>(done));
  return latest_ms_;
}

}  // namespace cw::visibility
