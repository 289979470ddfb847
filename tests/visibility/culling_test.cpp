// Exactness of the conservative culling algorithms against drawing everything (DESIGN.md §4): with
// threshold 0 every object-id frame of vfc, stop-and-wait, chc and chc++ equals the `none` frame, pixel for
// pixel, over a scripted drive with occluders, moving cars, sharp turns, the camera inside a car's box,
// and cars entering and leaving the view.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <random>

#include "assets/mesh_data.hpp"
#include "ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "render/components.hpp"
#include "render/renderer.hpp"
#include "scene/components.hpp"
#include "spatial/components.hpp"
#include "spatial/spatial_update.hpp"
#include "visibility/culler.hpp"

using namespace cw;

namespace {

constexpr int kW = 256, kH = 144;

struct Car {
  ecs::Entity e;
  double speed;  // m/s along −z
};

// A deterministic drive: noise walls and buildings beside a road, 80 cars and vans in four lanes, a
// camera weaving between lanes with sharp turns, and one car that the camera drives through.
class Drive {
 public:
  Drive(gfx::Device& device, render::Renderer& renderer) : renderer_(renderer), update_(hierarchy_) {
    auto mesh = [&](const assets::MeshData& m) { return device.create_mesh(m.vertices, m.indices); };
    const std::uint32_t grey = renderer.add_material({{0.6f, 0.6f, 0.6f, 1.0f}, {}});
    const std::uint32_t car_model = renderer.add_mesh(mesh(assets::make_box({0.9f, 0.72f, 2.3f})), grey);
    const std::uint32_t van_model = renderer.add_mesh(mesh(assets::make_box({1.0f, 1.2f, 2.7f})), grey);
    const std::uint32_t wall_model = renderer.add_mesh(mesh(assets::make_box({0.15f, 2.0f, 15.0f})), grey);
    const std::uint32_t block_model = renderer.add_mesh(mesh(assets::make_box({8.0f, 6.0f, 8.0f})), grey);
    const std::uint32_t ground = renderer.add_mesh(mesh(assets::make_ground_quad(2000.0f, 4000.0f)), grey);
    // The ground is always drawn (no Visibility component).
    const ecs::Entity g = world_.create();
    world_.add<scene::Transform>(
        g, scene::Transform{{0.0, -0.01, -1500.0}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    world_.add<render::Renderable>(g, render::Renderable{ground, glm::vec4(1.0f)});
    std::mt19937 rng(11);
    auto add = [&](std::uint32_t model, glm::dvec3 pos, bool dynamic) {
      const ecs::Entity e = world_.create();
      world_.add<scene::Transform>(e, scene::Transform{pos, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
      world_.add<render::Renderable>(e, render::Renderable{model, glm::vec4(1.0f)});
      world_.add<scene::Visibility>(e);
      world_.add<spatial::WorldBounds>(e);
      if (dynamic) world_.add<spatial::Dynamic>(e);
      return e;
    };
    // Walls with gaps on both sides, and blocks of buildings behind them.
    for (int i = 0; i < 60; ++i) {
      if (rng() % 4 == 0) continue;  // a gap
      const double z = -i * 32.0;
      add(wall_model, {-9.5, 2.0, z}, false);
      add(wall_model, {9.5, 2.0, z - 16.0}, false);
      if (i % 3 == 0) add(block_model, {(i % 2 ? 1 : -1) * 22.0, 6.0, z}, false);
    }
    for (int i = 0; i < 80; ++i) {
      const double lane = -5.25 + 3.5 * (i % 4);
      const double z = 40.0 - static_cast<double>(rng() % 1600);
      const bool van = rng() % 4 == 0;
      const ecs::Entity e = add(van ? van_model : car_model, {lane, van ? 1.2 : 0.72, z}, true);
      cars_.push_back(Car{e, 15.0 + static_cast<double>(rng() % 20)});
    }
    // A parked car that the camera drives through at frame 120 (t = 2 s: x = 3 sin 2.6, z = −120 m).
    through_ = add(car_model, {3.0 * std::sin(2.6), 0.72, -120.0}, true);
    camera_ = world_.create();
    world_.add<scene::Transform>(camera_);
    world_.add<render::Camera>(camera_, render::Camera{60.0f, 0.1f, 1500.0f});
    world_.add<render::ActiveCamera>(camera_);
    visibility::update_world_bounds(world_, renderer_, /*dynamic_only=*/false);
    const spatial::SpatialStatus built = spatial::build_static_hierarchy(world_, hierarchy_);
    EXPECT_TRUE(static_cast<bool>(built)) << built.message();
    step(0);
  }

  // Moves everything to frame `k` (60 Hz).
  void step(int k) {
    const double t = k / 60.0;
    for (const Car& c : cars_) world_.get<scene::Transform>(c.e).position.z -= c.speed / 60.0;
    scene::Transform& cam = world_.get<scene::Transform>(camera_);
    // 60 m/s along −z, weaving ±3 m, with heading swings of up to ±35° (sharp turns).
    cam.position = glm::dvec3(3.0 * std::sin(t * 1.3), 1.0, -60.0 * t);
    cam.rotation = glm::angleAxis(static_cast<float>(0.6 * std::sin(t * 2.1)), glm::vec3(0, 1, 0)) *
                   glm::angleAxis(-0.03f, glm::vec3(1, 0, 0));
    visibility::update_world_bounds(world_, renderer_);
    update_(world_, ecs::FrameTime{});
  }

  ecs::World& world() { return world_; }
  spatial::SceneHierarchy& hierarchy() { return hierarchy_; }
  ecs::Entity through() const { return through_; }
  ecs::Entity camera() const { return camera_; }

 private:
  render::Renderer& renderer_;
  ecs::World world_;
  spatial::SceneHierarchy hierarchy_;
  spatial::SpatialUpdate update_;
  std::vector<Car> cars_;
  ecs::Entity through_, camera_;
};

struct DriveResult {
  std::uint64_t queries = 0;
  std::uint32_t frames_checked = 0;
  std::uint32_t camera_inside_frames = 0;
  std::uint64_t rendered = 0, candidates = 0;
};

class CullingTest : public test::GlTest {
 protected:
  CullingTest() : GlTest(kW, kH) {}

  DriveResult drive(visibility::Algorithm algorithm, int frames) {
    DriveResult out;
    gfx::Device device;
    render::Renderer renderer(device);
    std::string error;
    EXPECT_TRUE(renderer.init(error)) << error;
    renderer.set_lod_enabled(false);
    visibility::Culler culler(device, renderer);
    EXPECT_TRUE(culler.init(kW, kH, error)) << error;
    culler.params().algorithm = algorithm;
    culler.params().threshold_px = 0.0f;
    const gfx::TargetId ids = device.create_target(kW, kH, gfx::TargetFormat::r32ui);
    Drive d(device, renderer);
    std::vector<std::uint32_t> counts;
    std::vector<std::uint32_t> reference, culled;
    for (int k = 0; k < frames; ++k) {
      d.step(k);
      render::CameraView view;
      EXPECT_TRUE(renderer.camera_view(d.world(), kW, kH, view));
      gl_->bind_target();
      const visibility::CullStats s =
          culler.cull(d.world(), d.hierarchy(), view, [&] { gl_->bind_target(); });
      out.queries += s.queries;
      out.rendered += s.rendered_objects;
      out.candidates += s.candidates;
      const glm::dvec3 through = d.world().get<scene::Transform>(d.through()).position;
      if (std::abs(through.x - view.eye.x) < 0.9 && std::abs(through.y - view.eye.y) < 0.72 &&
          std::abs(through.z - view.eye.z) < 2.3) {
        ++out.camera_inside_frames;
      }
      // The frame as culled, and as drawn in full: their object-id images must be equal.
      EXPECT_TRUE(renderer.render_ids(d.world(), view, ids, false, counts));
      device.read_ids(ids, culled);
      EXPECT_TRUE(renderer.render_ids(d.world(), view, ids, true, counts));
      device.read_ids(ids, reference);
      std::size_t differing = 0;
      for (std::size_t i = 0; i < reference.size(); ++i) differing += reference[i] != culled[i];
      EXPECT_EQ(differing, 0u) << visibility::to_string(algorithm) << " frame " << k;
      if (differing) break;
      ++out.frames_checked;
    }
    return out;
  }
};

}  // namespace

TEST_F(CullingTest, conservative_algorithms_match_drawing_everything_pixel_for_pixel) {
  for (visibility::Algorithm a : {visibility::Algorithm::vfc, visibility::Algorithm::stop_and_wait,
                                  visibility::Algorithm::chc, visibility::Algorithm::chcpp}) {
    const DriveResult r = drive(a, 300);
    EXPECT_EQ(r.frames_checked, 300u) << visibility::to_string(a);
    EXPECT_GT(r.camera_inside_frames, 0u) << "the drive must pass through a car's box";
    EXPECT_LT(r.rendered, r.candidates) << visibility::to_string(a) << " culled nothing";
  }
}

TEST_F(CullingTest, chc_issues_fewer_queries_than_stop_and_wait) {
  const DriveResult sw = drive(visibility::Algorithm::stop_and_wait, 200);
  const DriveResult chc = drive(visibility::Algorithm::chc, 200);
  ASSERT_EQ(sw.frames_checked, 200u);
  ASSERT_EQ(chc.frames_checked, 200u);
  EXPECT_GT(sw.queries, 0u);
  EXPECT_LT(chc.queries, sw.queries);
}

TEST_F(CullingTest, chcpp_issues_fewer_queries_than_chc) {
  const DriveResult chc = drive(visibility::Algorithm::chc, 200);
  const DriveResult chcpp = drive(visibility::Algorithm::chcpp, 200);
  ASSERT_EQ(chc.frames_checked, 200u);
  ASSERT_EQ(chcpp.frames_checked, 200u);
  EXPECT_GT(chcpp.queries, 0u);
  EXPECT_LT(chcpp.queries, chc.queries);
}

TEST_F(CullingTest, occlusion_culling_draws_fewer_objects_than_frustum_culling) {
  const DriveResult vfc = drive(visibility::Algorithm::vfc, 120);
  const DriveResult chc = drive(visibility::Algorithm::chc, 120);
  EXPECT_LT(chc.rendered, vfc.rendered);
}

TEST_F(CullingTest, oracle_marks_exactly_the_objects_that_cover_pixels) {
  gfx::Device device;
  render::Renderer renderer(device);
  std::string error;
  ASSERT_TRUE(renderer.init(error)) << error;
  renderer.set_lod_enabled(false);
  visibility::Culler culler(device, renderer);
  ASSERT_TRUE(culler.init(kW, kH, error)) << error;
  culler.params().algorithm = visibility::Algorithm::oracle;
  const gfx::TargetId ids = device.create_target(kW, kH, gfx::TargetFormat::r32ui);
  Drive d(device, renderer);
  for (int k = 0; k < 60; k += 7) {
    d.step(k);
    render::CameraView view;
    ASSERT_TRUE(renderer.camera_view(d.world(), kW, kH, view));
    gl_->bind_target();
    culler.cull(d.world(), d.hierarchy(), view, [&] { gl_->bind_target(); });
    std::vector<std::uint32_t> counts;
    ASSERT_TRUE(renderer.render_ids(d.world(), view, ids, true, counts));
    d.world().view<render::Renderable, scene::Visibility>().each(
        [&](ecs::Entity e, const render::Renderable&, scene::Visibility& v) {
          const std::uint32_t id = e.index() + 1;
          const bool covers = id < counts.size() && counts[id] > 0;
          EXPECT_EQ(v.visible, covers) << "frame " << k << " entity " << e.index();
        });
  }
}

TEST_F(CullingTest, algorithm_names_round_trip) {
  for (visibility::Algorithm a : visibility::kAlgorithms) {
    visibility::Algorithm parsed{};
    ASSERT_TRUE(visibility::parse_algorithm(visibility::to_string(a), parsed));
    EXPECT_EQ(parsed, a);
  }
  visibility::Algorithm x{};
  EXPECT_FALSE(visibility::parse_algorithm("chc+", x));
}
