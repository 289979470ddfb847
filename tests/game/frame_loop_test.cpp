// The frame loop (frame_loop.hpp) that play, demo, replay, the benchmark and the soak share: the fixed
// clock's slices add up to exactly one second per 60 frames, the hooks run in order around each frame,
// `before` can pause a frame or stop the loop, `after` can stop it, and the wall clock caps a stall.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "clearway/game/frame_loop.hpp"

using namespace cw::game;

TEST(FrameLoop, Fixed_slices_add_up_to_one_second_every_60_frames) {
  std::int64_t sum = 0;
  for (std::uint64_t k = 0; k < 600; ++k) {
    const std::int64_t ns = fixed_frame_ns(k);
    EXPECT_TRUE(ns == 16'666'666 || ns == 16'666'667) << k;
    sum += ns;
    if (k % 60 == 59) {
      EXPECT_EQ(sum, static_cast<std::int64_t>((k + 1) / 60) * 1'000'000'000) << k;
    }
  }
}

TEST(FrameLoop, Hooks_run_around_each_frame_and_a_paused_frame_advances_nothing) {
  FrameLoopOptions o;
  o.frames = 5;
  std::string trace;
  std::vector<std::int64_t> ran;
  FrameHooks h;
  h.before = [&](FrameInfo& f) {
    trace += 'b';
    trace += std::to_string(f.index);
    if (f.index == 2) f.sim_ns = 0;  // a pause
    return true;
  };
  h.after = [&](const FrameInfo& f) {
    trace += 'a';
    trace += std::to_string(f.index);
    EXPECT_GE(f.frame_ms, 0.0);
    return true;
  };
  const std::uint64_t n = FrameLoop(o).run(
      [&](std::int64_t ns) {
        trace += 'f';
        ran.push_back(ns);
      },
      h);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(trace, "b0fa0b1fa1b2fa2b3fa3b4fa4");
  ASSERT_EQ(ran.size(), 5u);
  EXPECT_EQ(ran[0], fixed_frame_ns(0));
  EXPECT_EQ(ran[2], 0);
  EXPECT_EQ(ran[4], fixed_frame_ns(4));
}

TEST(FrameLoop, Before_stops_ahead_of_a_frame_and_after_stops_behind_one) {
  FrameLoopOptions o;  // no frame limit: the hooks end it
  int frames = 0;
  FrameHooks stop_before;
  stop_before.before = [](FrameInfo& f) { return f.index < 3; };
  EXPECT_EQ(FrameLoop(o).run([&](std::int64_t) { ++frames; }, stop_before), 3u);
  EXPECT_EQ(frames, 3);
  frames = 0;
  FrameHooks stop_after;
  stop_after.after = [](const FrameInfo& f) { return f.index < 6; };
  EXPECT_EQ(FrameLoop(o).run([&](std::int64_t) { ++frames; }, stop_after),
            7u);  // frames 0-6: 6's after said stop
  EXPECT_EQ(frames, 7);
}

TEST(FrameLoop, The_wall_clock_starts_at_a_60th_and_caps_a_stall) {
  FrameLoopOptions o;
  o.clock = FrameClock::wall;
  o.frames = 3;
  o.max_frame_s = 0.02;
  std::vector<FrameInfo> seen;
  FrameHooks h;
  h.before = [&](FrameInfo& f) {
    seen.push_back(f);
    return true;
  };
  FrameLoop(o).run(
      [&](std::int64_t) {
        if (seen.size() == 1) std::this_thread::sleep_for(std::chrono::milliseconds(60));  // a stall
      },
      h);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_DOUBLE_EQ(seen[0].dt_s, 1.0 / 60.0);
  EXPECT_GE(seen[1].dt_s, 0.06);          // the stall's wall time is what the frame stood for
  EXPECT_EQ(seen[1].sim_ns, 20'000'000);  // but only max_frame_s of it is simulated
  EXPECT_LT(seen[2].sim_ns, 20'000'000 + 1);
}
