// Record and replay: a scripted drive with traffic is recorded at irregular frame lengths,
// replayed at steady 60 Hz frames in a fresh scene, and must match the recorded state hash at every
// second; a changed input is caught; recordings from another version, or with bad settings, are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "clearway/ecs/world.hpp"
#include "gfx/gl_test.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/physics/components.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/traffic/simulation.hpp"
#include "status_check.hpp"

using namespace cw;

namespace {

class Replay : public test::GlTest {
 protected:
  Replay() : GlTest(160, 90) {}

  std::unique_ptr<game::RoadScene> make(const game::DriveSetup& setup) {
    game::SceneDesc desc;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::resolve_scene(setup.scene, desc)));
    auto s = cw::test::value_of(game::RoadScene::create(*gl_, desc, setup.scene_options()));
    return s;
  }

  static std::string temp_file(const char* name) {
    return (std::filesystem::temp_directory_path() / (std::string("cw_replay_test_") + name)).string();
  }

  // The scripted driver at time t (s): full throttle, a slow weave, a shift up at 1.5 s, the reset key at
  // 4 s and braking from 5 s.
  static input::DriverInput script(double t, double prev_t) {
    input::DriverInput in;
    in.throttle = t < 5.0 ? 1.0f : 0.0f;
    in.brake = t < 5.0 ? 0.0f : 0.6f;
    in.steer = static_cast<float>(0.25 * std::sin(1.3 * t));
    in.gear_up = prev_t < 1.5 && t >= 1.5;
    in.reset = prev_t < 4.0 && t >= 4.0;
    in.camera_next = prev_t < 2.0 && t >= 2.0;
    return in;
  }

  // Drives `seconds` of the script in frames of 3 to 40 ms (and a few paused, zero-length frames) and
  // records it; switches the camera on the way, which must not change the state hash.
  input::Recording record(const game::DriveSetup& setup, double seconds, const std::string& path) {
    auto scene = make(setup);
    input::Recording out;
    if (!scene) return out;
    game::DriveRecorder rec;
    rec.attach(*scene);
    EXPECT_TRUE(cw::test::succeeded(rec.open(path, setup.header())));
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> ms(3, 40);
    double t = 0.0, prev = -1.0;
    int frame = 0;
    while (t < seconds) {
      const std::int64_t ns = frame % 17 == 5 ? 0 : static_cast<std::int64_t>(ms(rng)) * 1'000'000;
      rec.set_frame_input(script(t, prev));
      if (frame == 90) scene->set_camera(game::CameraMode::chase);
      scene->frame(ns);
      prev = t;
      t = static_cast<double>(scene->steps()) / 120.0;
      ++frame;
    }
    EXPECT_TRUE(cw::test::succeeded(rec.close()));
    rec.detach();
    const input::RecordingRead read = input::read_recording(path);
    EXPECT_TRUE(read.ok()) << read.status.message();
    return read.recording;
  }

  struct Outcome {
    bool finished = false;
    std::string divergence;
    std::uint32_t checked = 0, matched = 0;
  };
  // `order`, when given, replaces the order the recording names.
  Outcome replay(const input::Recording& rec, const game::PipelineOrder* order = nullptr) {
    game::DriveSetup setup;
    std::string error;
    EXPECT_TRUE(cw::test::succeeded(game::drive_setup_from(rec.header, "recording", setup)));
    if (order) setup.pipeline = *order;
    auto scene = make(setup);
    Outcome o;
    if (!scene) return o;
    game::DriveReplayer rp;
    rp.attach(*scene, rec);
    for (int k = 0; !rp.finished() && !rp.diverged() && k < 100000; ++k) scene->frame(1'000'000'000 / 60);
    o.finished = rp.finished();
    o.divergence = rp.divergence();
    o.checked = rp.hashes_checked();
    o.matched = rp.hashes_matched();
    rp.detach();
    return o;
  }
};

}  // namespace

