// Exactness of the conservative culling algorithms against drawing everything (DESIGN.md §4): with
// threshold 0 every object-id frame of vfc, stop-and-wait, chc and chc++ equals the `none` frame, pixel for
// pixel, over a scripted drive with occluders, moving cars, sharp turns, the camera inside a car's box,
// and cars entering and leaving the view.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <algorithm>
#include <functional>
#include <random>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/visibility/culler.hpp"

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
    car_model_ = car_model;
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
    const cw::Status built = spatial::build_static_hierarchy(world_, hierarchy_);
    EXPECT_TRUE(static_cast<bool>(built)) << built.message();
    step(0);
  }

  // Moves everything to frame `k` (60 Hz).
  void step(int k) {
    const double t = k / 60.0;
    for (const Car& c : cars_) world_.get<scene::Transform>(c.e).position.z -= c.speed / 60.0;
    scene::Transform& cam = world_.get<scene::Transform>(camera_);
    // 60 m/s along −z, weaving ±3 m, with heading swings of up to ±35° (sharp turns).
    cam.position = glm::dvec3(3.0 * std::sin(t * 1.3), 1.0, -60.0 * t + camera_offset_z_);
    cam.rotation = glm::angleAxis(static_cast<float>(0.6 * std::sin(t * 2.1)), glm::vec3(0, 1, 0)) *
                   glm::angleAxis(-0.03f, glm::vec3(1, 0, 0));
    visibility::update_world_bounds(world_, renderer_);
    update_(world_, ecs::FrameTime{});
  }

  // Moves the camera `dz` m along z from now on (a teleport when large).
  void teleport(double dz) { camera_offset_z_ += dz; }
  // Adds a moving car `ahead_m` in front of the camera's track at frame k, in lane `lane` (0–3).
  ecs::Entity spawn_car(int k, double ahead_m, int lane) {
    const double z = -60.0 * (k / 60.0) + camera_offset_z_ - ahead_m;
    const ecs::Entity e = world_.create();
    world_.add<scene::Transform>(
        e, scene::Transform{{-5.25 + 3.5 * lane, 0.72, z}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    world_.add<render::Renderable>(e, render::Renderable{car_model_, glm::vec4(1.0f)});
    world_.add<scene::Visibility>(e);
    world_.add<spatial::WorldBounds>(e);
    world_.add<spatial::Dynamic>(e);
    cars_.push_back(Car{e, 20.0});
    return e;
  }
  void despawn(ecs::Entity e) {
    cars_.erase(std::remove_if(cars_.begin(), cars_.end(), [&](const Car& c) { return c.e == e; }),
                cars_.end());
    EXPECT_TRUE(static_cast<bool>(world_.destroy(e)));
  }
  const std::vector<Car>& cars() const { return cars_; }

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
  std::uint32_t car_model_ = 0;
  double camera_offset_z_ = 0.0;
};

// A device, a renderer with LOD off and a culler at kW × kH, for the tests that drive the culler by hand.
struct Rig {
  gfx::Device device;
  render::Renderer renderer{device};
  visibility::Culler culler{device, renderer};
  std::string error;
  bool ok = false;
  Rig() {
    Status st = renderer.init();
    if (st) st = culler.init(kW, kH);
    ok = static_cast<bool>(st);
    error = st.message();
    renderer.set_lod_enabled(false);
  }
};

struct DriveResult {
  std::uint64_t queries = 0;
  std::uint32_t frames_checked = 0;
  std::uint32_t camera_inside_frames = 0;
  std::uint64_t rendered = 0, candidates = 0;
  std::uint32_t resets = 0;
};

class CullingTest : public test::GlTest {
 protected:
  CullingTest() : GlTest(kW, kH) {}

  // `before(k, drive, culler)` runs before frame k moves (spawns, teleports, parameter changes).
  using Hook = std::function<void(int, Drive&, visibility::Culler&)>;
  DriveResult drive(visibility::Algorithm algorithm, int frames, const Hook& before = {}) {
    DriveResult out;
    Rig rig;
    EXPECT_TRUE(rig.ok) << rig.error;
    gfx::Device& device = rig.device;
    render::Renderer& renderer = rig.renderer;
    visibility::Culler& culler = rig.culler;
    culler.params().algorithm = algorithm;
    culler.params().threshold_px = 0.0f;
    const gfx::TargetId ids = device.create_target(kW, kH, gfx::TargetFormat::r32ui);
    Drive d(device, renderer);
    std::vector<std::uint32_t> counts;
    std::vector<std::uint32_t> reference, culled;
    for (int k = 0; k < frames; ++k) {
      if (before) before(k, d, culler);
      d.step(k);
      render::CameraView view;
      EXPECT_TRUE(renderer.camera_view(d.world(), kW, kH, view));
      gl_->bind_target();
      const visibility::CullStats s =
          culler.cull(d.world(), d.hierarchy(), view, [&] { gl_->bind_target(); });
      out.queries += s.queries;
      out.resets += s.coherence_reset ? 1u : 0u;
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
  Rig rig;
  ASSERT_TRUE(rig.ok) << rig.error;
  gfx::Device& device = rig.device;
  render::Renderer& renderer = rig.renderer;
  visibility::Culler& culler = rig.culler;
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

TEST_F(CullingTest, teleport_resets_coherence_and_spawns_and_despawns_stay_exact) {
  for (visibility::Algorithm a : {visibility::Algorithm::chc, visibility::Algorithm::chcpp}) {
    std::vector<ecs::Entity> spawned;
    const DriveResult r = drive(a, 150, [&](int k, Drive& d, visibility::Culler&) {
      if (k == 40) d.teleport(-400.0);  // 400 m in one frame: coherence must be reset
      if (k % 9 == 0) spawned.push_back(d.spawn_car(k, 30.0 + (k % 4) * 25.0, k % 4));  // in view
      if (k % 13 == 0 && !spawned.empty()) {
        d.despawn(spawned.front());
        spawned.erase(spawned.begin());
      }
    });
    EXPECT_EQ(r.frames_checked, 150u) << visibility::to_string(a);
    EXPECT_EQ(r.resets, 1u) << visibility::to_string(a) << ": one teleport, one reset";
  }
}

TEST_F(CullingTest, adaptive_draws_nothing_beyond_the_lookahead_distance) {
  Rig rig;
  ASSERT_TRUE(rig.ok) << rig.error;
  gfx::Device& device = rig.device;
  render::Renderer& renderer = rig.renderer;
  visibility::Culler& culler = rig.culler;
  culler.params().algorithm = visibility::Algorithm::adaptive;
  culler.params().cascade.enabled = false;  // only the look-ahead
  const double speed = 10.0;                // m/s: d(v) = 200 + 10·12 = 320 m
  culler.set_motion(visibility::EgoMotion{speed, 0.0});
  const double d = visibility::lookahead_distance(culler.params().lookahead, speed);
  ASSERT_DOUBLE_EQ(d, 320.0);
  Drive drive(device, renderer);
  // A fog near enough that it has faded objects at d(v) below level 2's contrast (16/255 beyond
  // 0.707 × 400 = 283 m), so the thesis's d(v) is the look-ahead: it is never nearer than the fog allows.
  renderer.lighting().fog_distance_m = 400.0;
  ASSERT_LT(visibility::fog_hidden_distance(400.0, visibility::level_contrast(2)), d);
  const double scene_fog = renderer.lighting().fog_distance_m;
  std::uint32_t beyond_in_frustum = 0;
  for (int k = 0; k < 90; ++k) {
    drive.step(k);
    render::CameraView view;
    ASSERT_TRUE(renderer.camera_view(drive.world(), kW, kH, view));
    gl_->bind_target();
    const visibility::CullStats s =
        culler.cull(drive.world(), drive.hierarchy(), view, [&] { gl_->bind_target(); });
    EXPECT_DOUBLE_EQ(s.lookahead_m, d);
    EXPECT_EQ(renderer.lighting().fog_distance_m, scene_fog)
        << "fog is the scene's (weather), never a culling knob";
    drive.world().view<scene::Transform, render::Renderable, scene::Visibility>().each(
        [&](const scene::Transform& t, const render::Renderable& r, const scene::Visibility& v) {
          const math::Aabb b = visibility::world_bounds_of(renderer, t, r);
          const glm::dvec3 lo(b.min), hi(b.max);
          const glm::dvec3 q = glm::clamp(view.eye, lo, hi);  // nearest point of the box
          const double dist = glm::length(q - view.eye);
          if (v.visible) {
            EXPECT_LE(dist, d + 1e-3) << "frame " << k;
          }
          if (dist > d + 50.0 && std::abs(q.x - view.eye.x) < 0.5 * dist) ++beyond_in_frustum;
        });
  }
  EXPECT_GT(beyond_in_frustum, 0u)
      << "the drive must have objects beyond d(v) ahead, or the test proves nothing";
}

TEST_F(CullingTest, adaptive_applies_each_bands_threshold_to_the_nodes_in_that_band) {
  // Level 4 bands: < 30 m: 2 px, < 100 m: 8 px, < 300 m: 16 px, beyond: 32 px. In each band one box
  // covers about a third of the band's threshold (it must be culled) and one covers about five times
  // it (it must be drawn). Coverage of an s × s face at distance z: (f s / z)² px, f = focal length.
  Rig rig;
  ASSERT_TRUE(rig.ok) << rig.error;
  gfx::Device& device = rig.device;
  render::Renderer& renderer = rig.renderer;
  visibility::Culler& culler = rig.culler;
  culler.params().algorithm = visibility::Algorithm::adaptive;
  culler.params().lookahead.enabled = false;
  culler.params().speed_aware_interval = false;
  culler.params().cascade.level = 4;
  const std::uint32_t grey = renderer.add_material({{0.6f, 0.6f, 0.6f, 1.0f}, {}});
  const float focal = 0.5f * kH / std::tan(0.5f * glm::radians(60.0f));
  ecs::World world;
  struct Probe {
    ecs::Entity e;
    bool expect_visible;
    double z;
  };
  std::vector<Probe> probes;
  const struct {
    double z;
    float threshold;
  } bands[] = {{65.0, 8.0f}, {200.0, 16.0f}, {600.0, 32.0f}};
  int slot = 0;
  for (const auto& b : bands) {
    for (const float factor : {0.33f, 5.0f}) {
      const float side = std::sqrt(factor * b.threshold) * static_cast<float>(b.z) / focal;  // m
      const gfx::MeshId mesh = [&] {
        const assets::MeshData m = assets::make_box(glm::vec3(0.5f * side));
        return device.create_mesh(m.vertices, m.indices);
      }();
      const ecs::Entity e = world.create();
      // Spread across the view so that none hides another: x at ±(0.1..0.3) of the half-width.
      const double x =
          (slot % 2 ? 1.0 : -1.0) * (0.1 + 0.1 * (slot / 2)) * b.z * std::tan(glm::radians(30.0)) * kW / kH;
      world.add<scene::Transform>(e,
                                  scene::Transform{{x, 0.0, -b.z}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
      world.add<render::Renderable>(e, render::Renderable{renderer.add_mesh(mesh, grey), glm::vec4(1.0f)});
      world.add<scene::Visibility>(e);
      world.add<spatial::WorldBounds>(e);
      probes.push_back(Probe{e, factor > 1.0f, b.z});
      ++slot;
    }
  }
  const ecs::Entity cam = world.create();
  world.add<scene::Transform>(cam);
  world.add<render::Camera>(cam, render::Camera{60.0f, 0.1f, 3000.0f});
  world.add<render::ActiveCamera>(cam);
  visibility::update_world_bounds(world, renderer, false);
  spatial::SceneHierarchy hierarchy;
  ASSERT_TRUE(static_cast<bool>(spatial::build_static_hierarchy(world, hierarchy)));
  // 24 frames from the fixed camera: the first treat everything as visible; then the bands decide.
  auto settle = [&] {
    for (int k = 0; k < 24; ++k) {
      render::CameraView view;
      ASSERT_TRUE(renderer.camera_view(world, kW, kH, view));
      gl_->bind_target();
      culler.cull(world, hierarchy, view, [&] { gl_->bind_target(); });
    }
  };
  settle();
  for (const Probe& p : probes) {
    EXPECT_EQ(world.get<scene::Visibility>(p.e).visible, p.expect_visible)
        << "box at " << p.z << " m, expected " << (p.expect_visible ? "drawn" : "culled");
  }
  // The control: without the cascade every box covers pixels, so every box is drawn.
  culler.params().cascade.enabled = false;
  settle();
  for (const Probe& p : probes)
    EXPECT_TRUE(world.get<scene::Visibility>(p.e).visible) << "box at " << p.z << " m";
}
