// Render benchmark: N default sedans at 1280×720 on the headless context, drawn three ways in one
// process so the figures compare as ratios (timings on shared machines vary run to run):
//   raw       the same LOD0 parts with the same shaders, from a static instance buffer, one instanced
//             draw per part: the floor the GL itself sets;
//   lod0      the renderer (gather, sort, upload, draw) with LOD selection off;
//   lod       the renderer with LOD selection by projected error (at most 1 px, assets/lod.hpp).
// Each mode renders `--frames` frames (glFinish after each) `--reps` times; the table gives medians.
// Usage: cw_bench_render [--cars N] [--frames N] [--reps N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/platform/malloc_tuning.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"

namespace cw::embedded {
extern const char* const scene_vert;
extern const char* const scene_frag;
}  // namespace cw::embedded

using namespace cw;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

template <class F>
double ms_per_frame(int frames, F&& draw) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    draw();
    glFinish();
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames;
}

}  // namespace

int main(int argc, char** argv) {
  apply_malloc_tuning();
  int cars = 200, frames = 20, reps = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cars" && i + 1 < argc) cars = std::atoi(argv[++i]);
    if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
    if (a == "--reps" && i + 1 < argc) reps = std::atoi(argv[++i]);
  }
  gfx::ContextDesc desc;
  desc.width = 1280;
  desc.height = 720;
  desc.debug = false;
  auto made = gfx::GlContext::create(desc);
  if (!made) {
    std::fprintf(stderr, "cw_bench_render: %s\n", made.message().c_str());
    return 1;
  }
  const std::unique_ptr<gfx::GlContext> gl = std::move(*made);
  gfx::Device device;
  render::Renderer renderer(device);
  if (const Status st = renderer.init(); !st) {
    std::fprintf(stderr, "cw_bench_render: %s\n", st.message().c_str());
    return 1;
  }
  render::UploadOptions up;
  up.tinted_materials = {"paint"};
  const Result<std::uint32_t> uploaded =
      render::upload_model(device, renderer, content::make_vehicle(content::sedan()), up);
  if (!uploaded) {
    std::fprintf(stderr, "cw_bench_render: %s\n", uploaded.message().c_str());
    return 1;
  }
  const std::uint32_t sedan = *uploaded;

  // Cars in five lanes from 12 m to about 400 m ahead, facing the camera's direction of travel.
  ecs::World w;
  const glm::quat heading = glm::angleAxis(std::numbers::pi_v<float>, glm::vec3(0, 1, 0));
  for (int i = 0; i < cars; ++i) {
    const ecs::Entity e = w.create();
    const double x = (i % 5 - 2) * 3.5;
    const double z = -12.0 - (i / 5) * (390.0 / std::max(1, cars / 5));
    w.add<scene::Transform>(e, scene::Transform{{x, 0.0, z}, heading, glm::vec3(1.0f)});
    w.add<render::Renderable>(e, render::Renderable{sedan, glm::vec4(0.8f, 0.2f, 0.2f, 1.0f)});
  }
  const ecs::Entity cam = w.create();
  w.add<scene::Transform>(
      cam, scene::Transform{{0.0, 1.4, 0.0}, glm::angleAxis(-0.04f, glm::vec3(1, 0, 0)), glm::vec3(1.0f)});
  w.add<render::Camera>(cam, render::Camera{60.0f, 0.1f, 2000.0f});
  w.add<render::ActiveCamera>(cam);
  render::CameraView view;
  renderer.camera_view(w, 1280, 720, view);

  // The raw path: same shaders, a static instance buffer, one instanced draw per LOD0 part.
  const gfx::ProgramId raw = device.create_program("raw", embedded::scene_vert, embedded::scene_frag);
  const render::RenderModel& model = *renderer.model(sedan);
  std::vector<gfx::Instance> instances;
  std::vector<gfx::BufferId> part_buffers;
  for (const render::RenderPart& part : model.lods[0]) {
    instances.clear();
    w.view<scene::Transform, render::Renderable>().each(
        [&](const scene::Transform& t, const render::Renderable&) {
          gfx::Instance in{};
          const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(t.position - view.eye)) *
                              glm::mat4_cast(t.rotation) * part.local;
          std::memcpy(in.model, &m[0][0], sizeof in.model);
          in.colour[0] = 0.8f;
          in.colour[1] = 0.2f;
          in.colour[2] = 0.2f;
          in.colour[3] = 1.0f;
          instances.push_back(in);
        });
    part_buffers.push_back(
        device.create_buffer(instances.size() * sizeof(gfx::Instance), instances.data(), false));
  }
  const auto n_inst = static_cast<std::uint32_t>(cars);
  auto draw_raw = [&] {
    gl->bind_target();
    device.clear(glm::vec4(0.62f, 0.75f, 0.90f, 1.0f), true, true);
    device.set_state(true, true, true, true);
    device.use_program(raw);
    device.set_uniform(raw, device.uniform(raw, "u_view_proj"), view.view_proj);
    device.set_uniform(raw, device.uniform(raw, "u_sun_dir"), glm::normalize(glm::vec3(0.35f, 0.85f, 0.40f)));
    device.set_uniform(raw, device.uniform(raw, "u_sun_colour"), glm::vec3(0.75f, 0.72f, 0.66f));
    device.set_uniform(raw, device.uniform(raw, "u_ambient"), glm::vec3(0.32f, 0.34f, 0.38f));
    for (std::size_t p = 0; p < model.lods[0].size(); ++p) {
      device.set_uniform(raw, device.uniform(raw, "u_base_colour"), glm::vec4(0.9f));
      device.draw_instanced(model.lods[0][p].mesh, part_buffers[p], 0, n_inst);
    }
  };
  std::uint64_t tris_lod0 = 0, tris_lod = 0;
  auto draw_renderer = [&](bool lod, std::uint64_t& tris) {
    renderer.set_lod_enabled(lod);
    gl->bind_target();
    tris = renderer.render(w, view).drawn_triangles;
  };
  const std::uint64_t tris_raw = static_cast<std::uint64_t>(model.lod_triangles[0]) * n_inst;

  // Warm up every path (shader compiles, buffer growth), then alternate the modes per repetition.
  draw_raw();
  draw_renderer(false, tris_lod0);
  draw_renderer(true, tris_lod);
  std::vector<double> t_raw, t_lod0, t_lod;
  for (int r = 0; r < reps; ++r) {
    t_raw.push_back(ms_per_frame(frames, draw_raw));
    t_lod0.push_back(ms_per_frame(frames, [&] { draw_renderer(false, tris_lod0); }));
    t_lod.push_back(ms_per_frame(frames, [&] { draw_renderer(true, tris_lod); }));
  }
  const double raw_ms = median(t_raw), lod0_ms = median(t_lod0), lod_ms = median(t_lod);
  auto mtps = [](std::uint64_t tris, double ms) { return static_cast<double>(tris) / (ms * 1e-3) / 1e6; };
  std::printf("cw_bench_render: %d sedans (%u triangles each at LOD0), 1280x720, %s\n", cars,
              model.lod_triangles[0], gl->renderer().c_str());
  std::printf("LOD triangles per car: %u / %u / %u / %u\n", model.lod_triangles[0], model.lod_triangles[1],
              model.lod_triangles[2], model.lod_triangles[3]);
  std::printf("%-10s %12s %10s %8s %14s\n", "mode", "triangles", "ms/frame", "fps", "Mtriangles/s");
  std::printf("%-10s %12llu %10.2f %8.1f %14.2f\n", "raw", static_cast<unsigned long long>(tris_raw), raw_ms,
              1000.0 / raw_ms, mtps(tris_raw, raw_ms));
  std::printf("%-10s %12llu %10.2f %8.1f %14.2f\n", "lod0", static_cast<unsigned long long>(tris_lod0),
              lod0_ms, 1000.0 / lod0_ms, mtps(tris_lod0, lod0_ms));
  std::printf("%-10s %12llu %10.2f %8.1f %14.2f\n", "lod", static_cast<unsigned long long>(tris_lod), lod_ms,
              1000.0 / lod_ms, mtps(tris_lod, lod_ms));
  std::printf("renderer/raw triangle rate at LOD0: %.2f (target >= 0.80); LOD speed-up: %.2fx\n",
              mtps(tris_lod0, lod0_ms) / mtps(tris_raw, raw_ms), lod0_ms / lod_ms);
  return 0;
}
