// The render system on the headless context (llvmpipe renders bit-exactly, DESIGN.md §6).
#include "clearway/render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/model_upload.hpp"
#include "clearway/scene/components.hpp"

using namespace cw;

namespace {

render::Renderer* g_renderer = nullptr;  // the renderer of the running test, for add_object

gfx::MeshId upload(gfx::Device& d, const assets::MeshData& m) {
  return d.create_mesh(m.vertices, m.indices);
}

ecs::Entity add_object(ecs::World& w, gfx::MeshId mesh, std::uint32_t material, glm::dvec3 pos,
                       glm::vec4 tint = glm::vec4(1.0f), glm::quat rot = glm::quat(1, 0, 0, 0)) {
  const ecs::Entity e = w.create();
  w.add<scene::Transform>(e, scene::Transform{pos, rot, glm::vec3(1.0f)});
  w.add<render::Renderable>(e, render::Renderable{g_renderer->add_mesh(mesh, material), tint});
  return e;
}

ecs::Entity add_camera(ecs::World& w, glm::dvec3 eye, glm::quat rot, float fov = 60.0f) {
  const ecs::Entity c = w.create();
  w.add<scene::Transform>(c, scene::Transform{eye, rot, glm::vec3(1.0f)});
  w.add<render::Camera>(c, render::Camera{fov, 0.1f, 500.0f});
  w.add<render::ActiveCamera>(c);
  return c;
}

// A fixed scene: ground, a checker-textured wall, three tinted boxes, fog; `offset` moves everything.
void build_scene(ecs::World& w, gfx::Device& d, render::Renderer& r, glm::dvec3 offset) {
  static std::vector<std::uint8_t> checker;
  if (checker.empty()) {
    for (int y = 0; y < 8; ++y) {
      for (int x = 0; x < 8; ++x) {
        const std::uint8_t c = ((x + y) % 2) ? 230 : 40;
        checker.insert(checker.end(), {c, c, c, 255});
      }
    }
  }
  gfx::TextureDesc td;
  td.width = td.height = 8;
  td.rgba = checker.data();
  td.mipmaps = false;
  const gfx::TextureId tex = d.create_texture(td);
  const std::uint32_t grass = r.add_material({{0.35f, 0.55f, 0.25f, 1.0f}, {}});
  const std::uint32_t wall = r.add_material({{1.0f, 0.9f, 0.8f, 1.0f}, tex});
  const std::uint32_t paint = r.add_material({{1.0f, 1.0f, 1.0f, 1.0f}, {}});
  const gfx::MeshId ground = upload(d, assets::make_ground_quad(400.0f, 400.0f));
  const gfx::MeshId board = upload(d, assets::make_wall_quad(8.0f, 4.0f));
  const gfx::MeshId box = upload(d, assets::make_box({0.9f, 0.7f, 2.3f}));
  add_object(w, ground, grass, offset + glm::dvec3(0, 0, 0));
  add_object(w, board, wall, offset + glm::dvec3(0, 2.0, -30.0));
  add_object(w, box, paint, offset + glm::dvec3(-3.5, 0.7, -12.0), {0.8f, 0.1f, 0.1f, 1.0f});
  add_object(w, box, paint, offset + glm::dvec3(0.0, 0.7, -20.0), {0.1f, 0.2f, 0.8f, 1.0f},
             glm::angleAxis(0.4f, glm::vec3(0, 1, 0)));
  add_object(w, box, paint, offset + glm::dvec3(3.5, 0.7, -60.0), {0.9f, 0.7f, 0.1f, 1.0f});
  add_camera(w, offset + glm::dvec3(0.5, 1.6, 0.0), glm::angleAxis(-0.08f, glm::vec3(1, 0, 0)));
  r.lighting().fog_distance_m = 150.0;
}

class RenderTest : public test::GlTest {
 protected:
  std::vector<std::uint8_t> render_scene(glm::dvec3 offset,
                                         render::Shading shading = render::Shading::per_vertex) {
    gfx::Device device;
    render::Renderer renderer(device);
    const Status st = renderer.init();
    EXPECT_TRUE(st) << st.message();
    renderer.set_shading(shading);
    g_renderer = &renderer;
    ecs::World w;
    build_scene(w, device, renderer, offset);
    render::CameraView view;
    EXPECT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
    gl_->bind_target();
    stats_ = renderer.render(w, view);
    return gl_->read_rgba();
  }
  render::RenderStats stats_;
};

}  // namespace

