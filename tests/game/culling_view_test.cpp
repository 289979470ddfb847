// The top-down culling view (camera mode `culling`): it does not change what the culler does (the same
// drive culls the same objects from the driver's eye in both modes; hierarchical stop-and-wait, whose
// traversal waits for every query, so that the comparison does not hang on when llvmpipe's results come
// back, as CHC's does), and its picture holds the driver's
// frustum, the traversal front by state and an outline for every culled car, in the colours it documents.
#include <gtest/gtest.h>

#include <vector>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/visibility/culler.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

class CullingView : public test::GlTest {
 protected:
  CullingView() : GlTest(320, 180) {}
  std::unique_ptr<game::RoadScene> make(visibility::Algorithm algorithm) {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene("hills", desc)));
    game::RoadSceneOptions o;
    o.algorithm = algorithm;
    auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
    return s;
  }
};

}  // namespace

TEST_F(CullingView, the_view_from_above_does_not_change_what_the_driver_view_culls) {
  auto driver = make(visibility::Algorithm::stop_and_wait);
  auto top = make(visibility::Algorithm::stop_and_wait);
  ASSERT_TRUE(driver && top);
  top->set_camera(game::CameraMode::culling);
  for (int k = 0; k < 40; ++k) {
    driver->frame(1'000'000'000 / 60);
    top->frame(1'000'000'000 / 60);
    ASSERT_EQ(driver->state_hash(), top->state_hash()) << "frame " << k;
    ASSERT_EQ(driver->cull_stats().rendered_objects, top->cull_stats().rendered_objects) << "frame " << k;
    ASSERT_EQ(driver->cull_stats().queries, top->cull_stats().queries) << "frame " << k;
  }
  EXPECT_EQ(top->overlay_counts().frustum, 34u)
      << "two side edges and a 32-segment arc at the look-ahead distance";
  EXPECT_EQ(driver->overlay_counts().frustum, 0u) << "the driver's view draws no overlay";
}

TEST_F(CullingView, draws_the_frustum_the_traversal_front_and_every_culled_car) {
  auto top = make(visibility::Algorithm::chc);
  ASSERT_TRUE(top);
  top->set_camera(game::CameraMode::culling);
  for (int k = 0; k < 60; ++k) top->frame(1'000'000'000 / 60);
  gl_->bind_target();
  const std::vector<std::uint8_t> image = gl_->read_rgba();

  const game::OverlayCounts c = top->overlay_counts();
  EXPECT_EQ(c.frustum, 34u);
  EXPECT_GT(c.visible, 0u);
  EXPECT_GT(c.occluded, 0u) << "hills and bends hide parts of the road from the driver";
  // Every AI car the culler hid is outlined, and only those.
  std::uint32_t hidden = 0;
  top->world().view<traffic::TrafficCar, scene::Visibility>().each(
      [&](const traffic::TrafficCar&, const scene::Visibility& v) { hidden += v.visible ? 0 : 1; });
  EXPECT_EQ(c.culled_cars, hidden);
  EXPECT_GT(hidden, 0u);

  // The picture: yellow frustum pixels, green visible and red occluded boxes (the documented colours).
  int yellow = 0, green = 0, red = 0;
  for (std::size_t i = 0; i + 3 < image.size(); i += 4) {
    const int r = image[i], g = image[i + 1], b = image[i + 2];
    yellow += r > 220 && g > 200 && b < 80 ? 1 : 0;
    green += r < 90 && g > 200 && b < 110 ? 1 : 0;
    red += r > 210 && g < 70 && b < 60 ? 1 : 0;
  }
  EXPECT_GT(yellow, 100);
  EXPECT_GT(green, 50);
  EXPECT_GT(red, 50);
}

TEST_F(CullingView, wireframe_boxes_draw_the_front_over_the_driver_view) {
  auto s = make(visibility::Algorithm::chc);
  ASSERT_TRUE(s);
  s->set_wireframe_boxes(true);
  for (int k = 0; k < 10; ++k) s->frame(1'000'000'000 / 60);
  const game::OverlayCounts c = s->overlay_counts();
  EXPECT_GT(c.visible, 0u);
  EXPECT_EQ(c.frustum, 0u);
  EXPECT_EQ(c.culled_cars, 0u) << "outlines belong to the top-down view";
}
