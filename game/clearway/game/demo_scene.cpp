#include "clearway/game/demo_scene.hpp"

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <random>
#include <vector>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/visibility/culler.hpp"

namespace cw::game {
namespace {

// Components of the demo. Units are metres and m/s, +y up, cars drive towards −z.
struct Speed {
  float value = 0;  // m/s along −z
};
struct EgoCar {};
struct FollowsCamera {};  // ground and road strips that move with the camera in whole texture periods

constexpr float kLaneWidth = 3.5f;  // m, a typical motorway lane
constexpr float kRoadWidth = 3 * kLaneWidth + 1.0f;
constexpr float kLoopLength = 600.0f;    // m: traffic wraps around this stretch ahead of the ego car
constexpr float kMarkingPeriod = 12.0f;  // m: a 4 m dash and an 8 m gap

// Asphalt with edge lines and dashed lane lines, one 12 m period along v. Lane markings live in the
// road's texture rather than as coplanar decals, so no depth tie ever decides a pixel (DESIGN.md §4).
std::vector<std::uint8_t> road_texture(int w, int h) {
  std::vector<std::uint8_t> px;
  px.reserve(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float across =
          (static_cast<float>(x) + 0.5f) / static_cast<float>(w) * kRoadWidth - 0.5f * kRoadWidth;  // m
      const float along = (static_cast<float>(y) + 0.5f) / static_cast<float>(h) * kMarkingPeriod;  // m
      const float edge = std::abs(std::abs(across) - 1.5f * kLaneWidth);
      const float lane = std::abs(std::abs(across) - 0.5f * kLaneWidth);
      const bool white = edge < 0.12f || (lane < 0.08f && along < 4.0f);
      const std::uint8_t grey = static_cast<std::uint8_t>(58 + ((x * 7 + y * 13) % 5));  // slight grain
      const std::uint8_t c = white ? 235 : grey;
      px.insert(px.end(), {c, c, static_cast<std::uint8_t>(white ? 235 : grey + 3), 255});
    }
  }
  return px;
}

}  // namespace

struct DemoScene::Gpu {
  gfx::Device device;
  render::Renderer renderer{device};
  visibility::Culler culler{device, renderer};
  spatial::SceneHierarchy hierarchy;
  spatial::SpatialUpdate spatial_update{hierarchy};
  visibility::CullStats cull_stats;
};

