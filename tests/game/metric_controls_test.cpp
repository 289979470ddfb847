// Positive controls of the error metrics on real scene frames (DESIGN.md §5). Each injects a known
// error into a frame of the shipped highway scene and checks that every metric sees it, with the size
// it must have; a metric that always reported "no error" would fail each of them:
//   - one visible car dropped (vfc, and the oracle): id_error covers exactly the car's pixels in the
//     reference, one popping event weighs exactly those pixels, pixel_error > 0, SSIM < 1;
//   - the fog moved 20 % nearer: every colour metric sees it, the ids do not change;
//   - the reference never follows the culler: the reference of an adaptive drive is, bit for bit, the
//     frame that `none` draws at the same pose and state.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/image_error.hpp"
#include "clearway/visibility/metrics.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

constexpr int kW = 320, kH = 180;
constexpr std::int64_t kFrameNs = 1'000'000'000 / 60;

class MetricControls : public test::GlTest {
 protected:
  MetricControls() : GlTest(kW, kH) {}

  std::unique_ptr<game::RoadScene> make(visibility::Algorithm a) {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene("highway", desc)));
    game::RoadSceneOptions options;
    options.algorithm = a;
    options.ego_speed_kmh = 90.0;
    options.autopilot_ghost = true;
    auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, options));
    return scene;
  }

  visibility::FrameMetrics measure(game::RoadScene& scene) {
    visibility::FrameMetrics m = scene.metrics();
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(scene.measure_truth(m)));
    return m;
  }

  // Pixels of entity `e` in the latest reference's id image.
  static std::size_t reference_pixels(const game::RoadScene& scene, ecs::Entity e) {
    std::size_t n = 0;
    for (std::uint32_t id : scene.ground_truth()->reference_ids()) n += id == e.index() + 1;
    return n;
  }

  // The moving, culled entity (a traffic car) with the most pixels in the latest reference.
  static ecs::Entity biggest_car(game::RoadScene& scene, std::size_t& pixels) {
    ecs::Entity best;
    pixels = 0;
    scene.world().view<spatial::Dynamic, scene::Visibility>().each(
        [&](ecs::Entity e, const spatial::Dynamic&, const scene::Visibility&) {
          const std::size_t n = reference_pixels(scene, e);
          if (n > pixels) {
            pixels = n;
            best = e;
          }
        });
    return best;
  }

  void drop_one_car_is_caught(visibility::Algorithm a) {
    auto scene = make(a);
    ASSERT_NE(scene, nullptr);
    for (int k = 0; k < 40; ++k) scene->frame(kFrameNs);
    const visibility::FrameMetrics clean = measure(*scene);
    // The negative control: an exact algorithm's frame has no error at all.
    EXPECT_EQ(clean.id_error, 0.0);
    EXPECT_EQ(clean.pixel_error, 0.0);
    EXPECT_EQ(clean.ssim, 1.0);
    EXPECT_EQ(clean.colour_mae, 0.0);
    EXPECT_EQ(clean.popping_events, 0u);
    std::size_t before = 0;
    const ecs::Entity car = biggest_car(*scene, before);
    ASSERT_GE(before, 40u) << "the highway drive must show a car of some size";

    const std::vector<ecs::Entity> dropped{car};
    scene->culler().inject_dropped(dropped);
    scene->frame(kFrameNs);
    const visibility::FrameMetrics m = measure(*scene);
    const std::size_t car_px = reference_pixels(*scene, car);
    ASSERT_GT(car_px, 0u) << "the dropped car is still in view";
    const double pixels = static_cast<double>(kW) * kH;
    // Where the car was, the frame shows what lies behind it: those ids, and only those, differ.
    EXPECT_EQ(static_cast<std::size_t>(m.id_error * pixels + 0.5), car_px);
    EXPECT_EQ(m.popping_events, 1u);
    EXPECT_EQ(m.popping_pixels, car_px);
    EXPECT_GT(m.pixel_error, 0.0);
    EXPECT_LE(m.pixel_error * pixels, static_cast<double>(car_px) + 0.5) << "colour differs only there";
    EXPECT_LT(m.ssim, 1.0);
    EXPECT_GT(m.colour_mae, 0.0);

    scene->culler().inject_dropped({});
    scene->frame(kFrameNs);
    const visibility::FrameMetrics after = measure(*scene);
    EXPECT_EQ(after.popping_events, 0u) << "the car is back";
    EXPECT_EQ(after.pixel_error, 0.0);
  }
};

}  // namespace

TEST_F(MetricControls, a_dropped_car_is_seen_by_every_metric) {
  drop_one_car_is_caught(visibility::Algorithm::vfc);
}

TEST_F(MetricControls, the_oracle_with_one_object_dropped_is_caught) {
  drop_one_car_is_caught(visibility::Algorithm::oracle);
}

TEST_F(MetricControls, fog_moved_nearer_is_seen_by_the_colour_metrics) {
  auto scene = make(visibility::Algorithm::vfc);
  ASSERT_NE(scene, nullptr);
  for (int k = 0; k < 20; ++k) scene->frame(kFrameNs);
  render::Lighting& light = scene->renderer().lighting();
  const double fog = light.fog_distance_m;
  ASSERT_GT(fog, 0.0);
  light.fog_distance_m = 0.8 * fog;  // what a culler that "matches the fog" would do
  scene->frame(kFrameNs);
  const visibility::FrameMetrics m = measure(*scene);
  EXPECT_GT(m.pixel_error, 0.0);
  EXPECT_LT(m.ssim, 1.0);
  EXPECT_GT(m.colour_mae, 0.0);
  EXPECT_EQ(m.id_error, 0.0) << "fog changes colours, not which object a pixel shows";
  EXPECT_EQ(m.popping_events, 0u);
  std::printf("fog at 0.8 x %.0f m: pixel_error %.3f %%, SSIM %.5f, colour MAE %.3f levels\n", fog,
              100.0 * m.pixel_error, m.ssim, m.colour_mae);
  light.fog_distance_m = fog;
  scene->frame(kFrameNs);
  const visibility::FrameMetrics back = measure(*scene);
  EXPECT_EQ(back.pixel_error, 0.0);
  EXPECT_EQ(back.ssim, 1.0);
}

TEST_F(MetricControls, the_reference_is_what_none_draws_whatever_the_culler_did) {
  // An adaptive drive (which culls beyond its look-ahead and below its thresholds, so its own frames
  // differ) and a `none` drive of the same seed and speed reach the same pose and state; the adaptive
  // scene's reference must then be the `none` frame, bit for bit: same fog, same LOD levels.
  constexpr int kFrames = 90;
  std::vector<std::uint8_t> reference;
  std::uint32_t adaptive_rendered = 0, candidates = 0;
  {
    auto scene = make(visibility::Algorithm::adaptive);
    ASSERT_NE(scene, nullptr);
    for (int k = 0; k < kFrames; ++k) scene->frame(kFrameNs);
    const visibility::FrameMetrics m = measure(*scene);
    adaptive_rendered = m.rendered_objects;
    candidates = m.candidates;
    reference = scene->ground_truth()->reference_rgba();
  }
  auto none = make(visibility::Algorithm::none);
  ASSERT_NE(none, nullptr);
  for (int k = 0; k < kFrames; ++k) none->frame(kFrameNs);
  gl_->bind_target();
  const std::vector<std::uint8_t> frame = gl_->read_rgba();
  ASSERT_EQ(frame.size(), reference.size());
  EXPECT_EQ(visibility::count_pixel_differences(frame, reference, 0), 0u);
  EXPECT_LT(adaptive_rendered, candidates) << "adaptive culled something";
}
