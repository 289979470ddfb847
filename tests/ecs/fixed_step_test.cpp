#include "clearway/ecs/fixed_step.hpp"

#include <gtest/gtest.h>

#include <random>

using cw::ecs::FixedStep;

namespace {
constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kHour = 3600 * kSecond;
}  // namespace

TEST(FixedStep, one_hour_of_exact_60hz_frames_is_exactly_432000_steps) {
  FixedStep f(120, 8);
  // Frame k lasts floor((k+1)e9/60) - floor(k e9/60) ns, so 216000 frames are exactly one hour.
  std::uint64_t ran = 0;
  for (std::uint64_t k = 0; k < 216'000; ++k) {
    const auto at = [](std::uint64_t n) { return static_cast<std::int64_t>(n * 1'000'000'000ull / 60); };
    ran += f.advance(at(k + 1) - at(k));
  }
  EXPECT_EQ(ran, 432'000u);
  EXPECT_EQ(f.steps(), 432'000u);
  EXPECT_EQ(f.sim_time(), 3600.0);
  EXPECT_EQ(f.alpha(), 0.0);
  EXPECT_EQ(f.dropped_steps(), 0u);
}

TEST(FixedStep, one_hour_of_jittered_frames_has_no_drift) {
  FixedStep f(120, 8);
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::int64_t> frame(4'000'000, 40'000'000);  // 4–40 ms, under the cap
  std::int64_t elapsed = 0;
  std::uint64_t ran = 0;
  while (elapsed < kHour) {
    const std::int64_t dt = std::min(frame(rng), kHour - elapsed);
    elapsed += dt;
    ran += f.advance(dt);
    // At every frame the step count is exactly floor(elapsed · rate).
    ASSERT_EQ(f.steps(), static_cast<std::uint64_t>(elapsed * 120 / kSecond));
  }
  EXPECT_EQ(ran, 432'000u);
  EXPECT_EQ(f.sim_time(), 3600.0);
}

TEST(FixedStep, a_2_second_hitch_runs_the_cap_and_reports_the_dropped_time) {
  FixedStep f(120, 8);
  EXPECT_EQ(f.advance(2 * kSecond), 8u);
  EXPECT_EQ(f.last_dropped_steps(), 232u);
  EXPECT_EQ(f.dropped_steps(), 232u);
  EXPECT_DOUBLE_EQ(f.dropped_seconds(), 232.0 / 120);
  EXPECT_EQ(f.steps(), 8u);
  EXPECT_EQ(f.advance(kSecond / 120 + 1), 1u);  // 1e9/120 ns truncates just below one step
  EXPECT_EQ(f.last_dropped_steps(), 0u);
}

TEST(FixedStep, alpha_is_the_fraction_of_a_step_left) {
  FixedStep f(100, 8);  // 10 ms steps
  EXPECT_EQ(f.advance(25'000'000), 2u);
  EXPECT_DOUBLE_EQ(f.alpha(), 0.5);
  EXPECT_EQ(f.advance(5'000'000), 1u);
  EXPECT_DOUBLE_EQ(f.alpha(), 0.0);
}

TEST(FixedStep, negative_frame_time_counts_as_zero) {
  FixedStep f;
  EXPECT_EQ(f.advance(-5 * kSecond), 0u);
  EXPECT_EQ(f.steps(), 0u);
  EXPECT_EQ(f.alpha(), 0.0);
}

TEST(FixedStep, default_is_120_hz) {
  FixedStep f;
  EXPECT_EQ(f.rate_hz(), 120u);
  EXPECT_DOUBLE_EQ(f.dt(), 1.0 / 120);
}