TEST_F(RenderTest, golden_image_of_the_fixed_scene_matches_exactly) {
  const std::vector<std::uint8_t> px = render_scene(glm::dvec3(0.0));
  const std::string golden = std::string(CW_GOLDEN_DIR) + "/render_basic.png";
  if (std::getenv("CW_UPDATE_GOLDEN")) {
    const Status st = gfx::write_png(golden, gl_->width(), gl_->height(), px);
    ASSERT_TRUE(st) << st.message();
  }
  int w = 0, h = 0;
  std::vector<std::uint8_t> expected;
  const Status read = gfx::read_png(golden, w, h, expected);
  ASSERT_TRUE(read) << read.message() << " (CW_UPDATE_GOLDEN=1 writes it)";
  ASSERT_EQ(w, gl_->width());
  ASSERT_EQ(h, gl_->height());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < px.size(); i += 4) {
    for (int c = 0; c < 4; ++c) {
      if (px[i + c] != expected[i + c]) {
        ++differing;
        break;
      }
    }
  }
  if (differing) {
    const std::string actual = std::string(CW_TEST_OUT_DIR) + "/render_basic.actual.png";
    (void)gfx::write_png(actual, gl_->width(), gl_->height(), px);  // best effort: only for looking at
    ADD_FAILURE() << differing << " pixels differ from " << golden << "; this frame is in " << actual;
  }
  EXPECT_EQ(stats_.drawn_objects, 5u);
}

TEST_F(RenderTest, scene_100_km_from_the_origin_renders_the_same_image) {
  const std::vector<std::uint8_t> near_origin = render_scene(glm::dvec3(0.0));
  const std::vector<std::uint8_t> far_away = render_scene(glm::dvec3(100'000.0, 35.0, -100'000.0));
  std::size_t differing = 0;
  for (std::size_t i = 0; i < near_origin.size(); i += 4) {
    differing += near_origin[i] != far_away[i] || near_origin[i + 1] != far_away[i + 1] ||
                 near_origin[i + 2] != far_away[i + 2];
  }
  // Camera-relative rendering subtracts in double: the float inputs to the GPU are identical.
  EXPECT_EQ(differing, 0u);
}

