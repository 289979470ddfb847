// Exactness of the conservative algorithms on the thesis's scenes: with threshold 0 and no distance
// culling, every frame of vfc, stop-and-wait, chc and chc++ equals the `none` frame (DESIGN.md §4), 0
// pixels differing in object ids and in colour (SSIM exactly 1), on every one of 300 frames of drives
// of `highway` and `hills` with their default traffic, while each algorithm culls on most frames. The driver's eye is inside the player's car box on every frame; the hills drive has
// sharp turns and crests; cars enter and leave the view. The ground truth is visibility::GroundTruth
// (DESIGN.md §5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/render/components.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

struct Case {
  const char* scene;
  visibility::Algorithm algorithm;
};

// Stable test names in ctest (the default printer shows the pointer bytes of `scene`).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scene << "/" << visibility::to_string(c.algorithm);
}

class Exactness : public test::GlTest, public ::testing::WithParamInterface<Case> {
 protected:
  Exactness() : GlTest(192, 108) {}
};

}  // namespace

TEST_P(Exactness, every_frame_equals_the_none_frame) {
  const Case c = GetParam();
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene(c.scene, desc)));
  const bool hills = std::string(c.scene) == "hills";
  // On hills, start before the hump at s = 1800–2100 m so that the 500 m drive climbs it and goes over
  // its crest (the road's elevation profile in assets/roads/hills.xodr).
  if (hills) desc.spawn_s_m = 1850.0;
  game::RoadSceneOptions options;
  options.algorithm = c.algorithm;
  options.ego_speed_kmh = 120.0;
  options.autopilot_ghost = true;  // a drive of known length, through other cars' boxes too
  auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, options));
  ASSERT_NE(scene, nullptr);
  scene->cull_params().threshold_px = 0.0f;
  double min_pitch = 1e9, max_pitch = -1e9, min_heading = 1e9, max_heading = -1e9, last_heading = 0.0;
  double unwrapped = 0.0;
  std::uint32_t min_cars = ~0u, max_cars = 0;
  std::uint32_t inside = 0;
  int culled_frames = 0;  // frames on which the algorithm drew fewer objects than it was given
  constexpr int kFrames = 300;
  for (int k = 0; k < kFrames; ++k) {
    // 1/20 s per frame at 120 km/h: 500 m of road in 300 frames, still a coherent drive.
    scene->frame(50'000'000);
    visibility::FrameMetrics m = scene->metrics();
    // Ids and colour on every frame.
    ASSERT_TRUE(cw::test::succeeded(scene->measure_truth(m)));
    ASSERT_EQ(m.id_error, 0.0) << c.scene << " " << visibility::to_string(c.algorithm) << " frame " << k;
    ASSERT_EQ(m.pixel_error, 0.0) << c.scene << " " << visibility::to_string(c.algorithm) << " frame " << k;
    ASSERT_EQ(m.colour_mae, 0.0) << "bit-identical colour, frame " << k;
    ASSERT_EQ(m.ssim, 1.0) << "frame " << k;
    EXPECT_LE(m.visible_objects, m.rendered_objects);
    culled_frames += m.rendered_objects < m.candidates ? 1 : 0;
    min_cars = std::min(min_cars, m.visible_cars);
    max_cars = std::max(max_cars, m.visible_cars);
    // The camera's pose: pitch (crests) and heading (turns), and whether the eye is in a car's box.
    ecs::World& w = scene->world();
    w.view<scene::Transform, render::ActiveCamera>().each(
        [&](const scene::Transform& t, render::ActiveCamera&) {
          const glm::vec3 f = t.rotation * glm::vec3(0, 0, -1);
          const double pitch = std::asin(std::clamp(static_cast<double>(f.y), -1.0, 1.0));
          const double heading = std::atan2(static_cast<double>(f.x), static_cast<double>(-f.z));
          if (k > 0) {
            double d = heading - last_heading;
            while (d > std::numbers::pi) d -= 2 * std::numbers::pi;
            while (d < -std::numbers::pi) d += 2 * std::numbers::pi;
            unwrapped += d;
          }
          last_heading = heading;
          min_pitch = std::min(min_pitch, pitch);
          max_pitch = std::max(max_pitch, pitch);
          min_heading = std::min(min_heading, unwrapped);
          max_heading = std::max(max_heading, unwrapped);
          w.view<scene::Transform, render::Renderable>().each(
              [&](const scene::Transform& ct, const render::Renderable&) {
                const glm::dvec3 d = t.position - ct.position;
                if (glm::length(d) < 1.5) ++inside;  // the player's car: the eye is 1.2 m above its origin
              });
        });
  }
  EXPECT_GE(inside, static_cast<std::uint32_t>(kFrames)) << "the eye must sit in the player's car box";
  // An "exact" culler that culled nothing would pass the image checks trivially.
  EXPECT_GE(culled_frames, kFrames * 9 / 10) << "the algorithm must cull on most frames";
  EXPECT_LT(min_cars, max_cars) << "cars must enter and leave the view";
  if (hills) {
    EXPECT_GT(max_heading - min_heading, 0.35) << "the hills drive must turn (> 20°)";
    EXPECT_GT(max_pitch, 0.02) << "the hills drive must climb";
    EXPECT_LT(min_pitch, -0.01) << "and drop over the crest";
  }
  std::printf("%s %s: heading range %.2f rad, pitch %.3f..%.3f rad, visible cars %u..%u\n", c.scene,
              visibility::to_string(c.algorithm), max_heading - min_heading, min_pitch, max_pitch, min_cars,
              max_cars);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Exactness,
                         ::testing::Values(Case{"highway", visibility::Algorithm::vfc},
                                           Case{"highway", visibility::Algorithm::stop_and_wait},
                                           Case{"highway", visibility::Algorithm::chc},
                                           Case{"highway", visibility::Algorithm::chcpp},
                                           Case{"hills", visibility::Algorithm::vfc},
                                           Case{"hills", visibility::Algorithm::stop_and_wait},
                                           Case{"hills", visibility::Algorithm::chc},
                                           Case{"hills", visibility::Algorithm::chcpp}),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           std::string name =
                               std::string(p.param.scene) + "_" + visibility::to_string(p.param.algorithm);
                           for (char& ch : name) {
                             if (ch == '-' || ch == '+') ch = '_';
                           }
                           return name;
                         });
