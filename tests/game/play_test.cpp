// The play loop with the real systems and the HUD, headless, driven by scripted HUD actions as a user
// would click them: the traffic slider changes the density at once; the pause menu restarts with another
// scene and vehicle; a restart ends a recording; the settings are saved at exit and read back the same.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "gfx/gl_test.hpp"
#include "clearway/hud/settings.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/game/play_loop.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

class Play : public test::GlTest {
 protected:
  Play() : GlTest(160, 90) {}
  static std::string temp(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("cw_play_test_") + name)).string();
  }
};

int index_of(const std::vector<std::string>& v, const std::string& name) {
  return static_cast<int>(std::find(v.begin(), v.end(), name) - v.begin());
}

}  // namespace

TEST_F(Play, slider_and_menu_act_on_the_drive_and_settings_persist) {
  const std::string settings_file = temp("settings.json");
  const std::string recording = temp("drive.cwrec");
  std::filesystem::remove(settings_file);
  std::filesystem::remove(recording);

  game::PlayOptions o;
  o.frames = 12;
  o.setup.scene = "highway";
  o.setup.vehicle = "sedan";
  o.settings_path = settings_file;
  o.record = recording;
  std::vector<std::string> names;  // scene per frame
  double density_at_4 = -1, density_at_11 = -1;
  std::uint64_t steps_before_restart = 0, steps_after_restart = 0;
  o.on_frame = [&](long k, hud::HudControls& c, game::RoadScene& scene) {
    names.push_back(scene.scene_name());
    if (k == 2) c.traffic_density = 7.5f;  // while recording: refused until the restart
    if (k == 4) density_at_4 = scene.traffic_density();
    if (k == 5) {
      steps_before_restart = scene.steps();
      c.scene = index_of(game::shipped_scenes(), "hills");
      c.vehicle = index_of(game::shipped_vehicles(), "van");
      c.algorithm = 5;  // adaptive
      c.restart_requested = true;
    }
    if (k == 6) steps_after_restart = scene.steps();
    if (k == 8) c.traffic_density = 3.0f;  // no recording now: at once
    if (k == 11) density_at_11 = scene.traffic_density();
  };
  ASSERT_EQ(game::run_play(*gl_, o), 0);

  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[5], "highway");
  EXPECT_EQ(names[6], "hills") << "the restart builds the menu's scene";
  EXPECT_LT(steps_after_restart, steps_before_restart) << "a fresh drive: one frame old";
  game::SceneDesc highway;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::resolve_scene("highway", highway)));
  EXPECT_EQ(density_at_4, highway.cars_per_km_per_lane) << "the scene's own: the slider waits while recording";
  EXPECT_EQ(density_at_11, 3.0) << "the slider acts at once when not recording";

  // The recording ended at the restart and is whole.
  const input::RecordingRead rec = input::read_recording(recording);
  ASSERT_TRUE(rec.ok()) << rec.status.message();
  EXPECT_EQ(rec.recording.header.scene, "highway");

  const hud::SettingsLoad sl = hud::load_settings(settings_file);
  ASSERT_TRUE(sl.found);
  ASSERT_TRUE(cw::test::succeeded(sl.status));
  EXPECT_EQ(sl.settings.scene, "hills");
  EXPECT_EQ(sl.settings.vehicle, "van");
  EXPECT_EQ(sl.settings.algorithm, "adaptive");
  ASSERT_TRUE(sl.settings.traffic_density.has_value());
  EXPECT_EQ(*sl.settings.traffic_density, 3.0f);
  std::filesystem::remove(settings_file);
  std::filesystem::remove(recording);
}

// Ctrl-C and SIGTERM during `play --record` end the drive as closing the window does: the recording is
// finished (its end line and checksum), and every state hash in it replays.
TEST_F(Play, a_stop_signal_during_a_recorded_drive_finishes_the_recording) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string recording = temp(sig == SIGINT ? "sigint.cwrec" : "sigterm.cwrec");
    std::filesystem::remove(recording);
    game::PlayOptions o;
    o.frames = -1;  // endless: only the signal ends it
    o.setup.scene = "highway";
    o.setup.vehicle = "sedan";
    o.record = recording;
    long frames = 0;
    o.on_frame = [&](long, hud::HudControls&, game::RoadScene& scene) {
      ++frames;
      if (scene.steps() >= 3 * game::kHashEverySteps) std::raise(sig);
      ASSERT_LT(frames, 100000) << "the signal did not end the drive";
    };
    EXPECT_EQ(game::run_play(*gl_, o), 0) << sig;
    const input::RecordingRead r = input::read_recording(recording);
    ASSERT_TRUE(r.ok()) << r.status.message();
    EXPECT_TRUE(r.truncated.empty()) << r.truncated;
    EXPECT_GE(r.recording.hashes.size(), 3u);
    EXPECT_GE(r.recording.steps.size(), 3u * game::kHashEverySteps);
  }
}
