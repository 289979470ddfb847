#include "clearway/ecs/schedule.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "clearway/ecs/world.hpp"

using namespace cw::ecs;

namespace {
struct Position {
  double x = 0;
};
struct Velocity {
  double v = 0;
};
struct Unused {};

void noop(World&, const FrameTime&) {}
}  // namespace

TEST(Schedule, order_is_phase_order_then_registration_order) {
  World w;
  Schedule& s = w.schedule();
  ASSERT_TRUE(s.add("render", Phase::render, noop));
  ASSERT_TRUE(s.add("physics", Phase::simulation, noop));
  ASSERT_TRUE(s.add("keyboard", Phase::input, noop));
  ASSERT_TRUE(s.add("traffic", Phase::simulation, noop));
  ASSERT_TRUE(s.add("visibility", "visibility", noop));
  ASSERT_TRUE(s.add("camera", "late-update", noop));
  const std::vector<std::string> expected = {"input/keyboard",        "simulation/physics",
                                             "simulation/traffic",    "late_update/camera",
                                             "visibility/visibility", "render/render"};
  EXPECT_EQ(s.order(), expected);
}

TEST(Schedule, systems_run_in_the_printed_order) {
  World w;
  std::vector<std::string> ran;
  auto record = [&ran](const char* name) {
    return [&ran, name](World&, const FrameTime&) { ran.push_back(name); };
  };
  Schedule& s = w.schedule();
  ASSERT_TRUE(s.add("draw", Phase::render, record("draw")));
  ASSERT_TRUE(s.add("cull", Phase::visibility, record("cull")));
  ASSERT_TRUE(s.add("step", Phase::simulation, record("step")));
  ASSERT_TRUE(s.add("poll", Phase::input, record("poll")));
  w.run_frame_ns(1'000'000'000 / 120 + 1);  // one fixed step (1e9/120 ns truncates below it)
  EXPECT_EQ(ran, (std::vector<std::string>{"poll", "step", "cull", "draw"}));
}

// A user-written system in well under 30 lines: gravity on everything with a Velocity.
TEST(Schedule, a_system_added_by_a_test_runs_in_its_place) {
  World w;
  const Entity ball = w.create();
  w.add<Position>(ball, 100.0);
  w.add<Velocity>(ball, 0.0);
  std::vector<std::string> ran;
  ASSERT_TRUE(w.schedule().add("before", Phase::simulation,
                               [&](World&, const FrameTime&) { ran.push_back("before"); }));
  ASSERT_TRUE(w.schedule().add("after", Phase::late_update,
                               [&](World&, const FrameTime&) { ran.push_back("after"); }));

  const Status added = w.schedule().add<Position, Velocity>(
      "gravity", Phase::simulation, [&](World& world, const FrameTime& t) {
        ran.push_back("gravity");
        world.view<Position, Velocity>().each([&t](Position& p, Velocity& v) {
          v.v -= 9.81 * t.dt;  // m/s, semi-implicit Euler
          p.x += v.v * t.dt;
        });
      });
  ASSERT_TRUE(added) << added.message();

  w.run_frame_ns(1'000'000'000 / 120 + 1);  // one fixed step
  EXPECT_EQ(ran, (std::vector<std::string>{"before", "gravity", "after"}));
  EXPECT_DOUBLE_EQ(w.get<Velocity>(ball).v, -9.81 / 120);
  EXPECT_DOUBLE_EQ(w.get<Position>(ball).x, 100.0 - 9.81 / 120 / 120);
}

TEST(Schedule, system_whose_components_have_no_entities_is_skipped_and_reported) {
  World w;
  int calls = 0;
  ASSERT_TRUE(
      w.schedule().add<Unused>("idle", Phase::late_update, [&](World&, const FrameTime&) { ++calls; }));
  w.run_frame(1.0 / 60);
  EXPECT_EQ(calls, 0);
  std::vector<SystemStats> st = w.schedule().stats();
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].last, RunState::skipped);
  EXPECT_EQ(st[0].skips, 1u);
  EXPECT_EQ(st[0].runs, 0u);
  EXPECT_NE(w.schedule().describe().find("skipped"), std::string::npos);

  w.add<Unused>(w.create());
  w.run_frame(1.0 / 60);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(w.schedule().stats()[0].last, RunState::ran);
}

