// The lap timer against hand-worked crossings: gates count only forwards and in order, splits and lap
// times are the simulated time since the start line, best keeps the minimum, and a jump (reset) crosses
// nothing. Then the hills scene's own course, timed on a ghost autopilot at a known speed: the lap time
// is the course length over the speed (t = (finish − start) / v) within one 120 Hz step.
#include <gtest/gtest.h>

#include <cmath>

#include "gfx/gl_test.hpp"
#include "clearway/game/lap_timer.hpp"
#include "clearway/game/laps.hpp"
#include "clearway/road/xodr.hpp"
#include "clearway/game/road_scene.hpp"
#include "status_check.hpp"

using namespace cw;
using game::LapTimer;

TEST(LapTimer, gates_count_forwards_in_order_and_times_are_from_the_start_line) {
  LapTimer lap(game::make_course(0, -1, 100.0, 400.0, 2));  // gates at 100, 200, 300, 400
  ASSERT_EQ(lap.course().gates_s.size(), 4u);
  EXPECT_DOUBLE_EQ(lap.course().gates_s[1], 200.0);
  EXPECT_EQ(lap.checkpoints(), 3);
  EXPECT_EQ(lap.update(0, 90.0, 0.0), LapTimer::Event::none);
  EXPECT_EQ(lap.update(0, 100.0, 1.0), LapTimer::Event::started);
  EXPECT_TRUE(lap.running());
  EXPECT_EQ(lap.update(0, 150.0, 2.0), LapTimer::Event::none);
  EXPECT_EQ(lap.update(0, 90.0, 3.0), LapTimer::Event::none) << "backwards over the start: nothing";
  EXPECT_EQ(lap.update(0, 210.0, 4.0), LapTimer::Event::checkpoint);
  EXPECT_EQ(lap.update(0, 190.0, 5.0), LapTimer::Event::none);
  EXPECT_EQ(lap.update(0, 220.0, 6.0), LapTimer::Event::none) << "a checkpoint counts once";
  EXPECT_EQ(lap.checkpoint(), 1);
  lap.forget_position();
  EXPECT_EQ(lap.update(0, 350.0, 7.0), LapTimer::Event::none) << "a reset jumps over gate 300: not crossed";
  EXPECT_EQ(lap.update(0, 420.0, 8.0), LapTimer::Event::none) << "300 is still the next gate";
  EXPECT_EQ(lap.update(1, 0.0, 9.0), LapTimer::Event::none) << "another road";
  lap.forget_position();
  EXPECT_EQ(lap.update(0, 250.0, 10.0), LapTimer::Event::none);
  EXPECT_EQ(lap.update(0, 305.0, 11.0), LapTimer::Event::checkpoint);
  EXPECT_EQ(lap.update(0, 401.0, 13.5), LapTimer::Event::finished);
  ASSERT_EQ(lap.splits_s().size(), 2u);
  EXPECT_DOUBLE_EQ(lap.splits_s()[0], 3.0);
  EXPECT_DOUBLE_EQ(lap.splits_s()[1], 10.0);
  EXPECT_DOUBLE_EQ(lap.last_s(), 12.5);
  EXPECT_DOUBLE_EQ(lap.best_s(), 12.5);
  EXPECT_FALSE(lap.running());
  // A second, faster lap.
  lap.forget_position();
  lap.update(0, 50.0, 20.0);
  EXPECT_EQ(lap.update(0, 101.0, 21.0), LapTimer::Event::started);
  lap.update(0, 201.0, 22.0);
  lap.update(0, 301.0, 23.0);
  EXPECT_EQ(lap.update(0, 401.0, 24.0), LapTimer::Event::finished);
  EXPECT_DOUBLE_EQ(lap.last_s(), 3.0);
  EXPECT_DOUBLE_EQ(lap.best_s(), 3.0);
  EXPECT_EQ(lap.laps(), 2);
}

TEST(LapTimer, lanes_against_s_meet_their_gates_in_decreasing_s) {
  LapTimer lap(game::make_course(0, 1, 500.0, 100.0, 0));  // lane 1 drives against s
  EXPECT_EQ(lap.update(0, 510.0, 0.0), LapTimer::Event::none);
  EXPECT_EQ(lap.update(0, 499.0, 1.0), LapTimer::Event::started);
  EXPECT_EQ(lap.update(0, 99.0, 5.0), LapTimer::Event::finished);
  EXPECT_DOUBLE_EQ(lap.last_s(), 4.0);
  EXPECT_EQ(lap.update(0, std::nan(""), 6.0), LapTimer::Event::none);
}

namespace {
class HillsLap : public test::GlTest {
 protected:
  HillsLap() : GlTest(96, 54) {}
};
}  // namespace