TEST_F(Replay, a_recorded_drive_with_traffic_replays_bit_exactly_second_by_second) {
  game::DriveSetup setup;
  setup.scene = "hills";
  setup.vehicle = "sedan";
  setup.seed = 5;
  const std::string path = temp_file("drive.cwrec");
  const input::Recording rec = record(setup, 6.0, path);
  ASSERT_GE(rec.steps.size(), 720u);
  ASSERT_EQ(rec.hashes.size(), rec.steps.size() / 120) << "a state hash every 120 steps";
  // The script's edges reach exactly one step each, however the frames were sliced.
  int gear_edges = 0, reset_edges = 0;
  for (const input::DriverInput& in : rec.steps) {
    gear_edges += in.gear_up ? 1 : 0;
    reset_edges += in.reset ? 1 : 0;
  }
  EXPECT_EQ(gear_edges, 1);
  EXPECT_EQ(reset_edges, 1);

  const Outcome o = replay(rec);
  EXPECT_TRUE(o.finished);
  EXPECT_EQ(o.divergence, "");
  EXPECT_EQ(o.checked, rec.hashes.size());
  EXPECT_EQ(o.matched, rec.hashes.size());
  std::filesystem::remove(path);
}

TEST_F(Replay, a_changed_input_or_seed_is_caught_at_the_next_state_hash) {
  game::DriveSetup setup;
  setup.scene = "hills";
  setup.vehicle = "sedan";
  setup.seed = 5;
  const std::string path = temp_file("changed.cwrec");
  const input::Recording rec = record(setup, 3.0, path);
  ASSERT_GE(rec.hashes.size(), 2u);

  input::Recording steered = rec;
  for (std::size_t k = 130; k < 160; ++k) steered.steps[k].steer = 1.0f;  // a quarter second of full lock
  const Outcome a = replay(steered);
  EXPECT_NE(a.divergence, "");
  EXPECT_EQ(a.matched, 1u) << "the first second is unchanged; the second one is not";
  EXPECT_NE(a.divergence.find("step 239"), std::string::npos) << a.divergence;

  input::Recording reseeded = rec;
  reseeded.header.seed = 6;
  const Outcome b = replay(reseeded);
  EXPECT_NE(b.divergence, "") << "other traffic";
  EXPECT_EQ(b.matched, 0u);
  std::filesystem::remove(path);
}

TEST(ReplaySetup, recordings_from_another_version_or_with_bad_settings_are_refused) {
  game::DriveSetup setup;
  setup.scene = "highway";
  setup.cars_per_km_per_lane = 12.5;
  input::Recording rec;
  rec.header = setup.header();
  EXPECT_EQ(rec.header.program, game::program_version());

  game::DriveSetup back;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::drive_setup_from(rec.header, "f.cwrec", back)));
  EXPECT_EQ(back.scene, "highway");
  EXPECT_EQ(back.vehicle, "sedan");
  EXPECT_EQ(back.seed, -1) << "the scene's own seed";
  EXPECT_EQ(back.cars_per_km_per_lane, 12.5);

  input::Recording old = rec;
  old.header.program = "0.0.1";
  input::RecordingReadOptions ro;
  ro.expected_program = game::program_version();
  const input::RecordingRead r = input::parse_recording(input::recording_to_text(old), "old.cwrec", ro);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status.message().find("old.cwrec"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("0.0.1"), std::string::npos) << r.status.message();

  input::RecordingHeader h = rec.header;
  h.step_hz = 60;
  Status st = cw::test::refused(game::drive_setup_from(h, "f.cwrec", back));
  EXPECT_NE(st.message().find("step_hz"), std::string::npos) << st.message();
  h = rec.header;
  h.settings["cars_per_km_per_lane"] = "lots";
  st = cw::test::refused(game::drive_setup_from(h, "f.cwrec", back));
  EXPECT_NE(st.message().find("settings/cars_per_km_per_lane"), std::string::npos) << st.message();
  EXPECT_EQ(st.code(), Errc::bad_value);
  h = rec.header;
  h.scene.clear();
  st = cw::test::refused(game::drive_setup_from(h, "f.cwrec", back));
  EXPECT_NE(st.message().find("scene"), std::string::npos) << st.message();
}