namespace {

// The largest difference of any channel between two RGBA images, in 1/255 steps.
int max_channel_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

TEST_F(RenderTest, per_vertex_lighting_equals_per_pixel_lighting_on_flat_faces) {
  // Every face of the fixed scene is flat, so its normal is the same at all three vertices: the Lambert
  // term is constant across each triangle and interpolating it (Gouraud) loses nothing. Only the float
  // rounding of the interpolated normal may differ, which moves a channel by at most one step.
  const std::vector<std::uint8_t> vertex = render_scene(glm::dvec3(0.0), render::Shading::per_vertex);
  const std::vector<std::uint8_t> pixel = render_scene(glm::dvec3(0.0), render::Shading::per_pixel);
  ASSERT_EQ(vertex.size(), pixel.size());
  EXPECT_LE(max_channel_difference(vertex, pixel), 1);
}

TEST_F(RenderTest, per_vertex_lighting_of_a_sphere_stays_within_the_gouraud_bound) {
  // On a curved surface the two differ. With unit vertex normals n_i, c_i = n_i·l and the fragment's
  // perspective-correct barycentrics b_i, per-pixel lighting is max(Σ b_i c_i / |Σ b_i n_i|, 0) and
  // Gouraud is Σ b_i max(c_i, 0). If every pair of a triangle's normals is at most h apart,
  // |Σ b_i n_i| ≥ cos h, so normalising changes the term by at most 1/cos h − 1; and the clamp changes
  // it by min(Σ⁺, Σ⁻) ≤ (c_max − c_min)/4 ≤ h/4 (only where the triangle straddles the terminator).
  // The colour is white × (ambient + sun · term), so the bound is sun · (1/cos h − 1 + h/4) plus one step
  // of rounding in each image.
  const assets::MeshData sphere = assets::make_uv_sphere(1.0f, 64, 32);
  double h = 0.0;
  for (std::size_t t = 0; t + 2 < sphere.indices.size(); t += 3) {
    for (int a = 0; a < 3; ++a) {
      const float* na = sphere.vertices[sphere.indices[t + a]].normal;
      const float* nb = sphere.vertices[sphere.indices[t + (a + 1) % 3]].normal;
      const double dot = static_cast<double>(na[0]) * nb[0] + static_cast<double>(na[1]) * nb[1] +
                         static_cast<double>(na[2]) * nb[2];
      h = std::max(h, std::acos(std::clamp(dot, -1.0, 1.0)));
    }
  }
  ASSERT_GT(h, 0.05);  // a smooth-normal mesh
  ASSERT_LT(h, 0.3);
  std::vector<std::uint8_t> image[2];
  float sun = 0.0f;
  for (int k = 0; k < 2; ++k) {
    gfx::Device device;
    render::Renderer renderer(device);
    const Status st = renderer.init();
    ASSERT_TRUE(st) << st.message();
    renderer.set_shading(k == 0 ? render::Shading::per_vertex : render::Shading::per_pixel);
    g_renderer = &renderer;
    // The sun from the side, so the terminator crosses the visible half of the sphere.
    renderer.lighting().sun_direction = glm::vec3(1.0f, 0.3f, 0.2f);
    renderer.lighting().fog_distance_m = 0.0;
    sun = std::max({renderer.lighting().sun_colour.r, renderer.lighting().sun_colour.g,
                    renderer.lighting().sun_colour.b});
    ecs::World w;
    add_object(w, upload(device, sphere), 0, glm::dvec3(0.0, 0.0, -3.0));
    add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0));
    render::CameraView view;
    ASSERT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
    gl_->bind_target();
    renderer.render(w, view);
    image[k] = gl_->read_rgba();
  }
  const double bound = sun * (1.0 / std::cos(h) - 1.0 + h / 4.0);
  const int allowed = static_cast<int>(std::floor(bound * 255.0)) + 1;
  const int worst = max_channel_difference(image[0], image[1]);
  EXPECT_LE(worst, allowed) << "h = " << h << " rad";
  EXPECT_GT(worst, 0) << "the two shadings gave the same image: set_shading did not take effect";
}

TEST_F(RenderTest, instances_of_one_mesh_and_material_are_one_draw_call) {
  gfx::Device device;
  render::Renderer renderer(device);
  const Status st = renderer.init();
  ASSERT_TRUE(st) << st.message();
  g_renderer = &renderer;
  ecs::World w;
  const gfx::MeshId box = upload(device, assets::make_box({0.5f, 0.5f, 0.5f}));
  for (int i = 0; i < 10; ++i) add_object(w, box, 0, glm::dvec3(i * 2.0 - 9.0, 0.0, -15.0));
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0));
  render::CameraView view;
  ASSERT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
  gl_->bind_target();
  const render::RenderStats s = renderer.render(w, view);
  EXPECT_EQ(s.drawn_objects, 10u);
  EXPECT_EQ(s.draw_calls, 1u);
  EXPECT_EQ(s.drawn_triangles, 120u);
}

