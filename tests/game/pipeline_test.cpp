// The pipeline table (pipeline.hpp) and the schedules built from it: the table runs its stages in
// DESIGN.md §3's order (input → traffic → physics → spatial → camera → visibility → render → stats) with
// phases that never go back, and a road scene in each mode (player, autopilot, replay, bench) registers
// exactly the table's systems for that mode, in the table's order.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "clearway/ecs/world.hpp"
#include "clearway/game/bench_culling.hpp"
#include "clearway/game/pipeline.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "gfx/gl_test.hpp"
#include "status_check.hpp"

using namespace cw;
using game::DriveMode;
using game::PipelineOrder;
using game::Stage;

namespace {

std::vector<std::string> names(const std::vector<const game::PipelineEntry*>& entries) {
  std::vector<std::string> out;
  for (const game::PipelineEntry* e : entries) out.push_back(e->name);
  return out;
}

TEST(PipelineTable, Stages_follow_the_design_order_and_phases_never_go_back) {
  const std::span<const game::PipelineEntry> table = game::pipeline_table();
  ASSERT_FALSE(table.empty());
  for (std::size_t i = 1; i < table.size(); ++i) {
    EXPECT_LE(static_cast<int>(table[i - 1].stage), static_cast<int>(table[i].stage))
        << table[i - 1].name << " (" << game::to_string(table[i - 1].stage) << ") before " << table[i].name
        << " (" << game::to_string(table[i].stage) << ")";
    // The schedule runs phase by phase; a system listed after one of a later phase would run before it.
    EXPECT_LE(static_cast<int>(table[i - 1].phase), static_cast<int>(table[i].phase)) << table[i].name;
  }
  // Every stage of DESIGN.md §3 has a system.
  for (int s = 0; s <= static_cast<int>(Stage::stats); ++s) {
    bool found = false;
    for (const game::PipelineEntry& e : table) found = found || static_cast<int>(e.stage) == s;
    EXPECT_TRUE(found) << "no system in stage " << game::to_string(static_cast<Stage>(s));
  }
}

TEST(PipelineTable, Traffic_runs_before_physics_and_last_only_in_the_old_order) {
  const std::vector<std::string> design =
      names(game::pipeline_for(DriveMode::player, PipelineOrder::design, true));
  const std::vector<std::string> old =
      names(game::pipeline_for(DriveMode::player, PipelineOrder::traffic_last, true));
  auto at = [](const std::vector<std::string>& v, const char* n) {
    return std::find(v.begin(), v.end(), n) - v.begin();
  };
  EXPECT_LT(at(design, "traffic"), at(design, "physics"));
  EXPECT_EQ(at(design, "traffic"), at(design, "player_controls") + 1);
  EXPECT_EQ(at(old, "traffic"), at(old, "step_end") - 1);
  EXPECT_EQ(design.size(), old.size());
  // Without traffic there is no traffic system, and nothing else changes.
  const std::vector<std::string> none =
      names(game::pipeline_for(DriveMode::player, PipelineOrder::design, false));
  EXPECT_EQ(none.size() + 1, design.size());
  EXPECT_EQ(at(none, "traffic"), static_cast<std::ptrdiff_t>(none.size()));
  // The two drives differ in their ego systems only.
  const std::vector<std::string> autopilot =
      names(game::pipeline_for(DriveMode::autopilot, PipelineOrder::design, true));
  EXPECT_NE(at(autopilot, "ego_autopilot"), static_cast<std::ptrdiff_t>(autopilot.size()));
  EXPECT_EQ(at(autopilot, "physics"), static_cast<std::ptrdiff_t>(autopilot.size()));
  EXPECT_EQ(at(design, "ego_autopilot"), static_cast<std::ptrdiff_t>(design.size()));
}

// The README's block is the player's table as describe_pipeline() writes it.
TEST(PipelineTable, The_readme_shows_the_table_as_it_is) {
  std::ifstream in(CW_README);
  ASSERT_TRUE(in) << CW_README;
  std::stringstream text;
  text << in.rdbuf();
  const std::string table = game::describe_pipeline(DriveMode::player, PipelineOrder::design, true);
  EXPECT_NE(text.str().find("```\n" + table + "```\n"), std::string::npos)
      << "README.md should show, in a code block:\n"
      << table;
}

class PipelineScenes : public test::GlTest {
 protected:
  PipelineScenes() : GlTest(160, 90) {}

  std::unique_ptr<game::RoadScene> make(const std::string& scene, const game::RoadSceneOptions& o) {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene(scene, desc)));
    auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, o));
    return s;
  }
  // The scene's schedule is the table's for its mode, in the table's order, and the printed schedule
  // names each system's stage.
  static void expect_schedule(game::RoadScene& scene, DriveMode mode, PipelineOrder order, const char* what) {
    // Schedule::order() names each system "phase/name".
    std::vector<std::string> want;
    for (const game::PipelineEntry* e : game::pipeline_for(mode, order, scene.traffic_sim() != nullptr))
      want.push_back(std::string(ecs::to_string(e->phase)) + "/" + e->name);
    EXPECT_EQ(scene.world().schedule().order(), want) << what;
    const std::string printed = scene.describe_schedule();
    std::size_t at = 0;
    for (const game::PipelineEntry* e : game::pipeline_for(mode, order, scene.traffic_sim() != nullptr)) {
      const std::size_t line = printed.find(std::string(game::to_string(e->stage)), at);
      ASSERT_NE(line, std::string::npos) << what << ": " << e->name;
      const std::size_t name = printed.find(e->name, line);
      ASSERT_NE(name, std::string::npos) << what << ": " << e->name;
      EXPECT_LT(name, printed.find('\n', line)) << what << ": " << e->name << " on its stage's line";
      at = printed.find('\n', line) + 1;
    }
  }
};

TEST_F(PipelineScenes, Player_autopilot_replay_and_bench_schedules_are_the_table_in_order) {
  game::RoadSceneOptions player;
  player.player_vehicle = "sedan";
  auto p = make("highway", player);
  ASSERT_TRUE(p);
  expect_schedule(*p, DriveMode::player, PipelineOrder::design, "player");
  p->frame(1'000'000'000 / 60);
  EXPECT_GE(p->steps(), 1u);  // the drive runs on its schedule

  auto a = make("hills", game::RoadSceneOptions{});
  ASSERT_TRUE(a);
  expect_schedule(*a, DriveMode::autopilot, PipelineOrder::design, "autopilot");

  // A replay is the recorded drive's scene with a replayer on its step hooks.
  game::DriveSetup setup;
  setup.scene = "town";
  game::RoadSceneOptions ro = setup.scene_options();
  auto r = make(setup.scene, ro);
  ASSERT_TRUE(r);
  input::Recording rec;
  rec.header = setup.header();
  rec.steps.resize(4);
  game::DriveReplayer replayer;
  replayer.attach(*r, rec);
  expect_schedule(*r, DriveMode::player, PipelineOrder::design, "replay");
  r->frame(1'000'000'000 / 60);
  EXPECT_EQ(replayer.steps_fed(), r->steps());  // the replayer fed every step that ran
  replayer.detach();

  // An old recording's replay keeps its order.
  ro.pipeline = PipelineOrder::traffic_last;
  auto old = make(setup.scene, ro);
  ASSERT_TRUE(old);
  expect_schedule(*old, DriveMode::player, PipelineOrder::traffic_last, "replay of an old recording");

  auto b = make("highway", game::bench_drive_options(100.0, 1));
  ASSERT_TRUE(b);
  expect_schedule(*b, DriveMode::autopilot, PipelineOrder::design, "bench");
}

}  // namespace
