// The player's car in a scene, with the real systems (physics, traffic, visibility, render): scripted
// controls drive it, steer it and brake it; the reset key puts it back in its lane, a collision hands the
// struck car to physics; the cameras follow it. Headless, deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>
#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/render/components.hpp"
#include "clearway/content/vehicle_shapes.hpp"
#include "clearway/assets/gltf.hpp"
#include "clearway/platform/json_text.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/scene/components.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

constexpr std::int64_t kFrame = 1'000'000'000 / 60;
constexpr std::int64_t kLongFrame = 50'000'000;  // 6 physics steps: long drives at a lower render rate

class Player : public test::GlTest {
 protected:
  Player() : GlTest(160, 90) {}

  std::unique_ptr<game::RoadScene> make(const char* scene_name, double speed_kmh = 0.0, double density = 0.0,
                                        const char* vehicle = "sedan") {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene(scene_name, desc)));
    desc.cars_per_km_per_lane = density;  // 0: an empty road, the car's motion is its own
    game::RoadSceneOptions o;
    o.player_vehicle = vehicle;
    o.ego_speed_kmh = speed_kmh;
    auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
    return s;
  }
  static glm::dvec3 camera_position(game::RoadScene& s) {
    glm::dvec3 p(0.0);
    s.world().view<scene::Transform, render::ActiveCamera>().each(
        [&](const scene::Transform& t, render::ActiveCamera&) { p = t.position; });
    return p;
  }
  static double heading(game::RoadScene& s) {
    double h = 0;
    s.world().view<scene::Transform, render::ActiveCamera>().each(
        [&](const scene::Transform& t, render::ActiveCamera&) {
          const glm::vec3 f = t.rotation * glm::vec3(0, 0, -1);
          h = std::atan2(static_cast<double>(f.x), static_cast<double>(-f.z));
        });
    return h;
  }
};

}  // namespace

TEST_F(Player, throttle_drives_the_car_forward_and_brake_stops_it) {
  auto s = make("highway");
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->player_mode());
  const glm::dvec3 start = camera_position(*s);
  game::PlayerControls c;
  c.throttle = 1.0;
  for (int k = 0; k < 100; ++k) {  // 5 s of full throttle
    s->set_player_controls(c);
    s->frame(kLongFrame);
  }
  const double v = s->ego_speed_kmh();
  EXPECT_GT(v, 40.0) << "5 s of full throttle";
  EXPECT_GT(glm::length(camera_position(*s) - start), 30.0);
  EXPECT_GE(s->player_gear(), 1);
  c = {};
  c.brake = 1.0;
  for (int k = 0; k < 120; ++k) {
    s->set_player_controls(c);
    s->frame(kLongFrame);
  }
  EXPECT_LT(s->ego_speed_kmh(), 1.0) << "6 s of full brake from " << v << " km/h";
  EXPECT_EQ(s->resets(), 0u) << "an empty straight road: nothing to collide with";
}

TEST_F(Player, steering_turns_the_car_and_reset_puts_it_back_in_lane) {
  auto s = make("highway", 60.0);
  ASSERT_NE(s, nullptr);
  for (int k = 0; k < 10; ++k) s->frame(kFrame);
  const double h0 = heading(*s);
  game::PlayerControls c;
  c.throttle = 0.3;
  c.steer = 0.5;  // to the right
  for (int k = 0; k < 60; ++k) {
    s->set_player_controls(c);
    s->frame(kFrame);
  }
  double dh = heading(*s) - h0;
  while (dh > std::numbers::pi) dh -= 2 * std::numbers::pi;
  while (dh < -std::numbers::pi) dh += 2 * std::numbers::pi;
  // Heading grows towards +x, the driver's right when facing −z (x right, y up).
  EXPECT_GT(dh, 0.05) << "steering right turns the car to the right";
  c = {};
  c.reset = true;
  s->set_player_controls(c);
  s->frame(kFrame);
  EXPECT_EQ(s->resets(), 1u);
  c.reset = false;
  c.throttle = 0.3;
  for (int k = 0; k < 30; ++k) {
    s->set_player_controls(c);
    s->frame(kFrame);
  }
  double back = heading(*s) - h0;
  while (back > std::numbers::pi) back -= 2 * std::numbers::pi;
  while (back < -std::numbers::pi) back += 2 * std::numbers::pi;
  EXPECT_LT(std::abs(back), 0.02) << "after the reset the car faces along its lane";
}

TEST_F(Player, cameras_follow_the_car) {
  auto s = make("hills", 50.0);
  ASSERT_NE(s, nullptr);
  for (int m = 0; m < game::kCameraModes; ++m) {
    const auto mode = static_cast<game::CameraMode>(m);
    if (mode == game::CameraMode::free) s->set_free_camera({0.0, 100.0, 0.0}, 0.3, -0.4);
    s->set_camera(mode);
    s->frame(kFrame);
    EXPECT_EQ(s->camera(), mode);
    const glm::dvec3 p = camera_position(*s);
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << game::to_string(mode);
    if (mode == game::CameraMode::free) {
      EXPECT_DOUBLE_EQ(p.y, 100.0);
    }
  }
}