// The state hash covers what a divergence reaches first, not only poses: a change of 1e-9 in the player's
// velocity, angular velocity, a wheel's spin or slip, its engine speed, or a step of its gear, and a
// change of an AI car's speed, is each caught; undone, the hash is back.
TEST_F(Replay, the_state_hash_sees_velocities_wheel_spin_gear_engine_and_ai_speeds) {
  game::DriveSetup setup;
  setup.scene = "highway";
  auto s = make(setup);
  ASSERT_NE(s, nullptr);
  game::PlayerControls c;
  c.throttle = 0.6;
  s->set_player_controls(c);
  for (int k = 0; k < 60; ++k) s->frame(1'000'000'000 / 60);
  const std::uint64_t h0 = s->state_hash();
  physics::RigidCar& car = s->world().get<physics::RigidCar>(s->player_car());
  auto caught = [&](const char* what, auto& field, auto delta) {
    const auto keep = field;
    field += delta;
    EXPECT_NE(s->state_hash(), h0) << what;
    field = keep;
    EXPECT_EQ(s->state_hash(), h0) << what;
  };
  caught("velocity", car.state.velocity.x, 1e-9);
  caught("angular velocity", car.state.angular_velocity.y, 1e-9);
  caught("wheel spin", car.state.wheels[2].omega, 1e-9);
  caught("wheel slip", car.state.wheels[0].kappa, 1e-9);
  caught("engine speed", car.state.engine_rpm, 1e-9);
  caught("gear", car.state.gear, 1);

  traffic::TrafficSim* sim = s->traffic_sim();
  ASSERT_NE(sim, nullptr);
  std::vector<traffic::CarId> ids;
  sim->cars(ids);
  ASSERT_FALSE(ids.empty());
  traffic::CarState st;
  ASSERT_TRUE(sim->state(ids[0], st));
  ASSERT_TRUE(sim->release(ids[0]));
  const std::uint64_t released = s->state_hash();
  ASSERT_TRUE(sim->set_external(ids[0], st.position, st.speed + 1e-6));
  EXPECT_NE(s->state_hash(), released) << "an AI car's speed";
  ASSERT_TRUE(sim->set_external(ids[0], st.position, st.speed));
  EXPECT_EQ(s->state_hash(), released);
}

// A recording made before traffic ran ahead of physics in the fixed step: the scripted driver on the
// highway for 66 s, with a reset request and two cars handed to physics, recorded by build 83cff2d91e28
// (tests/game/data/scripted_highway_traffic_last.cwrec). Its header names no pipeline, so it replays in
// the order it was made in, and every one of its 65 state hashes matches. Replayed in today's order it
// diverges, which shows the check can fail.
TEST_F(Replay, a_recording_from_before_traffic_moved_ahead_replays_with_every_hash_matching) {
  const input::RecordingRead read = input::read_recording(CW_GAME_TEST_DATA "/scripted_highway_traffic_last.cwrec");
  ASSERT_TRUE(read.ok()) << read.status.message();
  const input::Recording& rec = read.recording;
  EXPECT_EQ(rec.header.settings.count("pipeline"), 0u);
  game::DriveSetup setup;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(game::drive_setup_from(rec.header, "recording", setup)));
  EXPECT_EQ(setup.pipeline, game::PipelineOrder::traffic_last);
  ASSERT_EQ(rec.hashes.size(), 65u);
  const Outcome o = replay(rec);
  EXPECT_TRUE(o.finished);
  EXPECT_EQ(o.divergence, "");
  EXPECT_EQ(o.matched, rec.hashes.size());
  const game::PipelineOrder design = game::PipelineOrder::design;
  const Outcome moved = replay(rec, &design);
  EXPECT_NE(moved.divergence, "") << "traffic ahead of physics gave the same drive: the order test proves nothing";
}

TEST(ReplaySetup, a_new_recording_names_its_pipeline_and_a_bad_name_is_refused) {
  game::DriveSetup setup;
  input::RecordingHeader h = setup.header();
  EXPECT_EQ(h.settings.at("pipeline"), "design");
  game::DriveSetup back;
  ASSERT_TRUE(cw::test::succeeded(game::drive_setup_from(h, "a.cwrec", back)));
  EXPECT_EQ(back.pipeline, game::PipelineOrder::design);
  h.settings["pipeline"] = "physics-first";
  EXPECT_EQ(
      cw::test::refused(game::drive_setup_from(h, "a.cwrec", back)).message(),
      "a.cwrec: header field \"settings/pipeline\": expected design or traffic-last, got \"physics-first\"");
}
