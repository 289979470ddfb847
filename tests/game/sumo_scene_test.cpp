// The highway scene with SUMO's traffic (TrafficSource::sumo, the scene's assets/sumo/highway.sumocfg on
// a local server): SUMO's cars are entities dressed as the embedded traffic's, so the spatial
// hierarchy, the culler and the renderer take them alike, and the autopilot follows them.
#include <gtest/gtest.h>

#include <cmath>

#include "gfx/gl_test.hpp"
#include "clearway/game/ego.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/game/scene_desc.hpp"
#include "clearway/render/components.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/sumo/sumo_traffic.hpp"
#include "clearway/traffic/components.hpp"
#include "clearway/visibility/metrics.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

class SumoScene : public test::GlTest {
 protected:
  SumoScene() : GlTest(320, 180) {}
};

TEST_F(SumoScene, SumoCarsAreEntitiesTheCullerAndRendererTakeAlike) {
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", desc)));
  ASSERT_FALSE(desc.sumo.empty());
  game::RoadSceneOptions o;
  o.traffic_source = game::TrafficSource::sumo;
  // Faster than any SUMO driver on the highway (at most 120 km/h × 1.2), so the autopilot must follow.
  o.ego_speed_kmh = 180.0;
  auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
  ASSERT_NE(scene, nullptr);
  EXPECT_EQ(scene->traffic_source(), game::TrafficSource::sumo);
  EXPECT_EQ(scene->traffic_sim(), nullptr);
  EXPECT_NE(scene->describe_schedule().find("traffic"), std::string::npos);

  ecs::World& w = scene->world();
  const ecs::Entity ego = [&] {
    ecs::Entity e;
    w.view<game::EgoDrive>().each([&](ecs::Entity x, const game::EgoDrive&) { e = x; });
    return e;
  }();
  ASSERT_FALSE(ego.is_null());
  std::uint32_t drawn = 0, frames = 0, closest_frames = 0;
  double min_clearance = 1e9;
  for (int k = 0; k < 60 * 30; ++k) {
    scene->frame(1'000'000'000 / 60 + 1);
    ASSERT_EQ(scene->traffic_failure(), "");
    drawn += scene->metrics().rendered_cars;
    ++frames;
    // The autopilot catches up with SUMO's cars and follows them: no car in the ego's lane (its centre
    // within 1 m of the ego's line of travel) overlaps it along the lane. Without the SUMO leader the
    // ego drives through them (clearance −7 m): the positive control.
    const scene::Transform& et = w.get<scene::Transform>(ego);
    const glm::dvec3 f(et.rotation * glm::vec3(0, 0, 1));
    const glm::dvec3 fwd = glm::normalize(glm::dvec3(f.x, 0, f.z)), side(-fwd.z, 0, fwd.x);
    w.view<sumo::SumoCar, scene::Transform>().each([&](const sumo::SumoCar& c, const scene::Transform& t) {
      const glm::dvec3 d = t.position - et.position;
      if (std::abs(glm::dot(d, side)) > 1.0) return;
      const double half = c.type == traffic::VehicleType::truck ? 4.75 : c.type == traffic::VehicleType::van ? 2.65 : 2.3;
      const double clearance = std::abs(glm::dot(d, fwd)) - half - 2.3;
      if (clearance < 40.0) ++closest_frames;  // following, at IDM's gap s0 + vT (about 30 m)
      min_clearance = std::min(min_clearance, clearance);
    });
  }
  const std::uint32_t cars = scene->cars();
  EXPECT_GT(cars, 50u);  // the highway at about 23 vehicles/km/lane within 2 km of the ego
  EXPECT_EQ(w.count<traffic::TrafficCar>(), 0u);
  // Dressed as embedded cars: a model, a visibility state, bounds for the dynamic tree.
  std::uint32_t dressed = 0;
  w.view<sumo::SumoCar>().each([&](ecs::Entity e, const sumo::SumoCar&) {
    dressed += w.has<render::Renderable>(e) && w.has<scene::Visibility>(e) && w.has<spatial::LocalBounds>(e) &&
               w.has<spatial::WorldBounds>(e) && w.has<spatial::Dynamic>(e);
  });
  EXPECT_EQ(dressed, cars);
  // Drawn and culled like any car: some every frame, never all (the road behind is out of view).
  EXPECT_GT(drawn, frames * 3);
  EXPECT_LT(drawn, frames * cars);
  EXPECT_GT(min_clearance, -0.3) << "a SUMO car overlapped the ego along its lane";
  EXPECT_GT(closest_frames, 0u) << "the ego never came near a SUMO car in its lane: nothing was checked";
  EXPECT_GT(scene->distance_m(), 300.0);  // it drove
}

}  // namespace

namespace {

// The same seed gives the same drive with SUMO's traffic: answers are applied at fixed step boundaries,
// never when the worker happens to finish, so two drives hash alike frame for frame; another seed
// (SUMO's --seed draws its drivers' speed factors) gives another (the positive control).
TEST_F(SumoScene, TheSameSeedGivesTheSameDrive) {
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", desc)));
  auto drive = [&](long long seed) {
    game::RoadSceneOptions o;
    o.traffic_source = game::TrafficSource::sumo;
    o.traffic_seed = seed;
    auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
    std::vector<std::uint64_t> hashes;
    if (!scene) return hashes;
    for (int k = 0; k < 300; ++k) {
      scene->frame(1'000'000'000 / 60 + 1);
      hashes.push_back(scene->state_hash());
    }
    EXPECT_EQ(scene->traffic_failure(), "");
    EXPECT_GT(scene->cars(), 20u);
    return hashes;
  };
  const std::vector<std::uint64_t> a = drive(3), b = drive(3), c = drive(4);
  ASSERT_EQ(a.size(), 300u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.back(), c.back());
}

}  // namespace