// Drawing from a visibility system's list: only the listed entities are drawn, whatever their
// Visibility says, and the listed ones give the same image as the walk over every renderable when the
// list holds exactly the visible ones.
TEST_F(RenderTest, a_visible_list_draws_exactly_its_entities_and_matches_the_full_walk) {
  gfx::Device device;
  render::Renderer renderer(device);
  const Status st = renderer.init();
  ASSERT_TRUE(st) << st.message();
  g_renderer = &renderer;
  ecs::World w;
  const gfx::MeshId box = upload(device, assets::make_box({0.5f, 0.5f, 0.5f}));
  std::vector<ecs::Entity> all, shown;
  for (int i = 0; i < 10; ++i) {
    const ecs::Entity e = add_object(w, box, 0, glm::dvec3(i * 2.0 - 9.0, 0.0, -15.0));
    w.add<scene::Visibility>(e, scene::Visibility{i % 3 != 0});
    all.push_back(e);
    if (i % 3 != 0) shown.push_back(e);
  }
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0));
  render::CameraView view;
  ASSERT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
  gl_->bind_target();
  EXPECT_EQ(renderer.render(w, view).drawn_objects, shown.size());
  const std::vector<std::uint8_t> walked = gl_->read_rgba();
  EXPECT_EQ(renderer.render(w, view, std::span<const ecs::Entity>(shown), true).drawn_objects, shown.size());
  EXPECT_EQ(gl_->read_rgba(), walked);
  // The list rules: a hidden entity in it is drawn, and the image changes.
  EXPECT_EQ(renderer.render(w, view, std::span<const ecs::Entity>(all), true).drawn_objects, all.size());
  EXPECT_NE(gl_->read_rgba(), walked);
  EXPECT_EQ(renderer.render(w, view, std::span<const ecs::Entity>(), true).drawn_objects, 0u);
}

class IdPassTest : public test::GlTest {
 protected:
  IdPassTest() : GlTest(64, 64) {}
};

TEST_F(IdPassTest, quad_covering_a_known_rectangle_counts_its_pixels) {
  gfx::Device device;
  render::Renderer renderer(device);
  const Status st = renderer.init();
  ASSERT_TRUE(st) << st.message();
  g_renderer = &renderer;
  ecs::World w;
  // With a 90° vertical field of view and a square target, the plane at 1 m spans [-1, 1] in x and y.
  // A 1 × 1 m quad centred there covers NDC [-0.5, 0.5]², i.e. pixel columns and rows 16..47 of 64:
  // 32 × 32 = 1024 pixels. Its edges fall on pixel borders, never on centres, so no tie rule applies.
  const gfx::MeshId quad = upload(device, assets::make_wall_quad(1.0f, 1.0f));
  const ecs::Entity front = add_object(w, quad, 0, glm::dvec3(0.0, 0.0, -1.0));
  // A larger quad 2 m behind: visible around the first one only. At 3 m the view spans [-3, 3]; a 3 × 3 m
  // quad covers NDC [-0.5, 0.5]² too, so it is hidden entirely behind the first one.
  const ecs::Entity hidden =
      add_object(w, upload(device, assets::make_wall_quad(3.0f, 3.0f)), 0, glm::dvec3(0, 0, -3.0));
  // A 6 × 6 m quad at 6 m spans NDC [-0.5, 0.5]² as well; moved right by 3 m it covers NDC [0, 1] × [-0.5,
  // 0.5] minus what the front quad hides ([0, 0.5] × [-0.5, 0.5]): columns 48..63 of rows 16..47 = 16 × 32 =
  // 512.
  const ecs::Entity side =
      add_object(w, upload(device, assets::make_wall_quad(6.0f, 6.0f)), 0, glm::dvec3(3.0, 0, -6.0));
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0), 90.0f);

  const gfx::TargetId ids = device.create_target(64, 64, gfx::TargetFormat::r32ui);
  ASSERT_TRUE(ids.valid()) << device.last_error();
  render::CameraView view;
  ASSERT_TRUE(renderer.camera_view(w, 64, 64, view));
  std::vector<std::uint32_t> counts;
  ASSERT_TRUE(renderer.render_ids(w, view, ids, true, counts));
  ASSERT_GT(counts.size(), side.index() + 1);
  EXPECT_EQ(counts[front.index() + 1], 1024u);
  EXPECT_EQ(counts[hidden.index() + 1], 0u);
  EXPECT_EQ(counts[side.index() + 1], 512u);
  EXPECT_EQ(counts[0], 64u * 64u - 1024u - 512u);  // background
}