TEST_F(HillsLap, a_ghost_at_a_known_speed_times_the_course_length_over_the_speed) {
  game::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("hills", desc)));
  ASSERT_TRUE(desc.laps.enabled) << "the hills scene ships with a course";
  // A short course on the same road, so the test drives seconds, not minutes.
  desc.laps.start_s_m = desc.spawn_s_m + 20.0;
  desc.laps.finish_s_m = desc.laps.start_s_m + 300.0;
  desc.laps.checkpoints = 2;
  desc.cars_per_km_per_lane = 0;
  game::RoadSceneOptions o;
  o.ego_speed_kmh = 108.0;  // 30 m/s
  o.autopilot_ghost = true;
  auto scene = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
  ASSERT_NE(scene, nullptr);
  ASSERT_NE(scene->laps(), nullptr);
  for (int k = 0; k < 400 && scene->laps()->laps() == 0; ++k) scene->frame(50'000'000);  // 6 steps a frame
  const game::LapTimer& lap = *scene->laps();
  ASSERT_EQ(lap.laps(), 1);
  // The autopilot walks the lane's centre line; on this road's curves the lane-centre length between
  // two s values differs from Δs by the lateral offset × the heading change, < 1 m here (lane −1's centre
  // is 1.75 m from the reference line), so allow that and one step.
  EXPECT_NEAR(lap.last_s(), 300.0 / 30.0, 1.0 / 30.0 + 1.0 / 120.0);
  ASSERT_EQ(lap.splits_s().size(), 2u);
  EXPECT_NEAR(lap.splits_s()[0], 100.0 / 30.0, 1.0 / 30.0 + 1.0 / 120.0);
  EXPECT_LT(scene->distance_m(), 400.0) << "after the finish the car went back to the start";
}

TEST(LapScene, a_course_off_the_road_or_backwards_is_refused_with_the_json_path) {
  const std::string path = testing::TempDir() + "/cw_bad_laps.json";
  auto write = [&](const char* laps) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, R"({"name":"x","road":"roads/hills.xodr","laps":%s})", laps);
    std::fclose(f);
  };
  game::SceneDesc d;
  write(R"({"road":"1","lane":-1,"start_s_m":500,"finish_s_m":100,"checkpoints":2})");
  Status st = cw::test::refused(game::load_scene_desc(path, d));
  EXPECT_NE(st.message().find("/laps/finish_s_m"), std::string::npos) << st.message();
  write(R"({"road":"1","lane":0,"start_s_m":100,"finish_s_m":500,"checkpoints":2})");
  st = cw::test::refused(game::load_scene_desc(path, d));
  EXPECT_NE(st.message().find("/laps/lane"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_value);  // a lane id that is not a whole non-zero number
  write(R"({"road":"1","lane":-1,"start_s_m":100,"finish_s_m":500,"checkpoints":"two"})");
  st = cw::test::refused(game::load_scene_desc(path, d));
  EXPECT_NE(st.message().find("/laps"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_format);  // a string where a number belongs
  std::remove(path.c_str());
}

// The course is checked against the road network the scene is built on (laps.hpp: make_lap_run).
TEST(LapScene, a_course_on_a_missing_road_or_past_its_end_is_refused_by_name) {
  game::SceneDesc desc;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("hills", desc)));
  road::RoadNetwork net;
  ASSERT_TRUE(cw::test::succeeded(road::load_xodr(desc.road, net)));
  const road::LanePosition start{0, 0, -1, 10.0};
  {
    const auto run = cw::test::value_of(game::make_lap_run(desc, net, start));
    ASSERT_TRUE(run.has_value()) << "the hills scene ships with a course";
    EXPECT_EQ(run->restart.s, 10.0);
    // The gates after the start: the scene's checkpoints between start and finish, and the finish.
    EXPECT_EQ(run->timer.checkpoints(), desc.laps.checkpoints + 1);
  }
  game::SceneDesc off = desc;
  off.laps.road = "no-such-road";
  Status st = cw::test::refused(game::make_lap_run(off, net, start));
  EXPECT_EQ(st.code(), Errc::bad_value);
  EXPECT_NE(st.message().find("/laps/road: no road 'no-such-road'"), std::string::npos) << st.message();
  off = desc;
  off.laps.finish_s_m = 1e7;  // beyond any road of the network
  st = cw::test::refused(game::make_lap_run(off, net, start));
  EXPECT_NE(st.message().find("must lie on road"), std::string::npos) << st.message();
  game::SceneDesc none = desc;
  none.laps.enabled = false;
  EXPECT_FALSE(cw::test::value_of(game::make_lap_run(none, net, start)).has_value());
}
