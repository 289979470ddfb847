// Culling CPU cost at scale (the culler's own work ≤ 0.5 ms for 5,000 objects): 5,000 car-sized boxes in
// 10 lanes along 2.5 km plus noise walls, 4,000 of them moving, and a camera driving down the middle
// at 30 m/s, at 1280×720 on the headless context. For each algorithm it runs the same 240 frames and
// prints the median cull_ms (CPU time in the culler, less query waits and drawing), the parts of it spent
// in the GL calls that issue the queries (CullStats::query_submit_ms) and that poll their results
// (query_read_ms), what is left (the culler's own traversal and bookkeeping), wait_ms, queries and
// rendered objects.
// Usage: cw_bench_culling [--objects N] [--frames N]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <epoxy/gl.h>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/platform/malloc_tuning.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/visibility/culler.hpp"

using namespace cw;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  apply_malloc_tuning();
  int objects = 5000, frames = 240;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--objects" && i + 1 < argc) objects = std::max(10, std::atoi(argv[++i]));
    if (a == "--frames" && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
  }
  gfx::ContextDesc desc;
  desc.width = 1280;
  desc.height = 720;
  auto made = gfx::GlContext::create(desc);
  if (!made) {
    std::fprintf(stderr, "cw_bench_culling: %s\n", made.message().c_str());
    return 1;
  }
  const std::unique_ptr<gfx::GlContext> gl = std::move(*made);
  std::printf("culling bench: %d objects, %d frames, 1280x720, GL renderer: %s\n", objects, frames,
              gl->renderer().c_str());
  std::printf(
      "| algorithm | cull ms (median) | cull ms (p95) | of which issuing queries | polling them | the culler's "
      "own work | wait ms | queries | rendered | nodes |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (visibility::Algorithm alg :
       {visibility::Algorithm::vfc, visibility::Algorithm::stop_and_wait, visibility::Algorithm::chc,
        visibility::Algorithm::chcpp, visibility::Algorithm::adaptive}) {
    gfx::Device device;
    render::Renderer renderer(device);
    if (const Status st = renderer.init(); !st) {
      std::fprintf(stderr, "cw_bench_culling: %s\n", st.message().c_str());
      return 1;
    }
    visibility::Culler culler(device, renderer);
    if (const Status st = culler.init(1280, 720); !st) {
      std::fprintf(stderr, "cw_bench_culling: %s\n", st.message().c_str());
      return 1;
    }
    culler.params().algorithm = alg;
    culler.set_motion(visibility::EgoMotion{30.0, 0.0});
    auto mesh = [&](const assets::MeshData& m) { return device.create_mesh(m.vertices, m.indices); };
    const std::uint32_t grey = renderer.add_material({{0.6f, 0.6f, 0.6f, 1.0f}, {}});
    const std::uint32_t car = renderer.add_mesh(mesh(assets::make_box({0.9f, 0.72f, 2.3f})), grey);
    const std::uint32_t wall = renderer.add_mesh(mesh(assets::make_box({0.15f, 2.0f, 15.0f})), grey);
    const std::uint32_t ground = renderer.add_mesh(mesh(assets::make_ground_quad(400.0f, 6000.0f)), grey);
    ecs::World world;
    const ecs::Entity g = world.create();
    world.add<scene::Transform>(
        g, scene::Transform{{0.0, -0.01, -1250.0}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    world.add<render::Renderable>(g, render::Renderable{ground, glm::vec4(1.0f)});
    std::vector<ecs::Entity> moving;
    const int walls = objects / 5;
    for (int i = 0; i < objects; ++i) {
      const bool is_wall = i < walls;
      const ecs::Entity e = world.create();
      glm::dvec3 p;
      if (is_wall) {
        p = glm::dvec3((i % 2 ? 1.0 : -1.0) * (20.0 + 3.0 * (i % 7)), 2.0, -2500.0 * (i / 2) / (walls / 2.0));
      } else {
        const int k = i - walls;
        p = glm::dvec3(-15.75 + 3.5 * (k % 10), 0.72, -2500.0 * (k / 10) / ((objects - walls) / 10.0));
      }
      world.add<scene::Transform>(e, scene::Transform{p, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
      world.add<render::Renderable>(e, render::Renderable{is_wall ? wall : car, glm::vec4(1.0f)});
      world.add<scene::Visibility>(e);
      world.add<spatial::WorldBounds>(e);
      if (!is_wall) {
        world.add<spatial::Dynamic>(e);
        moving.push_back(e);
      }
    }
    const ecs::Entity cam = world.create();
    world.add<scene::Transform>(cam);
    world.add<render::Camera>(cam, render::Camera{60.0f, 0.1f, 3000.0f});
    world.add<render::ActiveCamera>(cam);
    visibility::update_world_bounds(world, renderer, false);
    spatial::SceneHierarchy hierarchy;
    spatial::SpatialUpdate update(hierarchy);
    if (const cw::Status st = spatial::build_static_hierarchy(world, hierarchy); !st) {
      std::fprintf(stderr, "cw_bench_culling: %s\n", st.message().c_str());
      return 1;
    }
    std::vector<double> cull, submit, read, own, wait, queries, rendered, nodes;
    for (int k = 0; k < frames; ++k) {
      for (std::size_t i = 0; i < moving.size(); ++i)
        world.get<scene::Transform>(moving[i]).position.z -= (20.0 + static_cast<double>(i % 13)) / 60.0;
      world.get<scene::Transform>(cam).position = glm::dvec3(0.0, 1.2, 20.0 - 0.5 * k);
      visibility::update_world_bounds(world, renderer);
      update(world, ecs::FrameTime{});
      render::CameraView view;
      renderer.camera_view(world, 1280, 720, view);
      gl->bind_target();
      const visibility::CullStats s = culler.cull(world, hierarchy, view, [&] { gl->bind_target(); });
      renderer.render(world, view, false);
      gl->present();
      if (k < 10) continue;  // warm-up
      cull.push_back(s.cull_ms);
      submit.push_back(s.query_submit_ms);
      read.push_back(s.query_read_ms);
      own.push_back(s.cull_ms - s.query_submit_ms - s.query_read_ms);
      wait.push_back(s.wait_ms);
      queries.push_back(s.queries);
      rendered.push_back(s.rendered_objects);
      nodes.push_back(s.nodes_traversed);
    }
    std::vector<double> sorted = cull;
    std::sort(sorted.begin(), sorted.end());
    std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f | %.0f |\n",
                visibility::to_string(alg), median(cull), sorted[sorted.size() * 95 / 100], median(submit),
                median(read), median(own), median(wait), median(queries), median(rendered), median(nodes));
  }
  return 0;
}