TEST_F(IdPassTest, entities_marked_invisible_are_not_drawn) {
  gfx::Device device;
  render::Renderer renderer(device);
  const Status st = renderer.init();
  ASSERT_TRUE(st) << st.message();
  g_renderer = &renderer;
  ecs::World w;
  const gfx::MeshId quad = upload(device, assets::make_wall_quad(1.0f, 1.0f));
  const ecs::Entity e = add_object(w, quad, 0, glm::dvec3(0.0, 0.0, -1.0));
  w.add<scene::Visibility>(e, scene::Visibility{false});
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0), 90.0f);
  const gfx::TargetId ids = device.create_target(64, 64, gfx::TargetFormat::r32ui);
  render::CameraView view;
  ASSERT_TRUE(renderer.camera_view(w, 64, 64, view));
  std::vector<std::uint32_t> counts;
  ASSERT_TRUE(renderer.render_ids(w, view, ids, false, counts));
  EXPECT_EQ(counts.size() > e.index() + 1 ? counts[e.index() + 1] : 0u, 0u);
  ASSERT_TRUE(renderer.render_ids(w, view, ids, true, counts));  // the oracle's view ignores Visibility
  EXPECT_EQ(counts[e.index() + 1], 1024u);
  gl_->bind_target();
  EXPECT_EQ(renderer.render(w, view).drawn_objects, 0u);
}

namespace {
assets::Model sphere_model() {
  assets::Model m;
  m.source = "sphere";
  assets::ModelMesh mesh;
  mesh.name = "sphere";
  mesh.primitives.push_back({assets::make_uv_sphere(1.0f, 64, 32), -1});
  m.meshes.push_back(mesh);
  assets::ModelNode n;
  n.name = "sphere";
  n.mesh = 0;
  m.nodes.push_back(n);
  m.roots.push_back(0);
  return m;
}
// A renderer with the LOD chain of sphere_model(), uploaded through the LOD cache; model 0 on failure.
std::uint32_t sphere_with_lods(gfx::Device& device, render::Renderer& renderer) {
  const Status st = renderer.init();
  EXPECT_TRUE(st) << st.message();
  render::UploadOptions opt;
  opt.cache_dir = std::string(CW_TEST_OUT_DIR) + "/lod_cache";
  const Result<std::uint32_t> model = render::upload_model(device, renderer, sphere_model(), opt);
  EXPECT_TRUE(model) << model.message();
  return *model;
}

}  // namespace