TEST(Schedule, disabled_system_does_not_run) {
  World w;
  int calls = 0;
  ASSERT_TRUE(w.schedule().add("counter", Phase::input, [&](World&, const FrameTime&) { ++calls; }));
  ASSERT_TRUE(w.schedule().set_enabled("counter", false));
  w.run_frame(0.01);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(w.schedule().stats()[0].last, RunState::disabled);
  ASSERT_TRUE(w.schedule().set_enabled("counter", true));
  w.run_frame(0.01);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(w.schedule().set_enabled("nope", true).code(), Errc::unknown_system);
}

TEST(Schedule, simulation_runs_once_per_due_fixed_step) {
  World w;
  std::vector<std::uint64_t> steps;
  ASSERT_TRUE(w.schedule().add("sim", Phase::simulation, [&](World&, const FrameTime& t) {
    EXPECT_DOUBLE_EQ(t.dt, 1.0 / 120);
    steps.push_back(t.step);
  }));
  w.run_frame_ns(1'000'000'000 / 60 + 1);  // two steps due (plus a nanosecond)
  w.run_frame_ns(1'000'000);               // 1 ms: none due
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 1}));
}

TEST(Schedule, rolling_timing_tracks_mean_and_max) {
  World w;
  ASSERT_TRUE(w.schedule().add("spin", Phase::render, [](World&, const FrameTime&) {
    volatile double x = 0;
    for (int i = 0; i < 20000; ++i) x = x + 1.0;
  }));
  for (int i = 0; i < 5; ++i) w.run_frame(1.0 / 60);
  const SystemStats st = w.schedule().stats()[0];
  EXPECT_EQ(st.runs, 5u);
  EXPECT_GT(st.mean_ms, 0.0);
  EXPECT_GE(st.max_ms, st.mean_ms);
}

TEST(Schedule, deferred_commands_are_flushed_after_each_system) {
  World w;
  const Entity e = w.create();
  bool seen_by_next = false;
  ASSERT_TRUE(w.schedule().add("producer", Phase::input, [e](World& world, const FrameTime&) {
    world.commands().add<Position>(e, Position{1.0});
  }));
  ASSERT_TRUE(w.schedule().add("consumer", Phase::late_update, [&](World& world, const FrameTime&) {
    seen_by_next = world.has<Position>(e);
  }));
  w.run_frame(0.0);
  EXPECT_TRUE(seen_by_next);
}

TEST(Schedule, two_systems_with_one_name_are_rejected) {
  World w;
  ASSERT_TRUE(w.schedule().add("physics", Phase::simulation, noop));
  const Status s = w.schedule().add("physics", Phase::render, noop);
  EXPECT_EQ(s.code(), Errc::duplicate_system);
  EXPECT_NE(s.message().find("'physics' is already registered"), std::string::npos) << s.message();
  EXPECT_EQ(w.schedule().size(), 1u);
  EXPECT_EQ(w.schedule().order(), (std::vector<std::string>{"simulation/physics"}));
}

TEST(Schedule, ill_formed_phase_specifications_are_rejected) {
  World w;
  for (const char* bad : {"", "simulaton", "render,input", "Input", "late update", "5"}) {
    const Status s = w.schedule().add(std::string("sys_") + bad, bad, noop);
    EXPECT_EQ(s.code(), Errc::bad_phase) << bad;
    EXPECT_NE(s.message().find("is not one of: input, simulation"), std::string::npos) << s.message();
  }
  EXPECT_EQ(w.schedule().size(), 0u);
  Phase p{};
  EXPECT_TRUE(parse_phase("  visibility ", p));
  EXPECT_EQ(p, Phase::visibility);
}

TEST(Schedule, system_without_a_function_or_name_is_rejected) {
  World w;
  EXPECT_FALSE(w.schedule().add("empty", Phase::input, SystemFn{}));
  EXPECT_FALSE(w.schedule().add("", Phase::input, noop));
  EXPECT_EQ(w.schedule().size(), 0u);
}
