// Occlusion and timer queries against a depth buffer filled by the renderer.
#include "clearway/gfx/query_pool.hpp"

#include <gtest/gtest.h>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/gfx/device.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/math/aabb.hpp"
#include <glm/gtc/matrix_transform.hpp>
#include "clearway/render/components.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"

namespace cw::embedded {
extern const char* const scene_vert;
}

using namespace cw;

namespace {

const char* kDepthOnlyFrag = "#version 450 core\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n";

class QueryTest : public test::GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    if (HasFatalFailure()) return;
    device_ = std::make_unique<gfx::Device>();
    renderer_ = std::make_unique<render::Renderer>(*device_);
    const Status st = renderer_->init();
    ASSERT_TRUE(st) << st.message();
    proxy_program_ = device_->create_program("proxy", embedded::scene_vert, kDepthOnlyFrag);
    ASSERT_TRUE(proxy_program_.valid()) << device_->last_error();
    box_ = device_->create_mesh(assets::make_box({0.5f, 0.5f, 0.5f}).vertices,
                                assets::make_box({0.5f, 0.5f, 0.5f}).indices);
    instance_buffer_ = device_->create_buffer(sizeof(gfx::Instance), nullptr, true);
    // A 20 × 10 m wall 10 m ahead fills the depth buffer.
    const ecs::Entity wall = world_.create();
    world_.add<scene::Transform>(
        wall, scene::Transform{glm::dvec3(0, 0, -10), glm::quat(1, 0, 0, 0), glm::vec3(1)});
    world_.add<render::Renderable>(
        wall,
        render::Renderable{renderer_->add_mesh(device_->create_mesh(assets::make_wall_quad(20, 10).vertices,
                                                                    assets::make_wall_quad(20, 10).indices),
                                               0),
                           glm::vec4(1)});
    const ecs::Entity cam = world_.create();
    world_.add<scene::Transform>(cam, scene::Transform{});
    world_.add<render::Camera>(cam);
    world_.add<render::ActiveCamera>(cam);
    ASSERT_TRUE(renderer_->camera_view(world_, gl_->width(), gl_->height(), view_));
    gl_->bind_target();
    renderer_->render(world_, view_);
  }
  void TearDown() override {
    pool_.reset();
    renderer_.reset();
    device_.reset();
    GlTest::TearDown();
  }

  // Rasterises a unit box at camera-relative `pos` with colour and depth writes off, inside a query.
  gfx::QueryId query_box(glm::vec3 pos, gfx::QueryKind kind = gfx::QueryKind::samples_passed) {
    gfx::Instance inst{};
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), pos);
    std::copy(&m[0][0], &m[0][0] + 16, inst.model);
    inst.colour[0] = inst.colour[1] = inst.colour[2] = inst.colour[3] = 1.0f;
    device_->update_buffer(instance_buffer_, 0, sizeof inst, &inst);
    device_->set_state(false, false, true, true);
    device_->use_program(proxy_program_);
    device_->set_uniform(proxy_program_, device_->uniform(proxy_program_, "u_view_proj"), view_.view_proj);
    const gfx::QueryId q = pool_->acquire(kind);
    EXPECT_TRUE(pool_->begin(q));
    EXPECT_TRUE(device_->draw_instanced(box_, instance_buffer_, 0, 1));
    EXPECT_TRUE(pool_->end(q));
    return q;
  }
  std::uint64_t result(gfx::QueryId q) {
    std::uint64_t r = 0;
    EXPECT_TRUE(pool_->wait(q, r));
    return r;
  }

  std::unique_ptr<gfx::Device> device_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<gfx::QueryPool> pool_ = std::make_unique<gfx::QueryPool>();
  gfx::ProgramId proxy_program_;
  gfx::MeshId box_;
  gfx::BufferId instance_buffer_;
  ecs::World world_;
  render::CameraView view_;
};

}  // namespace

TEST_F(QueryTest, box_behind_the_occluder_passes_no_samples) {
  EXPECT_EQ(result(query_box({0, 0, -15})), 0u);
}

TEST_F(QueryTest, box_in_front_of_the_occluder_passes_samples) {
  EXPECT_GT(result(query_box({0, 0, -5})), 0u);
}

TEST_F(QueryTest, any_samples_passed_answers_zero_or_one) {
  EXPECT_EQ(result(query_box({0, 0, -5}, gfx::QueryKind::any_samples_passed)), 1u);
  EXPECT_EQ(result(query_box({0, 0, -15}, gfx::QueryKind::any_samples_passed)), 0u);
}

TEST_F(QueryTest, camera_inside_a_box_is_flagged_and_its_query_is_not_trusted) {
  // The camera sits at the origin inside the unit box: the near plane clips its front faces, so the
  // query sees only back faces, which are culled, and passes nothing although the box surrounds the eye.
  EXPECT_EQ(result(query_box({0, 0, 0})), 0u);
  math::Aabb inside{glm::vec3(-0.5f), glm::vec3(0.5f)};
  EXPECT_TRUE(math::camera_inside(inside, glm::vec3(0.0f), view_.near_m));
  // A box just beyond the near plane is flagged too (grown by the near distance), one far away is not.
  math::Aabb close{glm::vec3(-0.5f, -0.5f, -0.55f), glm::vec3(0.5f, 0.5f, -0.05f)};
  EXPECT_TRUE(math::camera_inside(close, glm::vec3(0.0f), view_.near_m));
  math::Aabb far{glm::vec3(-0.5f, -0.5f, -5.5f), glm::vec3(0.5f, 0.5f, -4.5f)};
  EXPECT_FALSE(math::camera_inside(far, glm::vec3(0.0f), view_.near_m));
}

TEST_F(QueryTest, queries_are_reused_without_creating_gl_objects) {
  for (int i = 0; i < 5; ++i) pool_->release(query_box({0, 0, -5}));
  const std::uint32_t created = pool_->gl_objects_created();
  for (int frame = 0; frame < 50; ++frame) {
    const gfx::QueryId q = query_box({0, 0, -5});
    EXPECT_GT(result(q), 0u);
    EXPECT_TRUE(pool_->release(q));
  }
  EXPECT_EQ(pool_->gl_objects_created(), created);
  EXPECT_EQ(pool_->in_use(), 0u);
}

TEST_F(QueryTest, poll_does_not_block_and_eventually_returns_the_result) {
  const gfx::QueryId q = query_box({0, 0, -5});
  std::uint64_t r = 0;
  int polls = 0;
  while (!pool_->poll(q, r) && polls < 1'000'000) ++polls;  // each poll returns at once
  EXPECT_LT(polls, 1'000'000);
  EXPECT_GT(r, 0u);
}

TEST_F(QueryTest, stale_query_handle_is_refused) {
  const gfx::QueryId q = query_box({0, 0, -5});
  ASSERT_TRUE(pool_->release(q));
  std::uint64_t r = 0;
  EXPECT_FALSE(pool_->poll(q, r));
  EXPECT_FALSE(pool_->wait(q, r));
  EXPECT_FALSE(pool_->begin(q));
  EXPECT_FALSE(pool_->release(q));
}

TEST_F(QueryTest, timer_query_measures_gpu_time) {
  const gfx::QueryId t = pool_->acquire(gfx::QueryKind::time_elapsed);
  ASSERT_TRUE(pool_->begin(t));
  gl_->bind_target();
  renderer_->render(world_, view_);
  ASSERT_TRUE(pool_->end(t));
  EXPECT_GT(result(t), 0u);  // ns
}