TEST_F(RenderTest, distant_objects_are_drawn_at_coarser_lod_levels) {
  gfx::Device device;
  render::Renderer renderer(device);
  const std::uint32_t model = sphere_with_lods(device, renderer);
  ASSERT_NE(model, 0u);
  const render::RenderModel* rm = renderer.model(model);
  ASSERT_EQ(rm->lod_triangles.size(), 4u);
  EXPECT_EQ(rm->lod_triangles[0], 64u * 31u * 2u);
  EXPECT_LT(rm->lod_triangles[3], rm->lod_triangles[0] / 8);

  ecs::World w;
  const ecs::Entity e = w.create();
  w.add<scene::Transform>(e, scene::Transform{glm::dvec3(0, 0, -4), glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
  w.add<render::Renderable>(e, render::Renderable{model, glm::vec4(1.0f)});
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0));
  auto draw = [&] {
    render::CameraView view;
    EXPECT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
    gl_->bind_target();
    return renderer.render(w, view).drawn_triangles;
  };
  // Each level is drawn where its deviation from level 0 projects to under the tolerance: e·f/(d − r) px,
  // f = (h/2)/tan(fov/2) the focal length in pixels and d − r the distance to the bounding sphere.
  ASSERT_EQ(rm->lod_error_m.size(), 4u);
  EXPECT_EQ(rm->lod_error_m[0], 0.0f);
  const float focal_px = 0.5f * static_cast<float>(gl_->height()) / std::tan(glm::radians(30.0f));
  const float radius = 0.5f * glm::length(rm->bounds.extent());
  const float tolerance = renderer.lod_selector().tolerance_px, band = renderer.lod_selector().hysteresis;
  std::vector<bool> seen(4, false);
  // Outwards, the errors only shrink: the coarsest level under tolerance·(1 − band) is drawn.
  for (double z = 2.0; z < 450.0; z *= 1.15) {
    w.get<scene::Transform>(e).position.z = -z;
    std::size_t expected = 0;
    for (std::size_t l = 1; l < 4; ++l) {
      if (rm->lod_error_m[l] * focal_px / static_cast<float>(z - radius) < tolerance * (1.0f - band))
        expected = l;
    }
    EXPECT_EQ(draw(), rm->lod_triangles[expected]) << "at " << z << " m";
    seen[expected] = true;
  }
  EXPECT_EQ(seen, std::vector<bool>(4, true));  // the sweep crossed every level
  // Back at 2 m, a level whose error is above tolerance·(1 + band) gives way to a finer one.
  w.get<scene::Transform>(e).position.z = -2.0;
  std::size_t back = 3;
  while (back > 0 &&
         rm->lod_error_m[back] * focal_px / static_cast<float>(2.0 - radius) > tolerance * (1.0f + band))
    --back;
  EXPECT_LT(back, 3u);
  EXPECT_EQ(draw(), rm->lod_triangles[back]);
  renderer.set_lod_enabled(false);
  EXPECT_EQ(draw(), rm->lod_triangles[0]);
}