TEST_F(Player, unknown_vehicle_is_refused_with_the_file_named) {
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", desc)));
  game::RoadSceneOptions o;
  o.player_vehicle = "hovercraft";
  const Status st = cw::test::refused(game::RoadScene::create(*gl_, desc, o));
  EXPECT_NE(st.message().find("hovercraft.json"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_file);  // no such vehicle file
}

// A vehicle of the user's own, outside assets/, named like a shipped one: it draws the model it names (a
// van's shape written beside it), not the generated sedan; a model that is not there is an error naming it.
TEST_F(Player, a_vehicle_file_of_your_own_named_sedan_uses_its_own_model) {
  const std::filesystem::path dir = std::filesystem::path(CW_TEST_OUT_DIR) / "own_vehicle";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string error;
  const assets::Model van = content::make_vehicle(content::van());
  ASSERT_TRUE(cw::test::succeeded(assets::write_glb((dir / "mine.glb").string(), van)));
  nlohmann::json def;
  ASSERT_TRUE(cw::test::succeeded(
      platform::read_json_file(std::string(CW_ASSETS_DIR) + "/vehicles/sedan.json", def)));
  def["model"] = "mine.glb";  // beside the definition
  std::ofstream((dir / "sedan.json").string()) << def.dump(2);
  def["model"] = "absent.glb";
  std::ofstream((dir / "absent.json").string()) << def.dump(2);

  auto own = make("highway", 0.0, 0.0, (dir / "sedan.json").string().c_str());
  ASSERT_NE(own, nullptr);
  auto shipped = make("highway");
  ASSERT_NE(shipped, nullptr);
  own->frame(kFrame);
  shipped->frame(kFrame);
  auto box = [](game::RoadScene& s) {
    return s.world().get<spatial::WorldBounds>(s.player_car()).box;
  };
  const spatial::Aabb a = box(*own), b = box(*shipped);
  EXPECT_GT(a.max.y - a.min.y, b.max.y - b.min.y + 0.3f) << "the van is 0.9 m taller than the sedan";

  game::SceneDesc desc;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", desc)));
  game::RoadSceneOptions o;
  o.player_vehicle = (dir / "absent.json").string();
  const Status st = cw::test::refused(game::RoadScene::create(*gl_, desc, o));
  EXPECT_NE(st.message().find("absent.glb"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_file);  // the model the definition names is not there
}

TEST_F(Player, hitting_an_ai_car_hands_it_to_physics_and_back) {
  // Dense highway traffic at about 60–100 km/h; the player floors it at 160 km/h in its lane, so it
  // runs into the car ahead within seconds.
  auto s = make("highway", 160.0, 40.0);
  ASSERT_NE(s, nullptr);
  game::PlayerControls c;
  c.throttle = 1.0;
  int k = 0;
  for (; k < 600 && s->handovers() == 0; ++k) {
    s->set_player_controls(c);
    s->frame(kFrame);
  }
  ASSERT_GT(s->handovers(), 0u) << "no contact in 10 s of driving into dense traffic";
  EXPECT_EQ(s->resets(), 0u) << "a collision is a contact that plays out, not a reset";
  EXPECT_GE(s->cars_on_physics(), 1u);
  // The struck car is a physics body now; once the player has braked away from it, within 20 s it is
  // back with the AI.
  c = {};
  c.brake = 1.0;
  for (int j = 0; j < 25 * 20 && s->cars_on_physics() > 0; ++j) {
    s->set_player_controls(c);
    s->frame(kLongFrame);
  }
  EXPECT_EQ(s->cars_on_physics(), 0u) << "the struck car must be handed back to the AI";
}

// The truck is a shipped vehicle too (assets/vehicles/truck.json): 7.5 t, so it accelerates more slowly
// than the sedan, and it stops under full brake.
TEST_F(Player, the_truck_drives_and_stops) {
  auto s = make("highway", 0.0, 0.0, "truck");
  ASSERT_NE(s, nullptr);
  game::PlayerControls c;
  c.throttle = 1.0;
  for (int k = 0; k < 200; ++k) {  // 10 s
    s->set_player_controls(c);
    s->frame(kLongFrame);
  }
  const double v = s->ego_speed_kmh();
  EXPECT_GT(v, 25.0) << "10 s of full throttle";
  EXPECT_LT(v, 110.0);
  c = {};
  c.brake = 1.0;
  for (int k = 0; k < 200; ++k) {
    s->set_player_controls(c);
    s->frame(kLongFrame);
  }
  EXPECT_LT(s->ego_speed_kmh(), 1.0) << "from " << v << " km/h";
  EXPECT_EQ(s->resets(), 0u);
}