Result<std::unique_ptr<DemoScene>> DemoScene::create(gfx::GlContext& gl, const DemoOptions& options) {
  std::unique_ptr<DemoScene> scene(new DemoScene());
  scene->gpu_ = std::make_unique<Gpu>();
  gfx::Device& device = scene->gpu_->device;
  render::Renderer& renderer = scene->gpu_->renderer;
  if (Status st = renderer.init(); !st) return st;
  renderer.set_shading(options.shading);
  renderer.lighting().fog_distance_m = 450.0;

  const std::vector<std::uint8_t> road_px = road_texture(256, 512);
  gfx::TextureDesc td;
  td.width = 256;
  td.height = 512;
  td.rgba = road_px.data();
  const std::uint32_t road_material = renderer.add_material({glm::vec4(1.0f), device.create_texture(td)});
  const std::uint32_t grass_material = renderer.add_material({{0.30f, 0.52f, 0.25f, 1.0f}, {}});

  auto upload = [&device](const assets::MeshData& m) { return device.create_mesh(m.vertices, m.indices); };
  const float strip = 1500.0f;  // m
  assets::MeshData road = assets::make_ground_quad(kRoadWidth, strip, 1.0f);
  for (gfx::Vertex& v : road.vertices) v.uv[1] *= strip / kMarkingPeriod;  // one texture period per 12 m
  const gfx::MeshId road_mesh = upload(road);
  const gfx::MeshId ground_mesh = upload(assets::make_ground_quad(3000.0f, strip));
  // The default vehicles, generated in memory (the build also writes them to build/assets/vehicles/).
  render::UploadOptions upload_options;
  upload_options.cache_dir = options.lod_cache_dir;
  upload_options.tinted_materials = {"paint"};
  const Result<std::uint32_t> sedan_id =
      render::upload_model(device, renderer, content::make_vehicle(content::sedan()), upload_options);
  if (!sedan_id) return sedan_id.status();
  const Result<std::uint32_t> van_id =
      render::upload_model(device, renderer, content::make_vehicle(content::van()), upload_options);
  if (!van_id) return van_id.status();
  const std::uint32_t sedan = *sedan_id, van = *van_id;

  scene->world_ = std::make_unique<ecs::World>();
  ecs::World& w = *scene->world_;
  auto add_static = [&w, &renderer](gfx::MeshId mesh, std::uint32_t material, glm::dvec3 pos) {
    const ecs::Entity e = w.create();
    w.add<scene::Transform>(e, scene::Transform{pos, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    w.add<render::Renderable>(e, render::Renderable{renderer.add_mesh(mesh, material), glm::vec4(1.0f)});
    w.add<FollowsCamera>(e);
  };
  add_static(ground_mesh, grass_material, {0.0, 0.0, 0.0});
  add_static(road_mesh, road_material, {0.0, 0.02, 0.0});  // 2 cm above the grass: never coplanar

  // Traffic: boxes in three lanes, positions and speeds from the seed (deterministic).
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<float> along(-kLoopLength, 0.0f);
  std::uniform_real_distribution<float> speed(18.0f, 33.0f);
  std::uniform_int_distribution<int> lane(0, 2);
  for (std::uint32_t i = 0; i < options.cars; ++i) {
    const ecs::Entity car = w.create();
    const double x = (static_cast<double>(lane(rng)) - 1.0) * kLaneWidth;
    // Models face +z (glTF); traffic drives towards −z, so turn them half a revolution about +y.
    const glm::quat heading = glm::angleAxis(std::numbers::pi_v<float>, glm::vec3(0.0f, 1.0f, 0.0f));
    w.add<scene::Transform>(car, scene::Transform{{x, 0.0, along(rng)}, heading, glm::vec3(1.0f)});
    w.add<Speed>(car, speed(rng));
    const bool is_van = rng() % 10 < 3;  // 30% vans
    // Five of the paints, cycled: the smoke demo's reference frames are of these.
    w.add<render::Renderable>(car, render::Renderable{is_van ? van : sedan, content::kCarPaints[i % 5]});
    // Culled by the visibility system, through the dynamic tree.
    w.add<scene::Visibility>(car);
    w.add<spatial::LocalBounds>(car, spatial::LocalBounds{renderer.model(is_van ? van : sedan)->bounds});
    w.add<spatial::WorldBounds>(car);
    w.add<spatial::Dynamic>(car);
  }
  const ecs::Entity ego = w.create();
  w.add<scene::Transform>(ego, scene::Transform{{0.0, 0.0, 20.0}, glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
  w.add<Speed>(ego, static_cast<float>(options.ego_speed));
  w.add<EgoCar>(ego);
  const ecs::Entity camera = w.create();
  w.add<scene::Transform>(camera);
  w.add<render::Camera>(camera, render::Camera{60.0f, 0.1f, 2000.0f});
  w.add<render::ActiveCamera>(camera);
  auto& s = w.schedule();
  // The first group or system that cannot be registered fails the scene, naming it.
  ecs::Status registered;
  auto check = [&registered](ecs::Status st) { ecs::keep_first_failure(registered, std::move(st)); };
  check(w.group<scene::Transform, Speed>());
  check(s.add<scene::Transform, Speed>(
      "toy_traffic", ecs::Phase::simulation, [](ecs::World& world, const ecs::FrameTime& t) {
        // Constant-speed kinematics; cars that fall too far behind the ego car wrap ahead of it.
        double ego_z = 0.0;
        world.view<scene::Transform, EgoCar>().each(
            [&ego_z](const scene::Transform& tr, EgoCar&) { ego_z = tr.position.z; });
        world.view<scene::Transform, Speed>().each([&t, ego_z](scene::Transform& tr, const Speed& v) {
          tr.position.z -= v.value * t.dt;
          if (tr.position.z > ego_z + 50.0) tr.position.z -= kLoopLength;
          if (tr.position.z < ego_z - kLoopLength + 50.0) tr.position.z += kLoopLength;
        });
      }));
  check(s.add<render::ActiveCamera>(
      "driver_camera", ecs::Phase::late_update, [](ecs::World& world, const ecs::FrameTime&) {
        glm::dvec3 ego_pos{0.0};
        world.view<scene::Transform, EgoCar>().each(
            [&ego_pos](const scene::Transform& tr, EgoCar&) { ego_pos = tr.position; });
        world.view<scene::Transform, render::ActiveCamera>().each([ego_pos](scene::Transform& c,
                                                                            render::ActiveCamera&) {
          c.position = ego_pos + glm::dvec3(0.0, 1.2, 0.0);                  // driver's eye height, m
          c.rotation = glm::angleAxis(-0.05f, glm::vec3(1.0f, 0.0f, 0.0f));  // looking slightly down the road
        });
        // Ground and road follow in whole marking periods, so the texture never slides.
        const double z = std::floor(ego_pos.z / kMarkingPeriod) * kMarkingPeriod;
        world.view<scene::Transform, FollowsCamera>().each(
            [z](scene::Transform& tr, FollowsCamera&) { tr.position.z = z; });
      }));
  if (Status st = scene->gpu_->culler.init(gl.width(), gl.height()); !st) return st;
  scene->gpu_->culler.params().algorithm = options.algorithm;
  gfx::GlContext* context = &gl;
  check(visibility::add_visibility_systems(w, scene->gpu_->culler, renderer, scene->gpu_->hierarchy,
                                           scene->gpu_->spatial_update, gl.width(), gl.height(),
                                           [context] { context->bind_target(); }, scene->gpu_->cull_stats));
  check(render::add_render_system(w, renderer, gl.width(), gl.height(), /*clear=*/false,
                                  &scene->gpu_->culler.visible_list()));
  if (!registered) return Status(registered.code(), "smoke demo: " + registered.message());
  scene->gl_ = &gl;
  return scene;
}

DemoScene::~DemoScene() {
  world_.reset();
  gpu_.reset();
}

void DemoScene::frame(std::int64_t frame_ns) {
  gl_->bind_target();
  world_->run_frame_ns(frame_ns);
}

const visibility::CullStats& DemoScene::cull_stats() const {
  return gpu_->cull_stats;
}

}  // namespace cw::game