// The LOD state is the scene's, not the culler's: Renderer::select_lods picks every renderable's level
// each frame, drawn or not, so an entity hidden for the whole approach (as a culler would) and shown
// inside the hysteresis band is drawn at the level of an identical entity drawn all along. Without
// it, the hidden one would start from a stale level and settle on a finer one there.
TEST_F(RenderTest, lod_levels_do_not_depend_on_which_frames_drew_an_entity) {
  gfx::Device device;
  render::Renderer renderer(device);
  const std::uint32_t model = sphere_with_lods(device, renderer);
  ASSERT_NE(model, 0u);
  const render::RenderModel* rm = renderer.model(model);
  ASSERT_EQ(rm->lod_error_m.size(), 4u);
  ecs::World w;
  auto add = [&] {
    const ecs::Entity e = w.create();
    w.add<scene::Transform>(e, scene::Transform{glm::dvec3(0.0), glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    w.add<render::Renderable>(e, render::Renderable{model, glm::vec4(1.0f)});
    w.add<scene::Visibility>(e);
    return e;
  };
  const ecs::Entity shown = add(), hidden = add();
  add_camera(w, glm::dvec3(0.0), glm::quat(1, 0, 0, 0));
  // The distance where the coarsest level's deviation projects to exactly the tolerance: the middle
  // of its hysteresis band, where the level drawn depends on the level before.
  const float focal_px = 0.5f * static_cast<float>(gl_->height()) / std::tan(glm::radians(30.0f));
  const float radius = 0.5f * glm::length(rm->bounds.extent());
  const double band_z = radius + rm->lod_error_m[3] * focal_px / renderer.lod_selector().tolerance_px;
  auto frame = [&](double z, bool show_hidden) {
    w.get<scene::Transform>(shown).position.z = -z;
    w.get<scene::Transform>(hidden).position.z = -z;
    w.get<scene::Visibility>(shown).visible = true;
    w.get<scene::Visibility>(hidden).visible = show_hidden;
    render::CameraView view;
    EXPECT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
    gl_->bind_target();
    return renderer.render(w, view).drawn_triangles;
  };
  for (double z = 10.0 * band_z; z > band_z; z /= 1.1) frame(z, false);  // the approach, from afar
  const std::uint64_t one = frame(band_z, false);
  EXPECT_EQ(one, rm->lod_triangles[3]) << "the drawn one keeps its coarse level inside the band";
  EXPECT_EQ(frame(band_z, true), 2 * one) << "the hidden one, shown now, is drawn at the same level";
}

// The cockpit's pruning (assets::keep_faces_towards): from the eye it was pruned for, the frame is
// bit-identical to the unpruned model's in every direction, because the faces it drops are exactly those
// GL's back-face culling rejects from that eye. A sphere seen from outside keeps the faces of the cap
// visible from the eye; a box around the eye, all of whose faces point away from it, is kept whole by the rule for a
// primitive that would lose every triangle (and is invisible either way).
TEST_F(RenderTest, faces_dropped_for_a_fixed_eye_leave_its_frame_bit_identical) {
  assets::Model model = sphere_model();
  model.nodes[0].world = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 0.9f, -4.0f)) *
                         glm::mat4_cast(glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 0.5f)))) *
                         glm::scale(glm::mat4(1.0f), glm::vec3(1.6f));
  assets::ModelMesh cage;
  cage.primitives.push_back({assets::make_box({1.0f, 1.0f, 1.0f}), -1});
  model.meshes.push_back(cage);
  assets::ModelNode around;
  around.mesh = 1;
  around.world = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.2f, 0.0f));
  model.nodes.push_back(around);
  model.roots.push_back(1);
  const glm::vec3 eye(0.0f, 1.2f, 0.0f);
  assets::Model pruned = model;
  assets::keep_faces_towards(pruned, eye);
  const std::size_t before = model.meshes[0].primitives[0].mesh.triangles();
  const std::size_t after = pruned.meshes[0].primitives[0].mesh.triangles();
  // From distance d a sphere of radius r shows the cap (1 − r/d)/2 of its surface: 0.30 here (d = 4.03 m,
  // r = 1.6 m); the UV sphere's triangles are not of equal area, hence the band.
  EXPECT_GT(after, before * 2 / 10);
  EXPECT_LT(after, before * 4 / 10);
  EXPECT_EQ(pruned.meshes[1].primitives[0].mesh.triangles(), 12u);

  auto frame = [&](const assets::Model& m, const glm::quat& look) {
    gfx::Device device;
    render::Renderer renderer(device);
    const Status st = renderer.init();
    EXPECT_TRUE(st) << st.message();
    render::UploadOptions opt;
    opt.lod = false;
    const Result<std::uint32_t> uploaded = render::upload_model(device, renderer, m, opt);
    EXPECT_TRUE(uploaded) << uploaded.message();
    const std::uint32_t id = *uploaded;
    ecs::World w;
    const ecs::Entity e = w.create();
    w.add<scene::Transform>(e,
                            scene::Transform{glm::dvec3(10, 0, 3), glm::quat(1, 0, 0, 0), glm::vec3(1.0f)});
    w.add<render::Renderable>(e, render::Renderable{id, glm::vec4(1.0f)});
    add_camera(w, glm::dvec3(10, 0, 3) + glm::dvec3(eye), look, 90.0f);
    render::CameraView view;
    EXPECT_TRUE(renderer.camera_view(w, gl_->width(), gl_->height(), view));
    gl_->bind_target();
    renderer.render(w, view);
    return gl_->read_rgba();
  };
  int with_sphere = 0;  // frames in which the sphere covers pixels, so the comparison has content
  for (float yaw : {0.0f, 0.6f, -0.7f, 1.6f, 3.1f}) {
    for (float pitch : {-0.4f, 0.0f, 0.3f}) {
      const glm::quat look =
          glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(pitch, glm::vec3(1, 0, 0));
      const std::vector<std::uint8_t> a = frame(model, look), b = frame(pruned, look);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_TRUE(a == b) << "yaw " << yaw << ", pitch " << pitch;
      bool content = false;
      for (std::size_t i = 4; i < a.size() && !content; i += 4)
        content =
            !std::equal(a.begin() + static_cast<long>(i), a.begin() + static_cast<long>(i) + 4, a.begin());
      with_sphere += content;
    }
  }
  EXPECT_GE(with_sphere, 3);
}
